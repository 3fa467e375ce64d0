// act/mocap/c3d.hpp: the C3D reader (raw 3D marker trajectories, c3d.org's format, as the
// CMU MoCap database ships them next to its ASF/AMC).
//
// A C3D file is 512-byte blocks: a header block, the parameter section (groups and their
// typed parameters: POINT:LABELS, POINT:RATE, POINT:UNITS, ...) and the data section (per
// frame, every point as x, y, z and a residual word, then the analog samples). Numbers are
// stored as the processor that wrote the file did (the parameter section's fourth byte):
// Intel (little-endian IEEE), DEC (little-endian words, VAX F-floating reals) or MIPS
// (big-endian IEEE). Points are 16-bit integers times POINT:SCALE when the scale is > 0,
// reals when it is < 0; a point whose residual word is negative (as a 16-bit integer) or
// that sits at exactly the origin is not valid in that frame (the marker was not seen). The
// frame count is POINT:FRAMES, POINT:LONG_FRAMES, TRIAL's fields or the header's range, in
// c3d.org's order. Analog data is skipped: act reads only the markers.
//
// Everything is checked before it is used, against the file's size and MocapLimits: a
// malformed file is a ParseError that names the file and the byte offset (C3D has no
// lines; `line()` is 0), never a crash or an allocation the file decides (a parameter record
// must hold its own data: records cannot overlap to multiply the file's size).
// Reviewed against c3d.org's user guide and the ezc3d / py-c3d / BTK readers' handling of the
// same details (0-based headers, long frame counts, real residuals, VAX exponent 255).
// The 13-joint map of CMU's marker set is act/mocap/c3d_markers.hpp.
#pragma once

#include <act/core/error.hpp>
#include <act/core/text_file.hpp>
#include <act/mocap/limits.hpp>
#include <act/mocap/text_reader.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace act::mocap {

/// How the writer stored its numbers (the parameter section's processor byte: 84, 85, 86).
enum class C3dProcessor : std::uint8_t { intel, dec, mips };

constexpr std::string_view to_string(C3dProcessor p) noexcept {
  return p == C3dProcessor::intel ? "intel" : p == C3dProcessor::dec ? "dec" : "mips";
}

/// A parameter as stored: its type (-1 char, 1 byte, 2 int16, 4 real), dimensions and data.
struct C3dParameter {
  std::string group, name;  ///< upper-case, as the file spells them
  int type = 0;
  std::vector<int> dims;
  std::string data;         ///< raw bytes, in the file's byte order
};

/// The markers of one C3D file, in the file's lab frame and length unit.
struct C3dFile {
  C3dProcessor processor = C3dProcessor::intel;
  double rate_hz = 0;                  ///< POINT:RATE (the header's when absent)
  double metres_per_unit = 1e-3;       ///< POINT:UNITS (mm when absent)
  bool real_data = false;              ///< points stored as reals (POINT:SCALE < 0)
  std::size_t frames = 0;
  std::vector<std::string> labels;     ///< one per point, blanks trimmed ("" when the file has none)
  std::vector<C3dParameter> parameters;
  std::vector<float> xyz;              ///< frames x points x 3, file units (scale applied)
  std::vector<std::uint8_t> valid;     ///< frames x points: 1 when the point was seen (see the file comment)

  std::size_t points() const noexcept { return labels.size(); }
  Eigen::Vector3d point(std::size_t frame, std::size_t marker) const {
    const float* p = &xyz[(frame * points() + marker) * 3];
    return {double(p[0]), double(p[1]), double(p[2])};
  }
  bool is_valid(std::size_t frame, std::size_t marker) const { return valid[frame * points() + marker] != 0; }
  /// The parameter GROUP:NAME (case-insensitive), nullptr when the file has none.
  const C3dParameter* find(std::string_view group, std::string_view name) const {
    for (const C3dParameter& p : parameters)
      if (iequals(p.group, group) && iequals(p.name, name)) return &p;
    return nullptr;
  }
  /// Index of the point whose label is `name` after any subject prefix ("male:LFHD" is
  /// "LFHD"), case-insensitive; points() when none is.
  std::size_t marker(std::string_view name) const {
    for (std::size_t i = 0; i < labels.size(); ++i) {
      std::string_view l = labels[i];
      const auto colon = l.rfind(':');
      if (colon != std::string_view::npos) l.remove_prefix(colon + 1);
      if (iequals(l, name)) return i;
    }
    return labels.size();
  }
};

