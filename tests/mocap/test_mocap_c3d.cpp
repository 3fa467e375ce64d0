// The C3D reader (act/mocap/c3d.hpp) and its 13-joint map (c3d_markers.hpp):
// - number formats: Intel, DEC (VAX F reals, checked against the VAX encoding of known
//   values) and MIPS files, reals and scaled integers, written here and read back;
// - the CMU files: 135_02 (subject 135, whose AMC 135_06 is shared) gives the same shank,
//   upper arm and head-above-hip as the AMC within 3 cm (the markers sit on the skin, the
//   AMC's joints on a fitted skeleton: measured 0.3-0.7 cm); both load through load_clip;
// - frame counts as c3d.org says to read them (a 0-based header, POINT:FRAMES as a real and
//   POINT:LONG_FRAMES past 65535 frames);
// - bad files: truncations, a wrong key or processor byte, counts that disagree, overlapping
//   or backward parameter records, a missing label, a non-finite seen point, limits, random
//   garbling: a ParseError naming the file and the byte, never a crash; an unseen marker
//   (residual -1, -0 or >= 32768, or at the origin) makes only its joints invalid.
#include <act/mocap/c3d.hpp>
#include <act/mocap/c3d_markers.hpp>
#include <act/mocap/clip_stats.hpp>
#include <act/mocap/load.hpp>

#include "check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using act::Joint;
using act::mocap::C3dProcessor;

