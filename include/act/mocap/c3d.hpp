// act/mocap/c3d.hpp: the C3D reader (raw 3D marker trajectories, c3d.org's format, as the
// CMU MoCap database ships them next to its ASF/AMC).
//
// A C3D file is 512-byte blocks: a header block, the parameter section (groups and their
// typed parameters: POINT:LABELS, POINT:RATE, POINT:UNITS, ...) and the data section (per
// frame, every point as x, y, z and a residual word, then the analog samples). Numbers are
// stored as the processor that wrote the file did (the parameter section's fourth byte):
// Intel (little-endian IEEE), DEC (little-endian words, VAX F-floating reals) or MIPS
// (big-endian IEEE). Points are 16-bit integers times POINT:SCALE when the scale is > 0,
// reals when it is < 0; a point whose residual word is negative is not valid in that frame
// (the marker was not seen). Analog data is skipped: act reads only the markers.
//
// Everything is checked before it is used, against the file's size and MocapLimits: a
// malformed file is a ParseError that names the file and the byte offset (C3D has no
// lines; `line()` is 0), never a crash or an allocation the file decides.
// The 13-joint map of CMU's marker set is act/mocap/c3d_markers.hpp.
#pragma once

#include <act/core/error.hpp>
#include <act/core/text_file.hpp>
#include <act/mocap/limits.hpp>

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
  std::vector<std::uint8_t> valid;     ///< frames x points: 1 when the residual word says seen

  std::size_t points() const noexcept { return labels.size(); }
  Eigen::Vector3d point(std::size_t frame, std::size_t marker) const {
    const float* p = &xyz[(frame * points() + marker) * 3];
    return {double(p[0]), double(p[1]), double(p[2])};
  }
  bool is_valid(std::size_t frame, std::size_t marker) const { return valid[frame * points() + marker] != 0; }
  /// The parameter GROUP:NAME (case-insensitive), nullptr when the file has none.
  const C3dParameter* find(std::string_view group, std::string_view name) const {
    for (const C3dParameter& p : parameters)
      if (equal_ci(p.group, group) && equal_ci(p.name, name)) return &p;
    return nullptr;
  }
  /// Index of the point whose label is `name` after any subject prefix ("male:LFHD" is
  /// "LFHD"), case-insensitive; points() when none is.
  std::size_t marker(std::string_view name) const {
    for (std::size_t i = 0; i < labels.size(); ++i) {
      std::string_view l = labels[i];
      const auto colon = l.rfind(':');
      if (colon != std::string_view::npos) l.remove_prefix(colon + 1);
      if (equal_ci(l, name)) return i;
    }
    return labels.size();
  }

  static bool equal_ci(std::string_view a, std::string_view b) noexcept {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::toupper(static_cast<unsigned char>(a[i])) != std::toupper(static_cast<unsigned char>(b[i]))) return false;
    return true;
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
    float f;
    std::memcpy(&f, &w, sizeof f);
    if (proc_ == C3dProcessor::dec) {
      // VAX F has the IEEE layout with an exponent bias of 129 and no denormals: exponent 0
      // is zero (or reserved), anything else is the IEEE value / 4.
      if (((w >> 23) & 0xffu) == 0) return 0.0f;
      f /= 4.0f;
    }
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