namespace detail {

/// Bounds-checked reads in the file's byte order; every failure names the byte offset.
class C3dBytes {
 public:
  C3dBytes(std::string_view bytes, const std::string& source) : b_(bytes), source_(source) {}

  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    throw ParseError(source_, 0, "byte " + std::to_string(at) + ": " + what);
  }
  std::size_t size() const noexcept { return b_.size(); }
  void need(std::size_t at, std::size_t n, const char* what) const {
    if (at > b_.size() || n > b_.size() - at)
      fail(at, std::string("file ends inside ") + what + " (" + std::to_string(b_.size()) + " bytes)");
  }
  void set_processor(C3dProcessor p) noexcept { proc_ = p; }
  C3dProcessor processor() const noexcept { return proc_; }

  std::uint8_t u8(std::size_t at) const { return static_cast<std::uint8_t>(b_[at]); }
  std::int8_t i8(std::size_t at) const { return static_cast<std::int8_t>(u8(at)); }
  std::uint16_t u16(std::size_t at) const {
    const unsigned lo = u8(at), hi = u8(at + 1);
    return static_cast<std::uint16_t>(proc_ == C3dProcessor::mips ? (lo << 8) | hi : (hi << 8) | lo);
  }
  std::int16_t i16(std::size_t at) const { return static_cast<std::int16_t>(u16(at)); }
  float real(std::size_t at) const {
    std::uint32_t w = 0;
    const std::uint32_t b0 = u8(at), b1 = u8(at + 1), b2 = u8(at + 2), b3 = u8(at + 3);
    if (proc_ == C3dProcessor::mips) w = (b0 << 24) | (b1 << 16) | (b2 << 8) | b3;
    else if (proc_ == C3dProcessor::intel) w = (b3 << 24) | (b2 << 16) | (b1 << 8) | b0;
    else w = (b1 << 24) | (b0 << 16) | (b3 << 8) | b2;  // VAX F: the two 16-bit words swapped
    if (proc_ == C3dProcessor::dec) {
      // VAX F: sign, 8-bit exponent with bias 128, 23-bit fraction of a mantissa 0.1f in
      // [0.5, 1) (the IEEE layout, bias 129 for 1.f); exponent 0 is zero (or reserved), 255 a
      // valid exponent (not infinity), no denormals.
      const int e = int((w >> 23) & 0xffu);
      if (e == 0) return 0.0f;
      const float m = std::ldexp(float(w & 0x7fffffu) / float(1u << 23) + 1.0f, e - 129);
      return (w >> 31) != 0 ? -m : m;
    }
    float f;
    std::memcpy(&f, &w, sizeof f);
    return f;
  }
  std::string_view text(std::size_t at, std::size_t n) const { return b_.substr(at, n); }

 private:
  std::string_view b_;
  const std::string& source_;
  C3dProcessor proc_ = C3dProcessor::intel;
};

inline std::string c3d_upper(std::string_view s) {
  std::string o(s);
  for (char& c : o) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return o;
}

