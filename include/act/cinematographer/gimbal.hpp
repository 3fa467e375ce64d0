// act/cinematographer/gimbal.hpp: the gimbal command both camera loops send.
//
// The paper's camera (Zenmuse X3) sits on a gimbal; the loops command the pitch (and, for a
// 3-axis gimbal, the pan) of the line from where the camera will be at the next frame to
// where the subject will be, so the subject is centred in the frame the camera takes next.
// Frames: W = ENU; pitch up positive, yaw ENU (act/core/frames.hpp).
#pragma once

#include <act/core/frames.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace act::cinematographer {

/// Pitch (clamped to the gimbal's range) and pan of the line camera -> subject. A degenerate
/// line (coincident or non-finite points) leaves `pitch` and `pan` unchanged and returns false.
template <typename Scalar>
bool aim_gimbal(const Eigen::Matrix<Scalar, 3, 1>& camera, const Eigen::Matrix<Scalar, 3, 1>& subject,
                Scalar min_pitch, Scalar max_pitch, Scalar& pitch, Scalar& pan) noexcept {
  const Eigen::Matrix<Scalar, 3, 1> d = subject - camera;
  if (!d.allFinite() || !(d.norm() > Scalar(1e-6))) return false;
  Scalar yaw = 0, p = 0;
  frames::yaw_pitch_from_direction<Scalar>(d, yaw, p);
  pitch = std::clamp(p, min_pitch, max_pitch);
  pan = yaw;
  return true;
}

}  // namespace act::cinematographer
