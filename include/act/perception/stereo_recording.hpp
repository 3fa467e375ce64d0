// act/perception/stereo_recording.hpp: the directory a stereo recording lives in (issue 12
// item 1), written by StereoRecorder (stereo_recorder.hpp) and read back by RecordingSource
// (stereo_replay.hpp), act_perceive --recording and, later, act_onboard --record:
//
//   DIR/left/000000.png ...   left images, lossless PNG, exactly the pixels the source gave
//   DIR/right/000000.png ...  right images (8- or 16-bit, 1, 3 or 4 channels)
//   DIR/timestamps.csv        one row per recorded pair, in order (kTimestampsHeader):
//                             index (the image number), pair_seq, left_seq, right_seq (the
//                             source's sequence numbers: gaps are pairs not recorded),
//                             left_capture_s, right_capture_s (steady clock, s),
//                             left_device_s, right_device_s (the backend's, s; empty if none)
//   DIR/poses.csv             the vehicle pose log (kPosesHeader): time_s (steady clock),
//                             x_W, y_W, z_W (m, W ENU), qw, qx, qy, qz (q_WB, body FLU to W);
//                             header only when nothing was logged
//   DIR/calibration.yml       the rig's calibration, when the recorder was given one
//
// Times are written with the shortest decimal text that reads back to the same double
// (std::to_chars), so a replay has bit for bit the recorded times, as it has the pixels.
// Reading is strict: a missing file, a wrong header, a row with the wrong number of fields, a
// field that is not a number, an index that does not grow, a capture time that goes back:
// act::ParseError naming the file and the line (and the column).
#pragma once

#include <act/core/error.hpp>
#include <act/core/pose_interpolation.hpp>

#include <Eigen/Geometry>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace act::perception {

namespace recording {
inline constexpr const char* kLeftDir = "left";
inline constexpr const char* kRightDir = "right";
inline constexpr const char* kTimestamps = "timestamps.csv";
inline constexpr const char* kPoses = "poses.csv";
inline constexpr const char* kCalibration = "calibration.yml";
inline constexpr std::string_view kTimestampsHeader =
    "index,pair_seq,left_seq,right_seq,left_capture_s,right_capture_s,left_device_s,right_device_s";
inline constexpr std::string_view kPosesHeader = "time_s,x_W,y_W,z_W,qw,qx,qy,qz";
/// The printf pattern of the image files, relative to DIR/left or DIR/right.
inline constexpr const char* kImagePattern = "%06llu.png";

/// `text` with every '%' doubled, so that a directory name can prefix a printf pattern.
inline std::string escape_percent(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    out += c;
    if (c == '%') out += '%';
  }
  return out;
}

inline std::string image_name(std::uint64_t index) {
  char b[32];
  std::snprintf(b, sizeof b, kImagePattern, static_cast<unsigned long long>(index));
  return b;
}

/// Appends the shortest round-trip text of v (nothing for NaN) to a fixed buffer; returns the end.
inline char* write_number(char* first, char* last, double v) noexcept {
  if (std::isnan(v)) return first;
  const auto r = std::to_chars(first, last, v);
  return r.ec == std::errc() ? r.ptr : first;
}
inline char* write_number(char* first, char* last, std::uint64_t v) noexcept {
  const auto r = std::to_chars(first, last, v);
  return r.ec == std::errc() ? r.ptr : first;
}
}  // namespace recording

/// One row of timestamps.csv.
struct RecordedPair {
  std::uint64_t index = 0, pair_seq = 0, left_seq = 0, right_seq = 0;
  double left_capture_s = 0, right_capture_s = 0;
  double left_device_s = std::numeric_limits<double>::quiet_NaN(), right_device_s = std::numeric_limits<double>::quiet_NaN();
  std::size_t line = 0;  ///< read_timestamps: its line in the file (for messages)
};

/// One row of poses.csv: the vehicle pose at time_s (steady clock).
struct PoseSample {
  double time_s = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();                 ///< m, W ENU
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();      ///< body FLU -> W
};

