// Bad input gives a ParseError naming the file, the line and what was expected, and
// never a crash: corrupted copies of real CMU files (truncated, garbled numbers,
// missing sections, unknown bone, wrong dof count, empty motion, unmappable BVH
// joint), written to a temporary directory, plus random truncations and garbling.
#include <act/mocap/load.hpp>

#include "check.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

/// A text file as lines, each with its own line end (CRLF, LF or none), so copies
/// keep the original's line ends.
struct Lines {
  std::vector<std::string> body, end;

  explicit Lines(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    const std::string t((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::size_t i = 0;
    while (i < t.size()) {
      std::size_t e = t.find('\n', i);
      if (e == std::string::npos) e = t.size();
      std::string l = t.substr(i, e - i), le = e < t.size() ? "\n" : "";
      if (!l.empty() && l.back() == '\r') {
        l.pop_back();
        le = "\r" + le;
      }
      body.push_back(l);
      end.push_back(le);
      i = e + 1;
    }
  }
  /// 1-based number of the first line at or after `from` starting with `prefix` (after blanks).
  std::size_t find(const std::string& prefix, std::size_t from = 1) const {
    for (std::size_t k = from - 1; k < body.size(); ++k) {
      const std::size_t b = body[k].find_first_not_of(" \t");
      if (b != std::string::npos && body[k].compare(b, prefix.size(), prefix) == 0) return k + 1;
    }
    std::fprintf(stderr, "test set-up: no line starting with '%s'\n", prefix.c_str());
    std::exit(2);
  }
  std::string& operator[](std::size_t line) { return body[line - 1]; }
  void erase(std::size_t first, std::size_t last) {  // 1-based, inclusive
    body.erase(body.begin() + long(first - 1), body.begin() + long(last));
    end.erase(end.begin() + long(first - 1), end.begin() + long(last));
  }
  void keep_first(std::size_t n) {
    body.resize(n);
    end.resize(n);
  }
  void write(const fs::path& p) const {
    std::ofstream out(p, std::ios::binary);
    for (std::size_t k = 0; k < body.size(); ++k) out << body[k] << end[k];
  }
};

/// Replaces the `k`-th blank-separated field (0-based) of a line.
void set_field(std::string& line, std::size_t k, const std::string& v) {
  std::size_t i = 0, n = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > b && n++ == k) {
      line.replace(b, i - b, v);
      return;
    }
  }
  std::fprintf(stderr, "test set-up: no field %zu in '%s'\n", k, line.c_str());
  std::exit(2);
}

/// Loading `load` must throw ParseError whose message starts with "<file>:<line>: "
/// (or "<file>: " for line 0) and contains `expected`.
void expect_error(const char* what, const fs::path& load, const fs::path& file, std::size_t line,
                  const std::string& expected) {
  const std::string where = file.string() + (line ? ":" + std::to_string(line) : std::string()) + ": ";
  std::string msg;
  try {
    (void)act::mocap::load_clip(load);
    msg = "(loaded without error)";
  } catch (const act::ParseError& e) {
    msg = e.what();
  } catch (const std::exception& e) {
    msg = std::string("(wrong exception) ") + e.what();
  }
  const bool ok = msg.rfind(where, 0) == 0 && msg.find(expected) != std::string::npos;
  act::test::report(ok, __FILE__, __LINE__, std::string(what) + ": expected '" + where + "...'" + expected + "'...', got: " + msg);
  const std::string dir = file.parent_path().string() + "/";
  for (std::size_t p; (p = msg.find(dir)) != std::string::npos;) msg.replace(p, dir.size(), "");
  std::printf("%-26s %s\n", what, msg.c_str());
}

}  // namespace

