// act/mocap/align.hpp: comparing two copies of one recording that live on different
// skeletons (a retargeted BVH vs the subject's own ASF): a similarity fit of a path
// restricted to yaw, and joint flexion angles. Both survive retargeting, which
// changes bone lengths, overall scale and the placement of the capture origin.
#pragma once

#include <act/core/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace act::mocap {

/// b ~ scale * Rz(yaw) * a + translation.
struct YawSimilarity {
  double yaw = 0;    ///< radians, about W's z (up)
  double scale = 1;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double rms = std::numeric_limits<double>::quiet_NaN();  ///< residual, in b's units

  Eigen::Vector3d apply(const Eigen::Vector3d& a) const {
    return scale * (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * a) + translation;
  }
};

/// Least-squares fit of b_i ~ s Rz(yaw) a_i + t (Umeyama's closed form, with the
/// rotation restricted to the vertical axis: the yaw is the angle of the 2x2
/// cross-covariance of the horizontal parts, s = sum b'.R a' / sum |a'|^2).
/// Needs a.size() == b.size() >= 2 and a not all equal; returns rms = NaN otherwise.
inline YawSimilarity fit_yaw_similarity(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  YawSimilarity r;
  const std::size_t n = a.size();
  if (n < 2 || b.size() != n) return r;
  Eigen::Vector3d ma = Eigen::Vector3d::Zero(), mb = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= double(n);
  mb /= double(n);
  double sc = 0, ss = 0, aa = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = a[i] - ma, q = b[i] - mb;
    sc += p.x() * q.x() + p.y() * q.y();
    ss += p.x() * q.y() - p.y() * q.x();
    aa += p.squaredNorm();
  }
  if (!(aa > 0)) return r;
  r.yaw = std::atan2(ss, sc);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(r.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double bra = 0;
  for (std::size_t i = 0; i < n; ++i) bra += (b[i] - mb).dot(R * (a[i] - ma));
  r.scale = bra / aa;
  r.translation = mb - r.scale * (R * ma);
  double e = 0;
  for (std::size_t i = 0; i < n; ++i) e += (b[i] - r.apply(a[i])).squaredNorm();
  r.rms = std::sqrt(e / double(n));
  return r;
}

/// Flexion at joint `b` of the chain a-b-c, in radians: 0 when straight, the angle
/// between the segments a->b and b->c. NaN when a joint is invalid.
inline double flexion_angle(const SkeletonFrame<double>& f, Joint a, Joint b, Joint c) {
  if (!f.is_valid(a) || !f.is_valid(b) || !f.is_valid(c)) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d u = f.position(b) - f.position(a), v = f.position(c) - f.position(b);
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

}  // namespace act::mocap