namespace recording {

/// Splits a CSV line on commas (no quoting in these files).
inline std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> f;
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = line.find(',', start);
    f.push_back(line.substr(start, c == std::string_view::npos ? std::string_view::npos : c - start));
    if (c == std::string_view::npos) return f;
    start = c + 1;
  }
}

/// Reads every line of a CSV file whose first line must be `header`; calls row(fields, line_no).
template <class Row>
void read_csv(const std::filesystem::path& file, std::string_view header, Row&& row) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ParseError(file.string(), 0, "cannot open (a stereo recording needs it; see docs/perception.md, Stereo sources)");
  std::string line;
  std::size_t n = 0;
  const std::size_t columns = split(header).size();
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1) {
      if (line != header) throw ParseError(file.string(), 1, "expected the header '" + std::string(header) + "', got '" + line.substr(0, 200) + "'");
      continue;
    }
    if (line.empty()) continue;
    const auto f = split(line);
    if (f.size() != columns)
      throw ParseError(file.string(), n, "expected " + std::to_string(columns) + " comma-separated fields (" + std::string(header) +
                                             "), got " + std::to_string(f.size()));
    row(f, n);
  }
  if (n == 0) throw ParseError(file.string(), 0, "empty file (expected the header '" + std::string(header) + "')");
}

inline std::string column_name(std::string_view header, std::size_t i) {
  const auto h = split(header);
  return i < h.size() ? std::string(h[i]) : std::to_string(i + 1);
}

/// A finite double (empty -> NaN when allow_empty), else ParseError naming file, line and column.
inline double parse_double(std::string_view s, const std::filesystem::path& file, std::size_t line, std::string_view header,
                           std::size_t col, bool allow_empty) {
  if (s.empty()) {
    if (allow_empty) return std::numeric_limits<double>::quiet_NaN();
    throw ParseError(file.string(), line, column_name(header, col) + " is empty");
  }
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
    throw ParseError(file.string(), line, column_name(header, col) + " = '" + std::string(s.substr(0, 40)) + "' is not a finite number");
  return v;
}
inline std::uint64_t parse_uint(std::string_view s, const std::filesystem::path& file, std::size_t line, std::string_view header,
                                std::size_t col) {
  std::uint64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw ParseError(file.string(), line, column_name(header, col) + " = '" + std::string(s.substr(0, 40)) + "' is not a non-negative integer");
  return v;
}

/// Reads timestamps.csv. Rows: index growing by at least 1, capture times finite and not
/// going back, device times finite or empty. At most `max_rows` rows.
inline std::vector<RecordedPair> read_timestamps(const std::filesystem::path& file, std::size_t max_rows = 10'000'000) {
  std::vector<RecordedPair> rows;
  read_csv(file, kTimestampsHeader, [&](const std::vector<std::string_view>& f, std::size_t n) {
    if (rows.size() >= max_rows) throw ParseError(file.string(), n, "more than " + std::to_string(max_rows) + " pairs");
    RecordedPair r;
    r.line = n;
    r.index = parse_uint(f[0], file, n, kTimestampsHeader, 0);
    r.pair_seq = parse_uint(f[1], file, n, kTimestampsHeader, 1);
    r.left_seq = parse_uint(f[2], file, n, kTimestampsHeader, 2);
    r.right_seq = parse_uint(f[3], file, n, kTimestampsHeader, 3);
    r.left_capture_s = parse_double(f[4], file, n, kTimestampsHeader, 4, false);
    r.right_capture_s = parse_double(f[5], file, n, kTimestampsHeader, 5, false);
    r.left_device_s = parse_double(f[6], file, n, kTimestampsHeader, 6, true);
    r.right_device_s = parse_double(f[7], file, n, kTimestampsHeader, 7, true);
    if (!rows.empty()) {
      if (r.index <= rows.back().index) throw ParseError(file.string(), n, "index " + std::to_string(r.index) + " does not grow");
      if (r.left_capture_s < rows.back().left_capture_s || r.right_capture_s < rows.back().right_capture_s)
        throw ParseError(file.string(), n, "a capture time goes back in time");
    }
    rows.push_back(r);
  });
  return rows;
}