int main() {
  const fs::path dir = act::test::data_dir("ACT_MOCAP_DIR");
  const fs::path tmp = fs::temp_directory_path() / ("act_mocap_errors_" + std::to_string(std::random_device{}()));
  fs::create_directories(tmp);
  fs::copy_file(dir / "02.asf", tmp / "02.asf");
  const fs::path amc = tmp / "02_01.amc", asf = tmp / "02.asf", bvh = tmp / "131_01.bvh";
  const Lines amc0(dir / "02_01.amc"), asf0(dir / "02.asf"), bvh0(dir / "131_01.bvh");

  // ---- AMC ---------------------------------------------------------------
  expect_error("missing file", tmp / "nope.amc", tmp / "nope.amc", 0, "cannot open");
  expect_error("unknown extension", tmp / "clip.txt", tmp / "clip.txt", 0, "unknown clip format '.txt'");
  Lines(dir / "02_01.amc").write(tmp / "77_01.amc");
  expect_error("missing skeleton", tmp / "77_01.amc", tmp / "77_01.amc", 0, "no skeleton found: expected one of 77.asf");
  const std::size_t f10 = amc0.find("10"), lfemur10 = amc0.find("lfemur", f10), ltibia10 = amc0.find("ltibia", f10);
  {
    Lines l = amc0;  // truncated frame: frame 10 stops after its lfemur line
    l.keep_first(lfemur10);
    l.write(amc);
    expect_error("truncated frame", amc, amc, lfemur10, "frame 10 (line " + std::to_string(f10) + ") is incomplete: expected every bone with dof once per frame, missing: ltibia");
  }
  {
    Lines l = amc0;  // truncated mid-line
    l.keep_first(lfemur10);
    l[lfemur10] = l[lfemur10].substr(0, l[lfemur10].find(' ', l[lfemur10].find(' ') + 1));
    l.write(amc);
    expect_error("truncated line", amc, amc, lfemur10, "bone 'lfemur' has 3 dof (rx ry rz) in " + asf.string() + ", expected 3 value(s) after the bone name, got 1");
  }
  {
    Lines l = amc0;
    set_field(l[lfemur10], 2, "1.2.3");
    l.write(amc);
    expect_error("garbled number", amc, amc, lfemur10, "expected a number for lfemur ry, got '1.2.3'");
  }
  {
    Lines l = amc0;
    set_field(l[lfemur10], 1, "abc");
    l.write(amc);
    expect_error("non-numeric field", amc, amc, lfemur10, "expected a number for lfemur rx, got 'abc'");
  }
  {
    Lines l = amc0;
    set_field(l[lfemur10], 0, "lfemr");
    l.write(amc);
    expect_error("unknown bone", amc, amc, lfemur10, "unknown bone 'lfemr' (not in skeleton " + asf.string() + ")");
  }
  {
    Lines l = amc0;
    l[ltibia10] += " 0.5";
    l.write(amc);
    expect_error("wrong dof count", amc, amc, ltibia10, "bone 'ltibia' has 1 dof (rx) in " + asf.string() + ", expected 1 value(s) after the bone name, got 2");
  }
  {
    Lines l = amc0;
    l.keep_first(3);
    l.write(amc);
    expect_error("empty motion", amc, amc, 3, "empty motion: expected at least one frame");
  }
  {
    Lines l = amc0;
    l[f10] = "11";
    l.write(amc);
    expect_error("frame number jump", amc, amc, f10, "expected frame number 10, got 11");
  }
  {
    Lines l = amc0;
    l.erase(4, 4);  // the first frame number
    l.write(amc);
    expect_error("no frame number", amc, amc, 4, "expected a frame number line before bone values");
  }
  {
    Lines l = amc0;
    l[lfemur10] = "lfemur 1 2 3\tnan";
    l.write(amc);
    expect_error("extra value", amc, amc, lfemur10, "got 4");
  }

  // ---- ASF (loaded through its AMC) --------------------------------------
  amc0.write(amc);
  const std::size_t hier = asf0.find(":hierarchy"), units = asf0.find(":units"), bonedata = asf0.find(":bonedata");
  {
    Lines l = asf0;
    l.keep_first(hier - 1);
    l.write(asf);
    expect_error("missing :hierarchy", amc, asf, hier - 1, "missing ':hierarchy' section");
  }
  {
    Lines l = asf0;
    l.erase(units, units + 3);
    l.write(asf);
    expect_error("missing :units", amc, asf, bonedata - 4, "':bonedata' before ':units' with 'length'");
  }
  {
    Lines l = asf0;
    l.erase(bonedata, hier - 1);
    l.write(asf);
    expect_error("missing :bonedata", amc, asf, bonedata, "':hierarchy' before ':bonedata'");
  }
  const std::size_t femur = asf0.find("name lfemur"), flen = asf0.find("length", femur), fdof = asf0.find("dof", femur);
  {
    Lines l = asf0;
    set_field(l[flen], 1, "7.x");
    l.write(asf);
    expect_error("garbled ASF number", amc, asf, flen, "expected bone length (number), got '7.x'");
  }
  {
    Lines l = asf0;
    set_field(l[fdof], 3, "qz");
    l.write(asf);
    expect_error("bad dof name", amc, asf, fdof, "expected a dof rx, ry or rz, got 'qz'");
  }
  {
    Lines l = asf0;
    const std::size_t h = l.find("lfemur ltibia", hier);
    l[h] = "lfemur ltibiaX";
    l.write(asf);
    expect_error("unknown bone in hierarchy", amc, asf, h, "unknown bone 'ltibiaX' in :hierarchy");
  }
  {
    Lines l = asf0;  // skeleton with 2 dof for lfemur, motion with 3
    l[fdof] = "    dof rx ry";
    l.erase(fdof + 3, fdof + 3);  // the third limit pair
    l.write(asf);
    const std::size_t lf1 = amc0.find("lfemur");
    expect_error("ASF/AMC dof mismatch", amc, amc, lf1, "bone 'lfemur' has 2 dof (rx ry) in " + asf.string() + ", expected 2 value(s) after the bone name, got 3");
  }
  {
    Lines l = asf0;
    l.erase(femur + 1, femur + 2);  // direction and length of lfemur
    l.write(asf);
    expect_error("bone without direction", amc, asf, femur - 2, "bone 'lfemur' has no 'direction'");
  }
  asf0.write(asf);

  // ---- BVH ---------------------------------------------------------------
  const std::size_t motion = bvh0.find("MOTION"), frames = bvh0.find("Frames:");
  const std::size_t last = bvh0.body.size();
  {
    Lines l = bvh0;
    l.keep_first(last - 100);
    l.write(bvh);
    expect_error("BVH truncated", bvh, bvh, last - 100, "truncated motion: 'Frames: 994' announced, 894 frame lines found");
  }
  {
    Lines l = bvh0;
    l[last] = l[last].substr(0, l[last].size() / 2);
    l[last] = l[last].substr(0, l[last].find_last_of(' '));
    l.write(bvh);
    expect_error("BVH truncated frame", bvh, bvh, last, "frame 994: expected 96 channel values, got");
  }
  {
    Lines l = bvh0;
    set_field(l[frames + 101], 4, "1e");
    l.write(bvh);
    expect_error("BVH garbled number", bvh, bvh, frames + 101, "frame 100, value 5: expected a number, got '1e'");
  }
  {
    Lines l = bvh0;
    l.keep_first(motion - 1);
    l.write(bvh);
    expect_error("BVH missing MOTION", bvh, bvh, motion - 1, "missing MOTION section");
  }
  {
    Lines l = bvh0;
    l.erase(1, 1);
    l.write(bvh);
    expect_error("BVH missing HIERARCHY", bvh, bvh, 1, "expected 'HIERARCHY' on the first line");
  }
  {
    Lines l = bvh0;
    const std::size_t k = l.find("JOINT LeftKnee");
    l[k] = "\t\t\tJOINT LKnee";
    l.write(bvh);
    expect_error("BVH unmappable joint", bvh, bvh, 1, "needed joint 'left_knee' cannot be mapped: expected a BVH joint named 'LeftKnee' (closest skeleton family: cgspeed)");
  }
  {
    Lines l = bvh0;
    l[frames] = "Frames: 0";
    l.write(bvh);
    expect_error("BVH empty motion", bvh, bvh, frames, "empty motion: expected 'Frames:' of at least 1");
  }
  {
    Lines l = bvh0;
    const std::size_t c = l.find("CHANNELS 3", 1);
    set_field(l[c], 4, "Wrotation");
    l.write(bvh);
    expect_error("BVH bad channel", bvh, bvh, c, "expected a channel name (Xposition ... Zrotation), got 'Wrotation'");
  }
  {
    Lines l = bvh0;
    l.erase(motion - 1, motion - 1);  // the root's closing brace
    l.write(bvh);
    expect_error("BVH unclosed hierarchy", bvh, bvh, motion - 2, "hierarchy ends early: expected 'JOINT', 'End Site' or '}'");
  }
  {
    Lines l = bvh0;
    set_field(l[frames + 5], 0, "");  // one value fewer on frame 4 (frames count from 1)
    l.write(bvh);
    expect_error("BVH short frame", bvh, bvh, frames + 5, "frame 4: expected 96 channel values, got 95");
  }

  // ---- never a crash: random truncations and byte garbling -----------------
  std::mt19937 rng(12345);
  int loaded = 0, parse_errors = 0, other = 0;
  for (const auto& [src, dst] : {std::pair{dir / "02_01.amc", amc}, std::pair{dir / "02.asf", asf}, std::pair{dir / "131_01.bvh", bvh}}) {
    std::ifstream in(src, std::ios::binary);
    const std::string orig((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const fs::path target = dst.extension() == ".asf" ? amc : dst;
    for (int it = 0; it < 40; ++it) {
      std::string t = orig;
      if (it % 2 == 0) t.resize(std::uniform_int_distribution<std::size_t>(0, t.size())(rng));
      else
        for (int k = 0; k < 3; ++k)
          t[std::uniform_int_distribution<std::size_t>(0, t.size() - 1)(rng)] = "x-.:{} \n\r9e"[std::uniform_int_distribution<int>(0, 11)(rng)];
      std::ofstream(dst, std::ios::binary) << t;
      try {
        (void)act::mocap::load_clip(target);
        ++loaded;
      } catch (const act::ParseError&) {
        ++parse_errors;
      } catch (...) {
        ++other;
      }
    }
    std::ofstream(dst, std::ios::binary) << orig;
  }
  std::printf("random corruption: %d loaded, %d ParseError, %d other\n", loaded, parse_errors, other);
  ACT_CHECK(other == 0);
  ACT_CHECK(parse_errors > 60);

  fs::remove_all(tmp);
  return act::test::finish();
}
