// act/core/text_file.hpp: reading a whole text file for a set-up parser (the MoCap loaders,
// the stereo calibration), with a size limit checked before anything is allocated.
//
// Why: a loader must not let a file decide how much memory it takes (issue 13). The size
// is asked of the file system first; a file over the limit, or one that changes size while
// it is read, is a ParseError naming the file, never std::bad_alloc.
#pragma once

#include <act/core/error.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace act {

/// The default limit of read_text_file: 256 MiB (the largest shared CMU file, 60_01_scaled.bvh,
/// is 2.9 MB).
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{256} << 20;

/// Reads a whole file. Throws ParseError (line 0) when it cannot be opened or read, or when it
/// holds more than `max_bytes`.
inline std::string read_text_file(const std::filesystem::path& file, std::size_t max_bytes = kMaxTextFileBytes) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw ParseError(file.string(), 0, "cannot open: no such regular file");
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) throw ParseError(file.string(), 0, "cannot read (size unknown: " + ec.message() + ")");
  if (size > max_bytes)
    throw ParseError(file.string(), 0, "file is " + std::to_string(size) + " bytes, over the limit of " +
                                           std::to_string(max_bytes) + " bytes (docs/skeleton.md, resource limits)");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ParseError(file.string(), 0, "cannot open for reading");
  std::string text(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(text.data(), static_cast<std::streamsize>(size)))
    throw ParseError(file.string(), 0, "read failed (file shorter than its size, or changed while read)");
  if (in.peek() != std::char_traits<char>::eof())
    throw ParseError(file.string(), 0, "file grew while it was read");
  return text;
}

}  // namespace act
