// act_apps/clips.hpp: the one clip lookup of the apps (issue 13, four copies before).
//
//   find_clip("02_01")              a file as given, else $ACT_MOCAP_DIR/02_01{,.amc,.bvh,.c3d}
//   find_clip("synthetic:walker")   the built-in subject (act/mocap/synthetic.hpp): no data needed
//   clip_set("slow") / ("fast")     the paper's sets (act/mocap/clip_sets.hpp) in $ACT_MOCAP_DIR
//   clip_set("synthetic")           the walker and the dancer
//   load(clip)                      the 13-joint sequence at the clip's own rate
//   ->check(clip_exists())          the CLI11 check of a clip option
// Errors are std::runtime_error naming what was asked and where it was looked for.
#pragma once

#include <act/mocap/clip_sets.hpp>
#include <act/mocap/load.hpp>
#include <act/mocap/synthetic.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace act::apps {

inline constexpr std::string_view kSyntheticPrefix = "synthetic:";

/// A clip to replay: a file, or a built-in synthetic subject.
struct ClipSource {
  std::string name;                                 ///< for tables and directories: the file stem, or walker / dancer
  std::filesystem::path file;                       ///< empty for a synthetic subject
  std::optional<mocap::SyntheticMotion> synthetic;  ///< set for a synthetic subject
};

/// $ACT_MOCAP_DIR, or empty when unset.
inline std::filesystem::path mocap_dir() {
  const char* d = std::getenv("ACT_MOCAP_DIR");
  return d != nullptr ? std::filesystem::path(d) : std::filesystem::path();
}

inline ClipSource synthetic_source(mocap::SyntheticMotion m) { return {std::string(mocap::to_string(m)), {}, m}; }

/// Resolves one clip argument (see the file comment). `dir` (default $ACT_MOCAP_DIR) is
/// where bare names are looked up.
inline ClipSource find_clip(const std::string& arg, const std::filesystem::path& dir = mocap_dir()) {
  namespace fs = std::filesystem;
  if (arg.rfind(kSyntheticPrefix, 0) == 0) {
    const std::string m = arg.substr(kSyntheticPrefix.size());
    for (const mocap::SyntheticMotion s : {mocap::SyntheticMotion::walker, mocap::SyntheticMotion::dancer})
      if (m == mocap::to_string(s)) return synthetic_source(s);
    throw std::runtime_error("clip '" + arg + "': unknown synthetic subject (synthetic:walker or synthetic:dancer)");
  }
  std::error_code ec;
  const fs::path p(arg);
  if (fs::is_regular_file(p, ec)) return {p.stem().string(), p, std::nullopt};
  if (!dir.empty()) {
    for (const char* ext : {"", ".amc", ".bvh", ".c3d"}) {
      const fs::path q = dir / (arg + ext);
      if (fs::is_regular_file(q, ec)) return {q.stem().string(), q, std::nullopt};
    }
    throw std::runtime_error("clip '" + arg + "' is not a file, nor in ACT_MOCAP_DIR=" + dir.string() + " (as " + arg + ", " +
                             arg + ".amc, " + arg + ".bvh or " + arg + ".c3d)");
  }
  throw std::runtime_error("clip '" + arg + "' is not a file, and ACT_MOCAP_DIR is not set to look it up by name "
                           "(synthetic:walker and synthetic:dancer need no data)");
}

/// A CLI11 check that the option names a clip find_clip() resolves (its message says why not).
inline CLI::Validator clip_exists() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        try {
          (void)find_clip(s);
        } catch (const std::exception& e) {
          return e.what();
        }
        return {};
      },
      "CLIP", "CLIP");
}

/// The names of the clip sets clip_set() knows.
inline std::vector<std::string> clip_set_names() { return {"slow", "fast", "heldout", "synthetic"}; }

/// The clips of a named set; the CMU sets are looked up in `dir` (default $ACT_MOCAP_DIR).
inline std::vector<ClipSource> clip_set(const std::string& set, const std::filesystem::path& dir = mocap_dir()) {
  std::vector<ClipSource> out;
  if (set == "synthetic") {
    out.push_back(synthetic_source(mocap::SyntheticMotion::walker));
    out.push_back(synthetic_source(mocap::SyntheticMotion::dancer));
  } else if (set == "slow" || set == "fast" || set == "heldout") {
    if (dir.empty()) throw std::runtime_error("set '" + set + "' is CMU clips: set ACT_MOCAP_DIR to their directory");
    const auto add = [&](const auto& names) {
      for (std::string_view n : names) out.push_back(find_clip(std::string(n), dir));
    };
    if (set == "slow") add(mocap::kSlowClips);
    else if (set == "fast") add(mocap::kFastClips);
    else add(mocap::kHeldOutClips);
  } else {
    throw std::runtime_error("unknown clip set '" + set + "' (slow, fast, heldout or synthetic)");
  }
  return out;
}

/// Every .amc, .bvh and .c3d file of a directory, in name order.
inline std::vector<ClipSource> clips_in(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error("'" + dir.string() + "' is not a directory");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && (e.path().extension() == ".amc" || e.path().extension() == ".bvh" || e.path().extension() == ".c3d"))
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<ClipSource> out;
  for (const fs::path& f : files) out.push_back({f.stem().string(), f, std::nullopt});
  return out;
}

/// The 13-joint sequence of a clip at its own rate (synthetic: 120 Hz, 20 s).
inline SkeletonSequence<double> load(const ClipSource& c, const mocap::LoadParams& opt = {}) {
  if (c.synthetic) return mocap::synthetic_clip(*c.synthetic);
  return mocap::load_clip(c.file, opt);
}

}  // namespace act::apps