/// Blanks and NULs (both pad fixed-width C3D strings) removed from both ends.
inline std::string c3d_trim(std::string_view s) {
  constexpr std::string_view pad(" \t\r\n\0", 5);
  const auto a = s.find_first_not_of(pad);
  if (a == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(pad);
  return std::string(s.substr(a, e - a + 1));
}

/// The parameter section: every group's name, then its parameters (group ids resolved).
inline std::vector<C3dParameter> read_c3d_parameters(const C3dBytes& in, std::size_t start, std::size_t blocks) {
  std::vector<C3dParameter> params;
  std::vector<int> param_group;  // each parameter's group id, resolved once every group is known
  std::vector<std::pair<int, std::string>> groups;
  in.need(start, blocks * 512, "the parameter section");
  const std::size_t end = start + blocks * 512;
  std::size_t at = start + 4;
  while (at + 2 <= end) {
    const int len_raw = in.i8(at);
    const int id = in.i8(at + 1);
    if (len_raw == 0 || id == 0) break;  // the section's end
    const std::size_t len = static_cast<std::size_t>(std::abs(len_raw));
    in.need(at, 4 + len, "a parameter record");
    if (at + 4 + len > end) in.fail(at, "parameter record runs past the parameter section");
    const std::string name = c3d_upper(in.text(at + 2, len));
    const std::size_t off_at = at + 2 + len;
    const int next_off = in.i16(off_at);  // signed, from the offset word itself; 0: the last record
    if (next_off < 0) in.fail(off_at, "parameter record offset " + std::to_string(next_off) + " points backwards");
    // The record ends where the next one starts (or at the section's end): nothing it holds
    // may reach into another record, so a file cannot make records overlap to multiply its size.
    const std::size_t rec_end = next_off == 0 ? end : off_at + std::size_t(next_off);
    if (rec_end > end) in.fail(off_at, "parameter record offset " + std::to_string(next_off) + " runs past the parameter section");
    std::size_t p = off_at + 2;
    if (id < 0) {
      groups.emplace_back(-id, name);
    } else {
      C3dParameter par;
      par.name = name;
      if (p + 2 > rec_end) in.fail(p, "parameter " + name + ": record too short for its type");
      par.type = in.i8(p);
      const std::size_t nd = in.u8(p + 1);
      if (!(par.type == -1 || par.type == 1 || par.type == 2 || par.type == 4))
        in.fail(p, "parameter " + name + ": type " + std::to_string(par.type) + " (expected -1, 1, 2 or 4)");
      p += 2;
      if (p + nd > rec_end) in.fail(p, "parameter " + name + ": record too short for its dimensions");
      std::size_t count = 1;
      for (std::size_t d = 0; d < nd; ++d) {
        par.dims.push_back(in.u8(p + d));
        count *= in.u8(p + d);  // at most 255^7 in principle: checked against the section below
        if (count > rec_end) in.fail(p, "parameter " + name + ": dimensions exceed its record");
      }
      p += nd;
      const std::size_t bytes = count * static_cast<std::size_t>(std::abs(par.type));
      if (p + bytes > rec_end)
        in.fail(p, "parameter " + name + ": " + std::to_string(bytes) + " data bytes run past its record");
      par.data = std::string(in.text(p, bytes));
      params.push_back(std::move(par));
      param_group.push_back(id);
    }
    if (next_off == 0) break;
    at = rec_end;
  }
  for (std::size_t i = 0; i < params.size(); ++i)
    for (const auto& g : groups)
      if (g.first == param_group[i]) params[i].group = g.second;
  return params;
}

}  // namespace detail

