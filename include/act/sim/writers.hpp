// act/sim/writers.hpp: the simulator's files. Set-up/offline paths: they throw
// act::InvalidParameter when a file cannot be written.
//
//   frames CSV  one row per camera frame (FrameRecord), header names every column with its unit;
//   path CSV    the flown path sampled `substeps` times per frame (PathSample), so the flown
//               trajectory's limits and clearance can be checked from outside;
//   summary JSON one object per clip and system (ClipSummary), hand-written (no dependency).
#pragma once

#include <act/core/error.hpp>
#include <act/sim/records.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace act::sim {

namespace detail {
inline std::ofstream open_out(const std::filesystem::path& file) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::ofstream os(file);
  if (!os) throw InvalidParameter("output file", "cannot open " + file.string() + " for writing");
  os << std::setprecision(10);
  return os;
}
inline void num(std::ostream& os, double v) {
  if (std::isfinite(v)) os << v;
  else os << "nan";
}
inline void vec(std::ostream& os, const Eigen::Vector3d& v) {
  num(os, v.x());
  os << ',';
  num(os, v.y());
  os << ',';
  num(os, v.z());
}
/// JSON has no NaN: undefined numbers are written as null.
inline void jnum(std::ostream& os, double v) {
  if (std::isfinite(v)) os << v;
  else os << "null";
}
inline std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}
}  // namespace detail

/// `partner`: a run with a partner (issue 14): the partner's columns follow the usual ones.
/// `partner`: the pair's columns; `identity` (with partner): the tracker's ids and the switch
/// flag (FrameRecord::Pair: subject_track_id, partner_track_id, identity_switch), after them.
inline void write_frames_csv(const std::filesystem::path& file, const std::vector<FrameRecord>& frames, bool partner = false,
                             bool identity = false) {
  auto os = detail::open_out(file);
  os << "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,jerk_mps3,yaw_rad,gimbal_pitch_rad,"
        "subject_x_m,subject_y_m,subject_z_m,angle_to_best_view_deg,projected_spread,in_frame,distance_m,"
        "nearest_joint_m,speed_mps,acceleration_mps2,measured_joints,replanned,retries,target_x_m,target_y_m,"
        "target_z_m,camera_yaw_rad,target_angle_deg,centring_deg,status";
  if (partner)
    os << ",partner_x_m,partner_y_m,partner_z_m,partner_distance_m,partner_nearest_joint_m,partner_in_frame,both_in_frame,"
          "mutual_occlusion,angle_to_group_view_deg";
  if (partner && identity) os << ",subject_track_id,partner_track_id,identity_switch";
  os << '\n';
  for (const auto& f : frames) {
    using detail::num;
    using detail::vec;
    num(os, f.t);
    os << ',';
    vec(os, f.position);
    os << ',';
    vec(os, f.velocity);
    os << ',';
    vec(os, f.acceleration);
    os << ',';
    num(os, f.jerk.norm());
    os << ',';
    num(os, f.yaw);
    os << ',';
    num(os, f.gimbal_pitch);
    os << ',';
    vec(os, f.subject_centre);
    os << ',';
    num(os, f.angle_to_best_view_deg);
    os << ',';
    num(os, f.projected_spread);
    os << ',' << (f.in_frame ? 1 : 0) << ',';
    num(os, f.distance_m);
    os << ',';
    num(os, f.nearest_joint_m);
    os << ',';
    num(os, f.velocity.norm());
    os << ',';
    num(os, f.acceleration.norm());
    os << ',' << f.measured_joints << ',' << (f.replanned ? 1 : 0) << ',' << f.retries << ',';
    vec(os, f.target);
    os << ',';
    num(os, f.camera_yaw);
    os << ',';
    num(os, f.target_angle_deg);
    os << ',';
    num(os, f.centring_deg);
    os << ',' << to_string(f.status);
    if (partner) {
      os << ',';
      vec(os, f.pair.partner_centre);
      os << ',';
      num(os, f.pair.partner_distance_m);
      os << ',';
      num(os, f.pair.partner_nearest_joint_m);
      os << ',' << (f.pair.partner_in_frame ? 1 : 0) << ',' << (f.pair.both_in_frame ? 1 : 0) << ',';
      num(os, f.pair.occlusion);
      os << ',';
      num(os, f.pair.angle_to_group_view_deg);
      if (identity)
        os << ',' << f.pair.subject_track_id << ',' << f.pair.partner_track_id << ',' << (f.pair.identity_switch ? 1 : 0);
    }
    os << '\n';
  }
  if (!os) throw InvalidParameter("output file", "write failed: " + file.string());
}