/// Formats one timestamps.csv row (with its newline) into a fixed buffer; returns its length.
inline std::size_t format_timestamps_row(char* buf, std::size_t size, const RecordedPair& r) noexcept {
  char *p = buf, *e = buf + size - 1;
  p = write_number(p, e, r.index);
  for (const std::uint64_t v : {r.pair_seq, r.left_seq, r.right_seq}) {
    *p++ = ',';
    p = write_number(p, e, v);
  }
  for (const double v : {r.left_capture_s, r.right_capture_s, r.left_device_s, r.right_device_s}) {
    *p++ = ',';
    p = write_number(p, e, v);
  }
  *p++ = '\n';
  return static_cast<std::size_t>(p - buf);
}

inline std::size_t format_pose_row(char* buf, std::size_t size, const PoseSample& s) noexcept {
  char *p = buf, *e = buf + size - 1;
  p = write_number(p, e, s.time_s);
  for (const double v : {s.p_W.x(), s.p_W.y(), s.p_W.z(), s.q_WB.w(), s.q_WB.x(), s.q_WB.y(), s.q_WB.z()}) {
    *p++ = ',';
    p = write_number(p, e, v);
  }
  *p++ = '\n';
  return static_cast<std::size_t>(p - buf);
}

/// Reads poses.csv: times growing, finite positions, unit quaternions (to 1e-3; kept as written).
inline std::vector<PoseSample> read_pose_log(const std::filesystem::path& file) {
  std::vector<PoseSample> out;
  read_csv(file, kPosesHeader, [&](const std::vector<std::string_view>& f, std::size_t n) {
    double v[8];
    for (std::size_t i = 0; i < 8; ++i) v[i] = parse_double(f[i], file, n, kPosesHeader, i, false);
    PoseSample s;
    s.time_s = v[0];
    s.p_W = Eigen::Vector3d(v[1], v[2], v[3]);
    s.q_WB = Eigen::Quaterniond(v[4], v[5], v[6], v[7]);
    if (!(std::abs(s.q_WB.norm() - 1) < 1e-3))
      throw ParseError(file.string(), n, "the quaternion qw,qx,qy,qz is not a unit quaternion (norm " + std::to_string(s.q_WB.norm()) + ")");
    if (!out.empty() && !(s.time_s > out.back().time_s)) throw ParseError(file.string(), n, "time_s does not grow");
    out.push_back(s);
  });
  return out;
}

}  // namespace recording

/// The pose at time t from a pose log: linear in position, slerp in attitude between the two
/// samples around t. False (and nothing written) when t is outside the log by more than
/// `max_extrapolation_s` or the samples around it are more than `max_gap_s` apart.
inline bool pose_at(const std::vector<PoseSample>& log, double t, PoseSample& out, double max_gap_s = 0.5,
                    double max_extrapolation_s = 0.05) noexcept {
  if (log.empty() || !std::isfinite(t)) return false;
  // The search and the interpolation are act::bracket_time / lerp / interpolate_attitude, as
  // in the live PoseHistory (act/onboard/pose_history.hpp); a log has no velocities, so outside
  // it the end sample is held (for at most max_extrapolation_s) instead of extrapolated.
  const TimeBracket b = bracket_time([&log](std::uint64_t i) { return log[static_cast<std::size_t>(i)].time_s; }, 0,
                                     log.size() - 1, t);
  switch (b.where) {
    case TimeBracket::Where::before:
      if (log.front().time_s - t > max_extrapolation_s) return false;
      out = log.front();
      break;
    case TimeBracket::Where::after:
      if (b.dt > max_extrapolation_s) return false;
      out = log.back();
      break;
    case TimeBracket::Where::inside: {
      if (b.t1 - b.t0 > max_gap_s) return false;
      const PoseSample &s0 = log[static_cast<std::size_t>(b.lo)], &s1 = log[static_cast<std::size_t>(b.hi)];
      out.p_W = lerp(s0.p_W, s1.p_W, b.w);
      out.q_WB = interpolate_attitude(s0.q_WB, s1.q_WB, b.w);
      break;
    }
  }
  out.time_s = t;
  return true;
}

}  // namespace act::perception