/// Parses a C3D file held in `bytes`. `source` names it in errors. See the file comment.
inline C3dFile parse_c3d(std::string_view bytes, const std::string& source, const MocapLimits& limits = {}) {
  limits.validate();
  detail::C3dBytes in(bytes, source);
  in.need(0, 512, "the header block");
  const std::size_t param_block = in.u8(0);
  if (in.u8(1) != 0x50) in.fail(1, "not a C3D file (second byte is not 0x50)");
  if (param_block < 2) in.fail(0, "parameter section block " + std::to_string(param_block) + " (expected >= 2)");
  const std::size_t pstart = (param_block - 1) * 512;
  in.need(pstart, 4, "the parameter section's first block");
  const int proc = in.u8(pstart + 3);
  if (proc < 84 || proc > 86) in.fail(pstart + 3, "processor type " + std::to_string(proc) + " (expected 84 Intel, 85 DEC, 86 MIPS)");
  in.set_processor(proc == 84 ? C3dProcessor::intel : proc == 85 ? C3dProcessor::dec : C3dProcessor::mips);

  C3dFile f;
  f.processor = in.processor();
  std::size_t points = in.u16(2);
  const std::size_t analog_words = in.u16(4);
  const std::size_t first = in.u16(6), last = in.u16(8);
  const float scale = in.real(12);
  std::size_t data_block = in.u16(16);
  f.rate_hz = in.real(20);
  f.parameters = detail::read_c3d_parameters(in, pstart, std::max<std::size_t>(1, in.u8(pstart + 2)));

  // A parameter's bytes, read in the file's byte order.
  auto param_bytes = [&](const C3dParameter& p) {
    detail::C3dBytes b(p.data, source);
    b.set_processor(f.processor);
    return b;
  };
  // A count (POINT:USED, FRAMES, DATA_START, ...): an unsigned word, a real (how counts of
  // 65535 and more are stored) or a byte; false when absent, not a count or out of range.
  auto count_param = [&](const char* g, const char* n, double& out) {
    const C3dParameter* p = f.find(g, n);
    if (p == nullptr) return false;
    const detail::C3dBytes b = param_bytes(*p);
    if (p->type == 2 && p->data.size() >= 2) out = b.u16(0);
    else if (p->type == 4 && p->data.size() >= 4) out = std::floor(double(b.real(0)) + 0.5);
    else if (p->type == 1 && !p->data.empty()) out = b.u8(0);
    else return false;
    return out >= 0 && out <= 4294967295.0;  // NaN fails too
  };
  double v = 0;
  if (count_param("POINT", "USED", v) && v != double(points))
    in.fail(2, "header says " + std::to_string(points) + " points, POINT:USED " + std::to_string(std::size_t(v)));
  if (data_block == 0 && count_param("POINT", "DATA_START", v) && v <= 65535) data_block = std::size_t(v);
  if (const C3dParameter* r = f.find("POINT", "RATE"); r != nullptr && r->type == 4 && r->data.size() >= 4)
    f.rate_hz = param_bytes(*r).real(0);
  if (!(f.rate_hz >= kMinClipRateHz && f.rate_hz <= kMaxClipRateHz))
    in.fail(20, "frame rate " + std::to_string(f.rate_hz) + " Hz (expected 1 to 10000)");
  if (!std::isfinite(scale) || scale == 0) in.fail(12, "POINT scale " + std::to_string(scale) + " (expected finite, non-zero)");
  f.real_data = scale < 0;

  // Frames (c3d.org, "Reading the frame count"): POINT:FRAMES, a word or, from 65535 frames on,
  // a real; at 65535 as a word, POINT:LONG_FRAMES or TRIAL:ACTUAL_START/END_FIELD (two words:
  // low, high; Vicon's); without any of them the header's range (1-based; some writers count
  // from 0). The data section must hold them all (checked below).
  std::size_t nframes = last >= first ? last - first + 1 : 0;
  std::size_t trial = 0;
  if (const C3dParameter* s = f.find("TRIAL", "ACTUAL_START_FIELD"), *e = f.find("TRIAL", "ACTUAL_END_FIELD");
      s != nullptr && e != nullptr && s->type == 2 && e->type == 2 && s->data.size() >= 4 && e->data.size() >= 4) {
    const detail::C3dBytes sb = param_bytes(*s), eb = param_bytes(*e);
    const std::size_t a = sb.u16(0) + (std::size_t(sb.u16(2)) << 16), z = eb.u16(0) + (std::size_t(eb.u16(2)) << 16);
    if (z >= a) trial = z - a + 1;
  }
  double pf = 0, lf = 0;
  const bool frames_param = count_param("POINT", "FRAMES", pf) && pf >= 1;
  const C3dParameter* fp = f.find("POINT", "FRAMES");
  if (frames_param && !(fp->type == 2 && pf == 65535)) nframes = std::size_t(pf);
  else if (count_param("POINT", "LONG_FRAMES", lf) && lf >= 1) nframes = std::size_t(lf);
  else if (trial > 0) nframes = trial;
  else if (frames_param) nframes = std::size_t(pf);
  if (nframes == 0) in.fail(6, "no frames (first " + std::to_string(first) + ", last " + std::to_string(last) + ")");
  if (points == 0) in.fail(2, "no 3D points");
  if (nframes > limits.max_frames)
    in.fail(8, std::to_string(nframes) + " frames, over the limit of " + std::to_string(limits.max_frames));
  if (nframes * points * 3 > limits.max_values)
    in.fail(2, std::to_string(nframes) + " frames x " + std::to_string(points) + " points, over the limit of " +
                   std::to_string(limits.max_values) + " values");
  if (data_block < 2) in.fail(16, "data section block " + std::to_string(data_block) + " (expected >= 2)");

  // Units and labels (LABELS, then LABELS2, LABELS3, ... for more than 255 points).
  if (const C3dParameter* u = f.find("POINT", "UNITS"); u != nullptr && u->type == -1) {
    const std::string unit = detail::c3d_upper(detail::c3d_trim(u->data));
    if (unit == "MM") f.metres_per_unit = 1e-3;
    else if (unit == "CM") f.metres_per_unit = 1e-2;
    else if (unit == "M") f.metres_per_unit = 1;
    else if (!unit.empty()) throw ParseError(source, 0, "POINT:UNITS '" + detail::c3d_trim(u->data) + "' (expected mm, cm or m)");
  }
  for (int k = 1; f.labels.size() < points; ++k) {
    const C3dParameter* l = f.find("POINT", k == 1 ? std::string("LABELS") : "LABELS" + std::to_string(k));
    if (l == nullptr || l->type != -1 || l->dims.empty() || l->dims[0] == 0 || l->data.size() < std::size_t(l->dims[0])) break;
    const std::size_t w = std::size_t(l->dims[0]);
    for (std::size_t i = 0; i + w <= l->data.size() && f.labels.size() < points; i += w)
      f.labels.push_back(detail::c3d_trim(std::string_view(l->data).substr(i, w)));
  }
  f.labels.resize(points);

  // The data section: frames x (points x 4 + analog) words of 2 (int) or 4 (real) bytes.
  const std::size_t word = f.real_data ? 4 : 2;
  const std::size_t frame_bytes = (points * 4 + analog_words) * word;
  const std::size_t dstart = (data_block - 1) * 512;
  if (dstart > in.size() || nframes > (in.size() - dstart) / frame_bytes)
    in.fail(dstart, "the data section needs " + std::to_string(nframes) + " frames of " + std::to_string(frame_bytes) +
                        " bytes from byte " + std::to_string(dstart) + ", the file has " + std::to_string(in.size()) + " bytes");
  f.frames = nframes;
  f.xyz.assign(nframes * points * 3, 0.0f);
  f.valid.assign(nframes * points, 0);
  const double s = std::fabs(scale);
  for (std::size_t fr = 0; fr < nframes; ++fr) {
    for (std::size_t m = 0; m < points; ++m) {
      const std::size_t at = dstart + fr * frame_bytes + m * 4 * word;
      float c[3];
      double residual;
      if (f.real_data) {
        for (int k = 0; k < 3; ++k) c[k] = in.real(at + std::size_t(k) * 4);
        residual = in.real(at + 12);
      } else {
        for (int k = 0; k < 3; ++k) c[k] = float(in.i16(at + std::size_t(k) * 2) * s);
        residual = in.i16(at + 6);
      }
      // Not seen: the residual word negative as a 16-bit integer (a real is converted first:
      // -1, -0, 32768 and above, NaN), or the point at exactly (0, 0, 0), the spec's other mark.
      const bool seen = residual >= 0 && !std::signbit(residual) && residual < 32768 &&
                        !(c[0] == 0.0f && c[1] == 0.0f && c[2] == 0.0f);
      if (seen && !(std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]) &&
                    std::fabs(c[0]) * f.metres_per_unit <= limits.max_position_m &&
                    std::fabs(c[1]) * f.metres_per_unit <= limits.max_position_m &&
                    std::fabs(c[2]) * f.metres_per_unit <= limits.max_position_m))
        in.fail(at, "frame " + std::to_string(fr) + ", point " + std::to_string(m) + " '" + f.labels[m] +
                        "': a seen point with a non-finite or out-of-range coordinate");
      std::copy(c, c + 3, &f.xyz[(fr * points + m) * 3]);
      f.valid[fr * points + m] = seen ? 1 : 0;
    }
  }
  return f;
}

/// Reads and parses a C3D file (at most limits.max_file_bytes).
inline C3dFile load_c3d(const std::filesystem::path& file, const MocapLimits& limits = {}) {
  return parse_c3d(read_text_file(file, limits.max_file_bytes), file.string(), limits);
}

}  // namespace act::mocap
