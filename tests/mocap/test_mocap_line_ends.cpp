// CRLF, LF and lone-CR copies of real ASF/AMC and BVH files load to bit-identical
// sequences (SOURCES.md: some CMU copies are CRLF, 131_01.bvh mixes both).
#include <act/mocap/load.hpp>

#include "check.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace fs = std::filesystem;

namespace {
std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
/// The text with every line end (CRLF, LF or CR) replaced by `eol`.
std::string with_line_ends(const std::string& t, const std::string& eol) {
  std::string o;
  o.reserve(t.size() + t.size() / 20);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '\r') {
      if (i + 1 < t.size() && t[i + 1] == '\n') ++i;
      o += eol;
    } else if (t[i] == '\n') {
      o += eol;
    } else {
      o += t[i];
    }
  }
  return o;
}
bool identical(const act::SkeletonSequence<double>& a, const act::SkeletonSequence<double>& b) {
  if (a.size() != b.size() || a.frame_rate_hz != b.frame_rate_hz) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.times[i] != b.times[i] || a.frames[i].valid != b.frames[i].valid) return false;
    if (!(a.frames[i].positions.array() == b.frames[i].positions.array()).all()) return false;
  }
  return true;
}
}  // namespace

int main() {
  const fs::path dir = act::test::data_dir("ACT_MOCAP_DIR");
  const fs::path tmp = fs::temp_directory_path() / ("act_mocap_eol_" + std::to_string(std::random_device{}()));
  fs::create_directories(tmp);
  struct Case {
    const char* clip;
    const char* asf;  // nullptr for BVH
  };
  // 02: LF originals; 35: CRLF originals; 131_01.bvh: mixed.
  for (const Case c : {Case{"02_01.amc", "02.asf"}, Case{"35_01.amc", "35.asf"}, Case{"131_01.bvh", nullptr}}) {
    const auto ref = act::mocap::load_clip(dir / c.clip);
    const std::string clip = read(dir / c.clip);
    const std::string asf = c.asf ? read(dir / c.asf) : std::string();
    const bool orig_crlf = clip.find("\r\n") != std::string::npos;
    for (const std::string eol : {"\n", "\r\n", "\r"}) {
      const fs::path sub = tmp / (eol == "\n" ? "lf" : eol == "\r" ? "cr" : "crlf");
      fs::create_directories(sub);
      std::ofstream(sub / c.clip, std::ios::binary) << with_line_ends(clip, eol);
      if (c.asf) std::ofstream(sub / c.asf, std::ios::binary) << with_line_ends(asf, eol);
      const auto s = act::mocap::load_clip(sub / c.clip);
      const bool same = identical(ref, s);
      std::printf("%s (original %s) as %s: %zu frames, %s\n", c.clip, orig_crlf ? "has CRLF" : "LF",
                  sub.filename().c_str(), s.size(), same ? "identical" : "DIFFERENT");
      ACT_CHECK(same);
    }
    // Mixed: ASF in one convention, AMC in the other.
    if (c.asf) {
      const fs::path sub = tmp / "mixed";
      fs::create_directories(sub);
      std::ofstream(sub / c.clip, std::ios::binary) << with_line_ends(clip, "\r\n");
      std::ofstream(sub / c.asf, std::ios::binary) << with_line_ends(asf, "\n");
      ACT_CHECK(identical(ref, act::mocap::load_clip(sub / c.clip)));
    }
  }
  fs::remove_all(tmp);
  return act::test::finish();
}