inline std::string c3d_trim(std::string_view s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(std::string_view(" \t\r\n\0", 5));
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
    const std::size_t next_off = in.u16(off_at);  // from the offset word itself; 0: the last record
    std::size_t p = off_at + 2;
    if (id < 0) {
      groups.emplace_back(-id, name);
    } else {
      C3dParameter par;
      par.name = name;
      in.need(p, 2, "a parameter's type");
      par.type = in.i8(p);
      const std::size_t nd = in.u8(p + 1);
      if (!(par.type == -1 || par.type == 1 || par.type == 2 || par.type == 4))
        in.fail(p, "parameter " + name + ": type " + std::to_string(par.type) + " (expected -1, 1, 2 or 4)");
      p += 2;
      in.need(p, nd, "a parameter's dimensions");
      std::size_t count = 1;
      for (std::size_t d = 0; d < nd; ++d) {
        par.dims.push_back(in.u8(p + d));
        count *= in.u8(p + d);  // at most 255^7 in principle: checked against the section below
        if (count > end) in.fail(p, "parameter " + name + ": dimensions exceed the parameter section");
      }
      p += nd;
      const std::size_t bytes = count * static_cast<std::size_t>(std::abs(par.type));
      if (p + bytes > end) in.fail(p, "parameter " + name + ": " + std::to_string(bytes) + " data bytes run past the parameter section");
      par.data = std::string(in.text(p, bytes));
      params.push_back(std::move(par));
      param_group.push_back(id);
    }
    if (next_off == 0) break;
    if (off_at + next_off <= at) in.fail(off_at, "parameter record offset points backwards");
    at = off_at + next_off;
  }
  for (std::size_t i = 0; i < params.size(); ++i)
    for (const auto& g : groups)
      if (g.first == param_group[i]) params[i].group = g.second;
  return params;
}

}  // namespace detail

/// Parses a C3D file held in `bytes`. `source` names it in errors. See the file comment.
inline C3dFile parse_c3d(std::string_view bytes, const std::string& source, const MocapLimits& limits = {}) {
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

  auto int_param = [&](const char* g, const char* n, long& out) {
    const C3dParameter* p = f.find(g, n);
    if (p == nullptr || p->data.empty()) return false;
    detail::C3dBytes pb(p->data, source);
    pb.set_processor(f.processor);
    if (p->type == 2 && p->data.size() >= 2) out = pb.u16(0);  // unsigned: counts up to 65535
    else if (p->type == 4 && p->data.size() >= 4) out = std::lround(pb.real(0));
    else if (p->type == 1) out = pb.u8(0);
    else return false;
    return true;
  };
  long v = 0;
  if (int_param("POINT", "USED", v) && std::size_t(v) != points)
    in.fail(2, "header says " + std::to_string(points) + " points, POINT:USED " + std::to_string(v));
  if (int_param("POINT", "DATA_START", v) && data_block == 0) data_block = std::size_t(v);
  if (const C3dParameter* r = f.find("POINT", "RATE"); r != nullptr && r->type == 4 && r->data.size() >= 4) {
    detail::C3dBytes pb(r->data, source);
    pb.set_processor(f.processor);
    f.rate_hz = pb.real(0);
  }
  if (!(f.rate_hz >= kMinClipRateHz && f.rate_hz <= kMaxClipRateHz))
    in.fail(20, "frame rate " + std::to_string(f.rate_hz) + " Hz (expected 1 to 10000)");
  if (!std::isfinite(scale) || scale == 0) in.fail(12, "POINT scale " + std::to_string(scale) + " (expected finite, non-zero)");
  f.real_data = scale < 0;

  // Frames: the header's 16-bit range, or TRIAL:ACTUAL_START/END_FIELD (two words: low,
  // high) when present, which is how files of more than 65535 frames say it.
  std::size_t nframes = last >= first && first > 0 ? last - first + 1 : 0;
  if (const C3dParameter* s = f.find("TRIAL", "ACTUAL_START_FIELD"), *e = f.find("TRIAL", "ACTUAL_END_FIELD");
      s != nullptr && e != nullptr && s->type == 2 && e->type == 2 && s->data.size() >= 4 && e->data.size() >= 4) {
    detail::C3dBytes sb(s->data, source), eb(e->data, source);
    sb.set_processor(f.processor);
    eb.set_processor(f.processor);
    const std::size_t a = sb.u16(0) + (std::size_t(sb.u16(2)) << 16), z = eb.u16(0) + (std::size_t(eb.u16(2)) << 16);
    if (z >= a && a > 0) nframes = z - a + 1;
  }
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
    if (l == nullptr || l->type != -1 || l->dims.empty() || l->dims[0] == 0) break;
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
      const bool seen = residual >= 0;  // negative (or NaN): not seen in this frame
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