namespace {

/// A small C3D writer for the tests: one parameter block, data from block 3.
struct C3dSpec {
  C3dProcessor proc = C3dProcessor::intel;
  bool real = true;
  float scale = 0.1f;  // the integer format's POINT scale (> 0); reals store -scale
  float rate = 120;
  std::string units = "mm";
  std::vector<std::string> labels;
  std::vector<std::vector<Eigen::Vector3f>> frames;  // frames x points
  std::vector<std::vector<bool>> seen;               // empty = all seen
  float unseen_residual = -1;                        // the residual word of an unseen point (reals)
  int analog_words = 0;
  unsigned first = 1;                                // the header's first frame
  unsigned header_last = 0;                          // the header's last frame (0: first + frames - 1)
  struct Param { std::string name; int type; std::vector<int> dims; std::string data; };
  std::vector<Param> extra;                          // more POINT parameters, after LABELS
};

struct Writer {
  explicit Writer(C3dProcessor p) : proc(p) {}
  C3dProcessor proc;
  std::string out;
  std::vector<std::pair<std::string, std::size_t>> offset_word;  // each parameter's offset word
  void u8(unsigned v) { out.push_back(static_cast<char>(v & 0xff)); }
  void u16(unsigned v) {
    if (proc == C3dProcessor::mips) { u8(v >> 8); u8(v); }
    else { u8(v); u8(v >> 8); }
  }
  void real(float f) {
    std::uint32_t w;
    if (proc == C3dProcessor::dec) f *= 4.0f;  // VAX F = the IEEE bits of 4x the value (bias 129)
    std::memcpy(&w, &f, 4);
    if (proc == C3dProcessor::mips) { u8(w >> 24); u8(w >> 16); u8(w >> 8); u8(w); }
    else if (proc == C3dProcessor::intel) { u8(w); u8(w >> 8); u8(w >> 16); u8(w >> 24); }
    else { u8(w >> 16); u8(w >> 24); u8(w); u8(w >> 8); }  // the two words swapped
  }
  void pad_to(std::size_t n) { out.resize(n, '\0'); }
};

std::vector<std::pair<std::string, std::size_t>> last_offsets;  // of the last file written

/// Where the offset word of parameter `name` is in the last file written.
std::size_t offset_word_of(const std::string& name) {
  for (const auto& o : last_offsets)
    if (o.first == name) return o.second;
  std::abort();
}

std::string write_c3d(const C3dSpec& s) {
  Writer w(s.proc);
  const unsigned points = static_cast<unsigned>(s.labels.size());
  const unsigned frames = static_cast<unsigned>(s.frames.size());
  // Header block.
  w.u8(2);
  w.u8(0x50);
  w.u16(points);
  w.u16(static_cast<unsigned>(s.analog_words));
  w.u16(s.first);
  w.u16(s.header_last != 0 ? s.header_last : s.first + frames - 1);
  w.u16(0);
  w.real(s.real ? -s.scale : s.scale);
  w.u16(3);
  w.u16(0);
  w.real(s.rate);
  w.pad_to(512);
  // Parameter section.
  w.u8(1);
  w.u8(0x50);
  w.u8(1);
  w.u8(s.proc == C3dProcessor::intel ? 84 : s.proc == C3dProcessor::dec ? 85 : 86);
  auto group = [&](int id, const std::string& name) {
    w.u8(static_cast<unsigned>(name.size()));
    w.u8(static_cast<unsigned>(-id));
    w.out += name;
    w.u16(3);  // offset word, then an empty description
    w.u8(0);
  };
  auto param = [&](int id, const std::string& name, int type, std::vector<int> dims, const std::string& data) {
    w.u8(static_cast<unsigned>(name.size()));
    w.u8(static_cast<unsigned>(id));
    w.out += name;
    w.offset_word.emplace_back(name, w.out.size());
    w.u16(static_cast<unsigned>(2 + 2 + dims.size() + data.size() + 1));
    w.u8(static_cast<unsigned>(type));
    w.u8(static_cast<unsigned>(dims.size()));
    for (int d : dims) w.u8(static_cast<unsigned>(d));
    w.out += data;
    w.u8(0);
  };
  auto u16_bytes = [&](unsigned v) { Writer t(s.proc); t.u16(v); return t.out; };
  auto real_bytes = [&](float v) { Writer t(s.proc); t.real(v); return t.out; };
  group(1, "POINT");
  param(1, "USED", 2, {}, u16_bytes(points));
  param(1, "RATE", 4, {}, real_bytes(s.rate));
  param(1, "UNITS", -1, {static_cast<int>(s.units.size())}, s.units);
  std::string labels;
  for (const auto& l : s.labels) labels += (l + std::string(8, ' ')).substr(0, 8);
  param(1, "LABELS", -1, {8, static_cast<int>(points)}, labels);
  for (const auto& e : s.extra) param(1, e.name, e.type, e.dims, e.data);
  w.u8(0);
  w.u8(0);
  if (w.out.size() > 1024) std::abort();  // the test writer has one parameter block
  w.pad_to(1024);
  // Data.
  for (unsigned f = 0; f < frames; ++f) {
    for (unsigned m = 0; m < points; ++m) {
      const bool seen = s.seen.empty() || s.seen[f][m];
      const Eigen::Vector3f& p = s.frames[f][m];
      if (s.real) {
        for (int k = 0; k < 3; ++k) w.real(p[k]);
        w.real(seen ? 0.0f : s.unseen_residual);
      } else {
        for (int k = 0; k < 3; ++k) w.u16(static_cast<unsigned>(static_cast<std::int16_t>(std::lround(p[k] / s.scale))));
        w.u16(seen ? 0u : 0xffffu);
      }
    }
    for (int a = 0; a < s.analog_words; ++a) s.real ? w.real(7.0f) : w.u16(7);
  }
  w.pad_to((w.out.size() + 511) / 512 * 512);
  last_offsets = w.offset_word;
  return w.out;
}

/// CMU's 41 labels with a subject prefix, and a standing pose placing each where it belongs
/// (facing +x, z up, mm): enough for the 13-joint map.
C3dSpec cmu_like(int frames) {
  C3dSpec s;
  struct M { const char* n; float x, y, z; };
  const M ms[] = {{"LFHD", 80, 70, 1600},  {"RFHD", 80, -70, 1600}, {"LBHD", -90, 60, 1610}, {"RBHD", -90, -60, 1610},
                  {"C7", -60, 0, 1450},    {"CLAV", 60, 0, 1400},   {"LSHO", 0, 180, 1430},  {"RSHO", 0, -180, 1430},
                  {"LELB", -10, 220, 1130}, {"RELB", -10, -220, 1130}, {"LWRA", 30, 210, 880}, {"LWRB", 0, 240, 880},
                  {"RWRA", 30, -210, 880}, {"RWRB", 0, -240, 880},   {"LFWT", 70, 120, 1000},  {"RFWT", 70, -120, 1000},
                  {"LBWT", -90, 80, 1020}, {"RBWT", -90, -80, 1020},  {"LKNE", 30, 130, 520},   {"RKNE", 30, -130, 520},
                  {"LANK", -20, 120, 90},  {"RANK", -20, -120, 90},   {"LTOE", 120, 110, 30},   {"RTOE", 120, -110, 30}};
  for (const M& m : ms) s.labels.push_back(std::string("sub:") + m.n);
  for (int f = 0; f < frames; ++f) {
    std::vector<Eigen::Vector3f> row;
    for (const M& m : ms) row.emplace_back(m.x + 10.0f * float(f), m.y, m.z);  // walking +x at 1.2 m/s
    s.frames.push_back(row);
  }
  return s;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double median_length(const act::SkeletonSequence<double>& s, Joint a, Joint b) {
  std::vector<double> v;
  for (const auto& f : s.frames) v.push_back((f.positions.col(act::index(a)) - f.positions.col(act::index(b))).norm());
  return median(v);
}

double median_height_above(const act::SkeletonSequence<double>& s, Joint a, Joint b) {
  std::vector<double> v;
  for (const auto& f : s.frames) v.push_back(f.positions(2, act::index(a)) - f.positions(2, act::index(b)));
  return median(v);
}

}  // namespace

int main() {
  namespace m = act::mocap;
  // ---- number formats: VAX F and big-endian values from their definitions ----
  {
    const std::string src = "bytes";
    const char dec_one[] = {char(0x80), char(0x40), 0, 0};                 // VAX F 1.0: longword 0x00004080
    const char dec_m25[] = {char(0x20), char(0xc1), 0, 0};                 // VAX F -2.5
    const char mips_one[] = {char(0x3f), char(0x80), 0, 0};                // IEEE 1.0, big-endian
    m::detail::C3dBytes d(std::string_view(dec_one, 4), src), d2(std::string_view(dec_m25, 4), src),
        b(std::string_view(mips_one, 4), src);
    d.set_processor(C3dProcessor::dec);
    d2.set_processor(C3dProcessor::dec);
    b.set_processor(C3dProcessor::mips);
    ACT_CHECK(d.real(0) == 1.0f);
    ACT_CHECK(d2.real(0) == -2.5f);
    ACT_CHECK(b.real(0) == 1.0f);
    ACT_CHECK(b.u16(0) == 0x3f80);
    const char dec_big[] = {char(0x80), char(0x7f), 0, 0};  // VAX F exponent 255: 2^126, not infinity
    m::detail::C3dBytes d3(std::string_view(dec_big, 4), src);
    d3.set_processor(C3dProcessor::dec);
    ACT_CHECK(d3.real(0) == std::ldexp(1.0f, 126));
  }
  // ---- written files read back, every processor and both point formats ----
  for (const C3dProcessor proc : {C3dProcessor::intel, C3dProcessor::dec, C3dProcessor::mips}) {
    for (const bool real : {true, false}) {
      C3dSpec s = cmu_like(30);
      s.proc = proc;
      s.real = real;
      s.analog_words = 3;
      s.seen.assign(30, std::vector<bool>(s.labels.size(), true));
      s.seen[4][0] = false;  // LFHD unseen in frame 4
      const m::C3dFile f = m::parse_c3d(write_c3d(s), "written.c3d");
      ACT_CHECK(f.processor == proc && f.real_data == real);
      ACT_CHECK(f.frames == 30 && f.points() == s.labels.size());
      ACT_CHECK_NEAR(f.rate_hz, 120.0, 1e-9);
      ACT_CHECK(f.labels[0] == "sub:LFHD" && f.marker("lfhd") == 0 && f.marker("RANK") == 21 && f.marker("XXXX") == f.points());
      double worst = 0;
      for (std::size_t fr = 0; fr < 30; ++fr)
        for (std::size_t k = 0; k < f.points(); ++k)
          worst = std::max(worst, double((f.point(fr, k) - s.frames[fr][k].cast<double>()).cwiseAbs().maxCoeff()));
      ACT_CHECK(worst <= (real ? 0.0 : 0.05 + 1e-6));  // integers: half the 0.1 mm scale
      ACT_CHECK(!f.is_valid(4, 0) && f.is_valid(4, 1) && f.is_valid(5, 0));
      const auto seq = m::c3d_to_sequence(f, "written.c3d");
      ACT_CHECK(seq.size() == 30 && seq.frame_rate_hz == f.rate_hz);
      ACT_CHECK_NEAR(seq.times[10], 10.0 / 120.0, 1e-12);
      // The unseen head marker: head and nose invalid in that frame only.
      ACT_CHECK(!seq.frames[4].is_valid(Joint::head) && !seq.frames[4].is_valid(Joint::nose));
      ACT_CHECK(seq.frames[4].valid.count() == 11 && seq.frames[5].all_valid());
      // Where the map puts the joints (metres, z up): the pelvis markers' centre, the wrist bars'
      // midpoints, the head band's centre, the nose in front of it and below.
      const auto& j = seq.frames[0];
      auto at = [&](Joint jt) { return Eigen::Vector3d(j.positions.col(act::index(jt))); };
      ACT_CHECK((at(Joint::hip) - Eigen::Vector3d(-0.010, 0, 1.010)).norm() < 1e-4);
      ACT_CHECK((at(Joint::left_hand) - Eigen::Vector3d(0.015, 0.225, 0.880)).norm() < 1e-4);
      ACT_CHECK((at(Joint::head) - Eigen::Vector3d(-0.005, 0, 1.605)).norm() < 1e-4);
      ACT_CHECK(at(Joint::nose).x() > at(Joint::head).x() + 0.09 && at(Joint::nose).z() < at(Joint::head).z() - 0.1);
      ACT_CHECK(at(Joint::left_shoulder).z() < 1.43 - 0.04 && at(Joint::left_shoulder).y() > 0.17);
      ACT_CHECK((at(Joint::left_foot) - Eigen::Vector3d(-0.020, 0.120, 0.090)).norm() < 1e-4);
    }
  }
  // ---- bad written files ----
  {
    const std::string good = write_c3d(cmu_like(20));
    auto with = [&](std::size_t at, unsigned char v) {
      std::string b = good;
      b[at] = static_cast<char>(v);
      return b;
    };
    ACT_CHECK_THROWS(m::parse_c3d(good.substr(0, 300), "t.c3d"), act::ParseError, "t.c3d: byte 0: file ends inside the header");
    ACT_CHECK_THROWS(m::parse_c3d(good.substr(0, 600), "t.c3d"), act::ParseError, "byte 512: file ends inside the parameter section");
    ACT_CHECK_THROWS(m::parse_c3d(good.substr(0, good.size() - 512), "t.c3d"), act::ParseError, "the data section needs 20 frames");
    ACT_CHECK_THROWS(m::parse_c3d(with(1, 0x51), "t.c3d"), act::ParseError, "not a C3D file");
    ACT_CHECK_THROWS(m::parse_c3d(with(512 + 3, 99), "t.c3d"), act::ParseError, "byte 515: processor type 99");
    ACT_CHECK_THROWS(m::parse_c3d(with(0, 1), "t.c3d"), act::ParseError, "parameter section block 1");
    ACT_CHECK_THROWS(m::parse_c3d(with(2, 23), "t.c3d"), act::ParseError, "header says 23 points, POINT:USED 24");
    ACT_CHECK_THROWS(m::parse_c3d(with(8, 0), "t.c3d"), act::ParseError, "no frames");
    ACT_CHECK_THROWS(m::parse_c3d(with(16, 0), "t.c3d"), act::ParseError, "data section block 0");
    {
      act::mocap::MocapLimits lim;
      lim.max_frames = 10;
      ACT_CHECK_THROWS(m::parse_c3d(good, "t.c3d", lim), act::ParseError, "20 frames, over the limit of 10");
    }
    {  // a seen point with a NaN coordinate; unseen, the same NaN is no error
      C3dSpec s = cmu_like(20);
      s.frames[3][5].x() = std::nanf("");
      ACT_CHECK_THROWS(m::parse_c3d(write_c3d(s), "t.c3d"), act::ParseError, "frame 3, point 5 'sub:CLAV': a seen point");
      s.seen.assign(20, std::vector<bool>(s.labels.size(), true));
      s.seen[3][5] = false;
      ACT_CHECK(!m::parse_c3d(write_c3d(s), "t.c3d").is_valid(3, 5));
    }
    {  // a missing marker the map needs
      C3dSpec s = cmu_like(5);
      s.labels[0] = "sub:XXXX";
      const m::C3dFile f = m::parse_c3d(write_c3d(s), "t.c3d");
      ACT_CHECK_THROWS(m::c3d_to_sequence(f, "t.c3d"), act::ParseError, "t.c3d: no marker labelled LFHD");
    }
    {  // units
      C3dSpec s = cmu_like(5);
      s.units = "m";
      for (auto& row : s.frames)
        for (auto& p : row) p /= 1000.0f;
      const auto seq = m::c3d_to_sequence(m::parse_c3d(write_c3d(s), "t.c3d"), "t.c3d");
      ACT_CHECK_NEAR(seq.frames[0].positions(2, act::index(Joint::hip)), 1.010, 1e-6);
      s.units = "ft";
      ACT_CHECK_THROWS(m::parse_c3d(write_c3d(s), "t.c3d"), act::ParseError, "POINT:UNITS 'ft'");
    }
    {  // frame counts: a 0-based header; POINT:FRAMES as a real, and LONG_FRAMES, past 65535
      C3dSpec s = cmu_like(20);
      s.first = 0;
      ACT_CHECK(m::parse_c3d(write_c3d(s), "t.c3d").frames == 20);
      C3dSpec big;
      big.labels = {"A", "B"};
      big.frames.assign(70000, std::vector<Eigen::Vector3f>(2, Eigen::Vector3f(1, 2, 3)));
      big.header_last = 65535;  // a 16-bit header cannot say more
      Writer t(C3dProcessor::intel);
      t.real(70000.0f);
      big.extra.push_back({"FRAMES", 4, {}, t.out});
      ACT_CHECK(m::parse_c3d(write_c3d(big), "big.c3d").frames == 70000);
      Writer u(C3dProcessor::intel);
      u.u16(65535);
      big.extra[0] = {"FRAMES", 2, {}, u.out};
      big.extra.push_back({"LONG_FRAMES", 4, {}, t.out});
      ACT_CHECK(m::parse_c3d(write_c3d(big), "big.c3d").frames == 70000);
      big.extra.pop_back();  // FRAMES at 65535 and nothing longer: 65535 frames (the data has more)
      ACT_CHECK(m::parse_c3d(write_c3d(big), "big.c3d").frames == 65535);
      Writer v(C3dProcessor::intel);
      v.real(80000.0f);
      big.extra = {{"FRAMES", 4, {}, v.out}};
      ACT_CHECK_THROWS(m::parse_c3d(write_c3d(big), "big.c3d"), act::ParseError, "the data section needs 80000 frames");
    }
    {  // records may not overlap (a file cannot multiply its size), nor point backwards
      std::string b = write_c3d(cmu_like(5));
      const std::size_t at = offset_word_of("LABELS");
      b[at] = 10;  // LABELS's data (192 bytes) now runs into the next record
      b[at + 1] = 0;
      ACT_CHECK_THROWS(m::parse_c3d(b, "t.c3d"), act::ParseError, "parameter LABELS: 192 data bytes run past its record");
      b[at] = static_cast<char>(0xf0);
      b[at + 1] = static_cast<char>(0xff);
      ACT_CHECK_THROWS(m::parse_c3d(b, "t.c3d"), act::ParseError, "byte " + std::to_string(at) + ": parameter record offset -16 points backwards");
      b[at] = static_cast<char>(0xf0);
      b[at + 1] = 0x7f;
      ACT_CHECK_THROWS(m::parse_c3d(b, "t.c3d"), act::ParseError, "runs past the parameter section");
    }
    {  // unseen points: a residual of -0, 40000 (negative as a 16-bit integer), zeros at the origin
      for (const float r : {-0.0f, 40000.0f}) {
        C3dSpec s = cmu_like(5);
        s.seen.assign(5, std::vector<bool>(s.labels.size(), true));
        s.seen[2][3] = false;
        s.unseen_residual = r;
        const m::C3dFile f = m::parse_c3d(write_c3d(s), "t.c3d");
        ACT_CHECK(!f.is_valid(2, 3) && f.is_valid(2, 2));
      }
      C3dSpec s = cmu_like(5);
      s.frames[1][7] = Eigen::Vector3f::Zero();
      ACT_CHECK(!m::parse_c3d(write_c3d(s), "t.c3d").is_valid(1, 7));
      s.units = std::string("\0mm ", 4);  // fixed-width strings padded with NULs or blanks
      ACT_CHECK(m::parse_c3d(write_c3d(s), "t.c3d").metres_per_unit == 1e-3);
    }
    // Random garbling of the header and parameter blocks: a result or a ParseError, nothing else.
    std::mt19937 rng(5);
    int parsed = 0, refused = 0;
    for (int t = 0; t < 3000; ++t) {
      std::string b = good;
      const int flips = 1 + int(rng() % 6);
      for (int k = 0; k < flips; ++k) b[rng() % (k == 0 ? b.size() : 1024)] = static_cast<char>(rng() & 0xff);
      if (rng() % 4 == 0) b.resize(rng() % b.size());
      try {
        const m::C3dFile f = m::parse_c3d(b, "g.c3d");
        ACT_CHECK(f.xyz.size() == f.frames * f.points() * 3 && f.valid.size() == f.frames * f.points());
        ++parsed;
      } catch (const act::ParseError& e) {
        ++refused;
        if (std::string(e.what()).rfind("g.c3d: ", 0) != 0) ACT_CHECK(!"ParseError names the file");
      }
    }
    std::printf("garbled: %d parsed, %d refused\n", parsed, refused);
    ACT_CHECK(parsed + refused == 3000 && refused > 100);
  }
  // ---- the CMU files ----
  const char* dir_env = std::getenv("ACT_MOCAP_DIR");
  if (dir_env == nullptr || !fs::is_directory(dir_env)) {
    std::printf("ACT_MOCAP_DIR not set: the CMU part skipped\n");
    return act::test::finish();
  }
  const fs::path dir(dir_env);
  {
    const m::C3dFile f = m::load_c3d(dir / "135_02.c3d");
    ACT_CHECK(f.processor == C3dProcessor::intel && f.real_data && f.frames == 5202 && f.points() == 41);
    ACT_CHECK_NEAR(f.rate_hz, 120.0, 1e-9);
    ACT_CHECK(f.labels[0] == "male:LFHD" && f.labels[40] == "male:RMT5");
    const auto c3d = m::load_clip(dir / "135_02.c3d");
    const auto amc = m::load_clip(dir / "135_06.amc");  // the same subject's fitted skeleton
    bool all_valid = true;
    for (const auto& fr : c3d.frames) all_valid = all_valid && fr.all_valid();
    ACT_CHECK(all_valid && c3d.size() == 5202);
    ACT_CHECK_NEAR(c3d.duration(), 5201.0 / 120.0, 1e-9);
    const double shank_c = median_length(c3d, Joint::left_knee, Joint::left_foot), shank_a = median_length(amc, Joint::left_knee, Joint::left_foot);
    const double arm_c = median_length(c3d, Joint::left_shoulder, Joint::left_elbow), arm_a = median_length(amc, Joint::left_shoulder, Joint::left_elbow);
    const double head_c = median_height_above(c3d, Joint::head, Joint::hip), head_a = median_height_above(amc, Joint::head, Joint::hip);
    std::printf("subject 135, C3D 135_02 vs AMC 135_06: shank %.3f / %.3f m, upper arm %.3f / %.3f m, head above hip %.3f / %.3f m\n",
                shank_c, shank_a, arm_c, arm_a, head_c, head_a);
    ACT_CHECK_NEAR(shank_c, shank_a, 0.03);
    ACT_CHECK_NEAR(arm_c, arm_a, 0.03);
    ACT_CHECK_NEAR(head_c, head_a, 0.03);
    const auto st = m::clip_stats(c3d);
    std::printf("135_02: stature %.3f m, mean root speed %.2f m/s, feet on floor %.3f\n", st.stature_m, st.mean_root_speed,
                st.feet_on_floor_fraction);
    ACT_CHECK(st.stature_m > 1.4 && st.stature_m < 2.1 && st.feet_on_floor_fraction > 0.6);
  }
  {
    const auto s = m::load_clip(dir / "85_02.c3d");
    const auto st = m::clip_stats(s);
    std::printf("85_02: %zu frames, stature %.3f m, mean root speed %.2f m/s\n", st.frames, st.stature_m, st.mean_root_speed);
    ACT_CHECK(s.size() == 810 && st.never_valid.none() && st.stature_m > 1.4 && st.stature_m < 2.1);
    // Truncated copies of the real file: each a ParseError naming it.
    const std::string bytes = read_bytes(dir / "85_02.c3d");
    for (const std::size_t n : {std::size_t(0), std::size_t(511), std::size_t(1500), std::size_t(9728), bytes.size() - 1})
      ACT_CHECK_THROWS(m::parse_c3d(bytes.substr(0, n), "85_02 cut"), act::ParseError, "85_02 cut: byte ");
  }
  return act::test::finish();
}
