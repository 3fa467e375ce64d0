// act/mocap/c3d_markers.hpp: act's 13 joints from the markers of a C3D file (act/mocap/c3d.hpp)
// with CMU's 41-marker set (the Vicon plug-in-gait names; CMU's own names in brackets):
//
//   head, nose       LFHD RFHD LBHD RBHD (the head band): the band's centre, its forward axis
//                    (back -> front), its right axis (left -> right), up = right x forward; the head
//                    joint `head_top_above_band_m` (0) above the centre: CMU's head bone ends 11 cm
//                    above the neck, at the band's height, not at the vertex (subject 135: head above
//                    hip 0.667 m from 135_02's markers, 0.664 m in 135_06's AMC); the nose by
//                    NoseModel from it, as the ASF/BVH loaders place it
//   hip              LASI RASI LPSI RPSI [LFWT RFWT LBWT RBWT]: their centre, the pelvis centre, which
//                    is where CMU's ASF puts the root (about 9 cm above the hip joints and 5 cm behind
//                    them in 135.asf; a hip-joint regression would put act's hip lower than every
//                    ASF/AMC clip's)
//   shoulders        LSHO RSHO (acromion) moved `shoulder_below_acromion_m` down the trunk (the
//                    pelvis markers' centre -> the acromions' midpoint)
//   elbows, knees,   LELB RELB, LKNE RKNE, LANK RANK: the lateral markers themselves (a joint centre
//   feet (ankles)    lies 3-5 cm medial of its marker; no joint widths are measured here)
//   hands (wrists)   LWRA LWRB, RWRA RWRB: the wrist bar's midpoint
//
// These are a model of where the joints are, not a measurement (docs/skeleton.md): on CMU
// 135_02 (subject 135, whose ASF/AMC 135_06 is shared) shank, upper arm and head-above-hip
// come within 1 cm of the AMC's (tests/mocap/test_mocap_c3d.cpp); the AMC's forearm is CMU's
// radius bone (0.18 m), shorter than the markers' elbow-to-wrist (0.31 m). A joint is invalid
// in a frame where one of its markers was not seen.
// Frames: the C3D lab frame is z up (CMU, Vicon) unless POINT:Y_SCREEN says +Y (then y up, as
// CMU's ASF/AMC, converted by frames::cmu_to_world); lengths become metres by POINT:UNITS.
#pragma once

#include <act/core/error.hpp>
#include <act/core/frames.hpp>
#include <act/core/skeleton.hpp>
#include <act/mocap/c3d.hpp>
#include <act/mocap/joint_mapping.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

namespace act::mocap {

struct C3dMarkerParams {
  double head_top_above_band_m = 0;        ///< the head joint above the head band's centre (0: CMU's head-bone end, see above)
  double shoulder_below_acromion_m = 0.05; ///< shoulder joint centre below the acromion marker

