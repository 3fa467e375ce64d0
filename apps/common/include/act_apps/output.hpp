// act_apps/output.hpp: output paths checked before any work (issue 13), and the list of the
// files an app actually wrote, for its final message.
//
//   app.add_option("--out", o.out)->check(output_dir());      a directory that can be written
//   app.add_option("--csv", o.csv)->check(output_file());     a file that can be written
//   WrittenFiles w; w.add(dir / "summary.json"); ... std::cout << w.summary(dir);
// The checks create nothing: a run that fails later leaves no empty directory behind.
#pragma once

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <system_error>
#include <vector>

namespace act::apps {

namespace detail {

inline bool writable_dir(const std::filesystem::path& d) {
  std::error_code ec;
  return std::filesystem::is_directory(d, ec) && ::access(d.c_str(), W_OK | X_OK) == 0;
}

/// Why `dir` cannot become an output directory ("" when it can): it must be a writable
/// directory, or not exist below a writable directory (it is created when written to).
inline std::string output_dir_problem(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) return "an empty path is not a directory";
  std::error_code ec;
  const fs::path abs = fs::absolute(dir, ec);
  if (ec) return "'" + dir.string() + "': " + ec.message();
  fs::path p = abs;
  while (!fs::exists(p, ec)) {
    if (!p.has_parent_path() || p.parent_path() == p) return "no existing directory above '" + dir.string() + "'";
    p = p.parent_path();
  }
  if (!fs::is_directory(p, ec))
    return "'" + p.string() + "' is not a directory" + (p == abs ? "" : " (cannot create '" + dir.string() + "' under it)");
  if (!writable_dir(p)) return "cannot write in '" + p.string() + "'" + (p == abs ? "" : " (to create '" + dir.string() + "')");
  return {};
}

/// Why `file` cannot be written ("" when it can): its directory must exist and be writable,
/// and the file, when it exists, must be a writable regular file.
inline std::string output_file_problem(const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  if (file.empty() || file.filename().empty()) return "'" + file.string() + "' is not a file name";
  std::error_code ec;
  if (fs::exists(file, ec)) {
    if (!fs::is_regular_file(file, ec)) return "'" + file.string() + "' exists and is not a regular file";
    if (::access(file.c_str(), W_OK) != 0) return "cannot write '" + file.string() + "'";
    return {};
  }
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) return "directory '" + dir.string() + "' of '" + file.string() + "' does not exist";
  if (!writable_dir(dir)) return "cannot write in directory '" + dir.string() + "'";
  return {};
}

}  // namespace detail

/// CLI11 validator: the value is a directory the app can write (or create) its results in.
inline CLI::Validator output_dir() {
  return CLI::Validator([](std::string& s) { return detail::output_dir_problem(s); }, "DIR (written)", "OUTPUT_DIR");
}

/// CLI11 validator: the value is a file the app can write.
inline CLI::Validator output_file() {
  return CLI::Validator([](std::string& s) { return detail::output_file_problem(s); }, "FILE (written)", "OUTPUT_FILE");
}

/// The files a run wrote, for its last message: only what exists and is not empty is listed.
class WrittenFiles {
 public:
  /// Records `file` when it exists with at least one byte; returns whether it did.
  bool add(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec) || std::filesystem::file_size(file, ec) == 0 || ec) return false;
    files_.insert(file.lexically_normal());
    return true;
  }
  bool empty() const noexcept { return files_.empty(); }
  std::size_t size() const noexcept { return files_.size(); }

  /// "DIR/a.json, DIR/b.dat; in each of the N clip directories (x, y): a.csv, b.png" style text:
  /// the files directly in `root`, then the files of its subdirectories, grouped when every
  /// subdirectory holds the same names.
  std::string summary(const std::filesystem::path& root) const {
    namespace fs = std::filesystem;
    const fs::path r = root.lexically_normal();
    std::vector<std::string> top;
    std::map<std::string, std::set<std::string>> sub;  // subdirectory -> names
    std::vector<std::string> other;
    for (const fs::path& f : files_) {
      const fs::path rel = f.lexically_relative(r);
      if (rel.empty() || *rel.begin() == "..") other.push_back(f.string());
      else if (std::distance(rel.begin(), rel.end()) == 1) top.push_back(rel.string());
      else sub[rel.begin()->string()].insert(rel.lexically_relative(*rel.begin()).string());
    }
    std::string out;
    auto list = [](const auto& names) {
      std::string s;
      for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
      return s;
    };
    if (!top.empty()) out += r.string() + "/{" + list(top) + "}";
    bool same = !sub.empty();
    for (const auto& [d, names] : sub) same = same && names == sub.begin()->second;
    if (same && sub.size() > 1) {
      std::vector<std::string> dirs;
      for (const auto& [d, names] : sub) dirs.push_back(d);
      out += (out.empty() ? "" : "; ") + std::string("in each of ") + r.string() + "/{" + list(dirs) + "}: " + list(sub.begin()->second);
    } else {
      for (const auto& [d, names] : sub) out += (out.empty() ? "" : "; ") + (r / d).string() + "/{" + list(names) + "}";
    }
    for (const std::string& o : other) out += (out.empty() ? "" : ", ") + o;
    return out;
  }

 private:
  std::set<std::filesystem::path> files_;
};

}  // namespace act::apps
