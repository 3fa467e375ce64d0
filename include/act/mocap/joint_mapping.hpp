// act/mocap/joint_mapping.hpp: what the loaders share when they turn a MoCap
// skeleton into act's 13 joints (act/core/skeleton.hpp): the nose model and the
// capture-frame -> W conversion.
//
// CMU has no nose bone (issue 2): the nose is a fixed offset from the head bone,
// carried by the head's rotation. In the rest pose of every skeleton read here
// (CMU ASF, both BVH families) the subject faces +z with +y up, so the offset is
// written in that rest frame: `forward_m` along +z and `below_head_top_m` down
// from the head's end point. The defaults are adult anthropometry (vertex to nose
// tip about 0.12 m down, nose tip about 0.10 m in front of the vertex); they are
// a model, not a measurement: docs/skeleton.md.
#pragma once

#include <act/core/frames.hpp>
#include <act/core/skeleton.hpp>

#include <Eigen/Core>

namespace act::mocap {

struct NoseModel {
  double forward_m = 0.10;         ///< along the head's rest forward axis (+z of the capture rest pose)
  double below_head_top_m = 0.12;  ///< down the head's rest up axis (-y) from the head top
};

namespace detail {

/// Nose offset in the rest frame (capture axes, y up, z forward) in file units.
inline Eigen::Vector3d nose_rest_offset(const NoseModel& m, double metres_per_unit) {
  return Eigen::Vector3d(0.0, -m.below_head_top_m, m.forward_m) / metres_per_unit;
}

/// A capture-frame point (file units, y up) -> W (ENU, z up, metres).
inline Eigen::Vector3d capture_to_world(const Eigen::Vector3d& p, double metres_per_unit) {
  return frames::cmu_to_world<double>(p * metres_per_unit);
}

}  // namespace detail
}  // namespace act::mocap
