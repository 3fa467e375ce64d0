// act/core/error.hpp: the one exception type of act's set-up paths (loading files,
// validating parameters). Per-frame paths never throw: they return a status enum.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace act {

/// A file could not be read as what it claims to be. what() reads
/// "<file>:<line>: <message>" (line omitted when 0), so a user can open the spot.
class ParseError : public std::runtime_error {
 public:
  ParseError(std::string file, std::size_t line, const std::string& message)
      : std::runtime_error(format(file, line, message)), file_(std::move(file)), line_(line) {}

  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }

 private:
  static std::string format(const std::string& file, std::size_t line, const std::string& message) {
    return line == 0 ? file + ": " + message : file + ":" + std::to_string(line) + ": " + message;
  }
  std::string file_;
  std::size_t line_;
};

/// A parameter struct holds a value outside its documented range. what() names the field.
class InvalidParameter : public std::invalid_argument {
 public:
  InvalidParameter(const std::string& field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(field) {}
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

}  // namespace act