  void validate() const {
    auto in = [](double v, double lo, double hi, const char* field) {
      if (!(v >= lo && v <= hi)) throw InvalidParameter(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    };
    in(head_top_above_band_m, 0, 0.3, "C3dMarkerParams::head_top_above_band_m");
    in(shoulder_below_acromion_m, 0, 0.2, "C3dMarkerParams::shoulder_below_acromion_m");
  }
};

namespace detail {

/// The markers the 13-joint map reads, in this order (each with its accepted names).
enum C3dMarker : int {
  lfhd, rfhd, lbhd, rbhd, lasi, rasi, lpsi, rpsi, lsho, rsho, lelb, relb, lwra, lwrb, rwra, rwrb,
  lkne, rkne, lank, rank, kC3dMarkers
};

inline const std::array<std::vector<const char*>, kC3dMarkers>& c3d_marker_names() {
  static const std::array<std::vector<const char*>, kC3dMarkers> names = {{
      {"LFHD"}, {"RFHD"}, {"LBHD"}, {"RBHD"}, {"LASI", "LFWT"}, {"RASI", "RFWT"}, {"LPSI", "LBWT"}, {"RPSI", "RBWT"},
      {"LSHO"}, {"RSHO"}, {"LELB"}, {"RELB"}, {"LWRA"}, {"LWRB"}, {"RWRA"}, {"RWRB"},
      {"LKNE"}, {"RKNE"}, {"LANK"}, {"RANK"},
  }};
  return names;
}

}  // namespace detail

/// The 13-joint sequence of a C3D file with CMU's (plug-in-gait) marker set, in W (ENU, z up,
/// metres, seconds from 0) at the file's rate. ParseError when a marker the map needs has no
/// label in the file (the message lists what is missing).
inline SkeletonSequence<double> c3d_to_sequence(const C3dFile& f, const std::string& source, const NoseModel& nose = {},
                                                const C3dMarkerParams& mp = {}) {
  mp.validate();
  using V = Eigen::Vector3d;
  namespace d = detail;
  std::array<std::size_t, d::kC3dMarkers> idx{};
  std::string missing;
  for (int m = 0; m < d::kC3dMarkers; ++m) {
    idx[std::size_t(m)] = f.points();
    for (const char* n : d::c3d_marker_names()[std::size_t(m)])
      if (idx[std::size_t(m)] == f.points()) idx[std::size_t(m)] = f.marker(n);
    if (idx[std::size_t(m)] == f.points()) missing += std::string(missing.empty() ? "" : ", ") + d::c3d_marker_names()[std::size_t(m)][0];
  }
  if (!missing.empty())
    throw ParseError(source, 0, "no marker labelled " + missing + " (the 13-joint map needs CMU's plug-in-gait marker set)");

  bool y_up = false;
  if (const C3dParameter* ys = f.find("POINT", "Y_SCREEN"); ys != nullptr && ys->type == -1) {
    const std::string a = detail::c3d_upper(detail::c3d_trim(ys->data));
    if (a == "+Y") y_up = true;
    else if (a != "+Z" && !a.empty()) throw ParseError(source, 0, "POINT:Y_SCREEN '" + a + "' (act reads a +Z or +Y up axis)");
  }

  SkeletonSequence<double> seq;
  seq.frame_rate_hz = f.rate_hz;
  seq.times.reserve(f.frames);
  seq.frames.reserve(f.frames);
  std::array<V, d::kC3dMarkers> p;
  std::array<bool, d::kC3dMarkers> ok{};
  auto unit = [](const V& v, V& out) {  // false for a (near) zero vector: the markers coincide
    const double n = v.norm();
    if (!(n > 1e-6)) return false;
    out = v / n;
    return true;
  };
  for (std::size_t fr = 0; fr < f.frames; ++fr) {
    for (int m = 0; m < d::kC3dMarkers; ++m) {
      const std::size_t i = idx[std::size_t(m)];
      ok[std::size_t(m)] = f.is_valid(fr, i);
      const V raw = f.point(fr, i) * f.metres_per_unit;
      p[std::size_t(m)] = y_up ? frames::cmu_to_world<double>(raw) : raw;
    }
    auto all = [&](std::initializer_list<int> ms) {
      for (int m : ms)
        if (!ok[std::size_t(m)]) return false;
      return true;
    };
    auto P = [&](int m) -> const V& { return p[std::size_t(m)]; };
    SkeletonFrame<double> s;
    if (all({d::lfhd, d::rfhd, d::lbhd, d::rbhd})) {
      const V centre = (P(d::lfhd) + P(d::rfhd) + P(d::lbhd) + P(d::rbhd)) / 4;
      V fwd, right, up;
      if (unit((P(d::lfhd) + P(d::rfhd) - P(d::lbhd) - P(d::rbhd)) / 2, fwd) &&
          unit((P(d::rfhd) + P(d::rbhd) - P(d::lfhd) - P(d::lbhd)) / 2, right) && unit(right.cross(fwd), up)) {
        fwd = up.cross(right).normalized();  // orthonormal: the band is not a rectangle
        const V top = centre + mp.head_top_above_band_m * up;
        s.set(Joint::head, top);
        s.set(Joint::nose, top + nose.forward_m * fwd - nose.below_head_top_m * up);
      }
    }
    const bool pelvis = all({d::lasi, d::rasi, d::lpsi, d::rpsi});
    if (pelvis) s.set(Joint::hip, (P(d::lasi) + P(d::rasi) + P(d::lpsi) + P(d::rpsi)) / 4);
    if (pelvis && all({d::lsho, d::rsho})) {
      const V pc = (P(d::lasi) + P(d::rasi) + P(d::lpsi) + P(d::rpsi)) / 4;
      V trunk;
      if (unit((P(d::lsho) + P(d::rsho)) / 2 - pc, trunk)) {
        s.set(Joint::left_shoulder, P(d::lsho) - mp.shoulder_below_acromion_m * trunk);
        s.set(Joint::right_shoulder, P(d::rsho) - mp.shoulder_below_acromion_m * trunk);
      }
    }
    auto direct = [&](Joint j, int m) {
      if (ok[std::size_t(m)]) s.set(j, P(m));
    };
    direct(Joint::left_elbow, d::lelb);
    direct(Joint::right_elbow, d::relb);
    direct(Joint::left_knee, d::lkne);
    direct(Joint::right_knee, d::rkne);
    direct(Joint::left_foot, d::lank);
    direct(Joint::right_foot, d::rank);
    if (all({d::lwra, d::lwrb})) s.set(Joint::left_hand, (P(d::lwra) + P(d::lwrb)) / 2);
    if (all({d::rwra, d::rwrb})) s.set(Joint::right_hand, (P(d::rwra) + P(d::rwrb)) / 2);
    seq.push_back(static_cast<double>(fr) / f.rate_hz, s);
  }
  return seq;
}

}  // namespace act::mocap