inline void write_path_csv(const std::filesystem::path& file, const std::vector<PathSample>& path, bool partner = false) {
  auto os = detail::open_out(file);
  os << "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,distance_m" << (partner ? ",partner_distance_m\n" : "\n");
  for (const auto& s : path) {
    detail::num(os, s.t);
    os << ',';
    detail::vec(os, s.position);
    os << ',';
    detail::vec(os, s.velocity);
    os << ',';
    detail::vec(os, s.acceleration);
    os << ',';
    detail::num(os, s.yaw);
    os << ',';
    detail::num(os, s.distance_m);
    if (partner) {
      os << ',';
      detail::num(os, s.partner_distance_m);
    }
    os << '\n';
  }
  if (!os) throw InvalidParameter("output file", "write failed: " + file.string());
}

/// One ClipSummary as a JSON object (no trailing newline).
inline void write_summary_json(std::ostream& os, const ClipSummary& s, const std::string& indent = "") {
  using detail::jnum;
  using detail::jstr;
  const std::string in = indent + "  ";
  os << "{\n";
  os << in << "\"clip\": " << jstr(s.clip) << ",\n" << in << "\"system\": " << jstr(s.system) << ",\n";
  os << in << "\"frames\": " << s.frames << ",\n" << in << "\"duration_s\": ";
  jnum(os, s.duration_s);
  os << ",\n" << in << "\"angle_histogram_15deg\": [";
  for (int i = 0; i < AngleHistogram::kBins; ++i) os << (i ? ", " : "") << s.angles.counts[static_cast<std::size_t>(i)];
  os << "],\n" << in << "\"frames_with_angle\": " << s.angles.total << ",\n";
  auto field = [&](const char* k, double v, bool last = false) {
    os << in << '"' << k << "\": ";
    jnum(os, v);
    os << (last ? "\n" : ",\n");
  };
  auto ifield = [&](const char* k, long v) { os << in << '"' << k << "\": " << v << ",\n"; };
  field("fraction_within_30deg", s.angles.fraction_within_30());
  field("mean_angle_deg", s.mean_angle_deg);
  field("median_angle_deg", s.median_angle_deg);
  field("fraction_in_frame", s.fraction_in_frame);
  field("mean_projected_spread", s.mean_projected_spread);
  field("mean_centring_deg", s.mean_centring_deg);
  field("min_distance_m", s.min_distance_m);
  field("min_nearest_joint_m", s.min_nearest_joint_m);
  field("max_speed_mps", s.max_speed);
  field("max_acceleration_mps2", s.max_acceleration);
  field("max_jerk_mps3", s.max_jerk);
  field("rms_jerk_mps3", s.rms_jerk);
  ifield("speed_violations", s.speed_violations);
  ifield("acceleration_violations", s.acceleration_violations);
  ifield("replans", s.replans);
  field("max_continuity_error_position_m", s.max_continuity_error_position);
  field("max_continuity_error_velocity_mps", s.max_continuity_error_velocity);
  field("max_continuity_error_acceleration_mps2", s.max_continuity_error_acceleration);
  field("max_continuity_error_jerk_mps3", s.max_continuity_error_jerk);
  field("max_continuity_error_yaw_rad", s.max_continuity_error_yaw);
  field("max_continuity_error_yaw_rate_radps", s.max_continuity_error_yaw_rate);
  field("max_continuity_error_yaw_acceleration_radps2", s.max_continuity_error_yaw_acceleration);
  field("max_continuity_error_yaw_jerk_radps3", s.max_continuity_error_yaw_jerk);
  field("path_length_m", s.path_length_m);
  field("wall_time_s", s.wall_time_s);
  if (s.pair.present) {
    const ClipSummary::Pair& P = s.pair;
    const std::string in2 = in + "  ";
    os << in << "\"pair\": {\n";
    auto pf = [&](const char* k, double v) {
      os << in2 << '"' << k << "\": ";
      jnum(os, v);
      os << ",\n";
    };
    pf("fraction_both_in_frame", P.fraction_both_in_frame);
    pf("mean_occlusion", P.mean_occlusion);
    pf("fraction_occluded", P.fraction_occluded);
    pf("group_view_within_30deg", P.group_angles.fraction_within_30());
    pf("mean_group_angle_deg", P.mean_group_angle_deg);
    pf("min_partner_distance_m", P.min_partner_distance_m);
    pf("min_partner_nearest_joint_m", P.min_partner_nearest_joint_m);
    os << in2 << "\"frames_subject_within_radius\": " << P.frames_lead_within_radius << ",\n";
    os << in2 << "\"frames_partner_within_radius\": " << P.frames_partner_within_radius;
    if (P.tracked)  // only a system that tracks identities itself (the perfect runs' JSON is unchanged)
      os << ",\n" << in2 << "\"identity_switches\": " << P.identity_switches << ",\n"
         << in2 << "\"target_is_subject\": " << (P.target_is_subject ? "true" : "false");
    os << "\n" << in << "},\n";
  }
  {
    const PerceptionSummary& P = s.perception;
    const std::string in2 = in + "  ";
    os << in << "\"perception\": {\n";
    os << in2 << "\"joints_measured\": " << P.joints_measured << ",\n";
    auto pfield = [&](const char* k, double v) {
      os << in2 << '"' << k << "\": ";
      jnum(os, v);
      os << ",\n";
    };
    pfield("error_mean_m", P.error_mean_m);
    pfield("error_median_m", P.error_median_m);
    pfield("error_p95_m", P.error_p95_m);
    pfield("frame_error_median_m", P.frame_error_median_m);
    pfield("frame_error_p95_m", P.frame_error_p95_m);
    os << in2 << "\"frames_without_measurement\": " << P.frames_without_measurement << ",\n";
    os << in2 << "\"frames_out_of_stereo_view\": " << P.frames_out_of_stereo_view << ",\n";
    os << in2 << "\"frames_partly_out_of_stereo_view\": " << P.frames_partly_out_of_stereo_view << ",\n";
    auto hist = [&](const char* k, const std::vector<long>& h) {  // trailing zero bins left out
      std::size_t n = h.size();
      while (n > 0 && h[n - 1] == 0) --n;
      os << in2 << '"' << k << "\": [";
      for (std::size_t i = 0; i < n; ++i) os << (i ? ", " : "") << h[i];
      os << "],\n";
    };
    hist("error_histogram_cm", P.error_histogram_cm);
    hist("frame_error_histogram_cm", P.frame_error_histogram_cm);
    os << in2 << "\"counts\": {";
    bool first = true;
    for (const auto& [k, v] : P.counts) {
      os << (first ? "" : ", ") << jstr(k) << ": " << v;
      first = false;
    }
    os << "}\n" << in << "},\n";
  }
  os << in << "\"status_counts\": {";
  bool first = true;
  for (const auto& [k, v] : s.status_counts) {
    os << (first ? "" : ", ") << jstr(k) << ": " << v;
    first = false;
  }
  os << "}\n" << indent << "}";
}

/// Every summary of a run as a JSON array.
inline void write_summaries_json(const std::filesystem::path& file, const std::vector<ClipSummary>& all) {
  auto os = detail::open_out(file);
  os << "[\n";
  for (std::size_t i = 0; i < all.size(); ++i) {
    os << "  ";
    write_summary_json(os, all[i], "  ");
    os << (i + 1 < all.size() ? ",\n" : "\n");
  }
  os << "]\n";
  if (!os) throw InvalidParameter("output file", "write failed: " + file.string());
}

}  // namespace act::sim
