// act/viewpoint/body_model.hpp: a body as capsules per bone, for occlusion between people.
//
// The 13-joint skeleton has no surface; to say whether a joint of one person is hidden
// behind another person from a camera we give each bone a radius (a capsule: the points
// within r of the bone segment). The radii are the half-widths of an adult's body parts
// (anthropometric tables give a shoulder breadth of ~0.40 m, a chest depth of ~0.23 m, a
// head breadth of ~0.15 m, upper-arm / forearm / thigh / calf girths of ~0.30 / 0.25 /
// 0.55 / 0.37 m, i.e. radii ~0.05 / 0.04 / 0.09 / 0.06 m); they are deliberately round
// numbers, stated once here, and the same for everyone:
//
//   capsule            joints                       radius (m)
//   head               head .. neck                 0.10
//   trunk              neck .. hip                  0.15   (chest half-depth and half the hip width)
//   shoulders          left .. right shoulder       0.08
//   upper arms         shoulder .. elbow            0.05
//   forearms           elbow .. hand                0.04
//   thighs             hip .. knee                  0.08
//   shins              knee .. foot                 0.05
//
// (neck = midpoint of the shoulders, as in act/core/skeleton.hpp). A joint p is hidden by a
// body from an eye o when the sight line o -> p passes through one of that body's capsules
// at a point strictly nearer to o than p (the capsule is in front of the joint). The
// orthographic variant (a camera far away along a unit direction d) uses the sight line
// p -> p + L d. A joint is never hidden by its own body here: self-occlusion is the single
// subject's business (the paper's PCA view, metrics.hpp) and not what a group view adds.
//
// Eigen only; noexcept; no allocation.
#pragma once

#include <act/core/skeleton.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace act::viewpoint {

inline constexpr int kCapsuleCount = 11;

/// Pseudo-joint index of the neck (midpoint of the shoulders) in the capsule table.
inline constexpr int kNeckIndex = -1;

struct CapsuleSpec {
  int a, b;        ///< joint indices (kNeckIndex for the neck)
  double radius;   ///< m
};

inline constexpr std::array<CapsuleSpec, kCapsuleCount> kBodyCapsules{{
    {index(Joint::head), kNeckIndex, 0.10},
    {kNeckIndex, index(Joint::hip), 0.15},
    {index(Joint::left_shoulder), index(Joint::right_shoulder), 0.08},
    {index(Joint::left_shoulder), index(Joint::left_elbow), 0.05},
    {index(Joint::right_shoulder), index(Joint::right_elbow), 0.05},
    {index(Joint::left_elbow), index(Joint::left_hand), 0.04},
    {index(Joint::right_elbow), index(Joint::right_hand), 0.04},
    {index(Joint::hip), index(Joint::left_knee), 0.08},
    {index(Joint::hip), index(Joint::right_knee), 0.08},
    {index(Joint::left_knee), index(Joint::left_foot), 0.05},
    {index(Joint::right_knee), index(Joint::right_foot), 0.05},
}};

/// One body's capsules in W, built from a pose (a capsule with a missing joint is absent).
template <typename Scalar = double>
struct BodyCapsules {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  std::array<Vec3, kCapsuleCount> a{}, b{};
  std::array<Scalar, kCapsuleCount> radius{};
  std::array<bool, kCapsuleCount> present{};
  int count = 0;
  Vec3 centre = Vec3::Zero();  ///< of the capsule end points
  Scalar bound = 0;            ///< radius of a sphere about centre holding every capsule (m)

  BodyCapsules() = default;
  explicit BodyCapsules(const SkeletonFrame<Scalar>& pose) noexcept { set(pose); }

  void set(const SkeletonFrame<Scalar>& pose) noexcept {
    count = 0;
    Vec3 nk = Vec3::Zero();
    const bool have_neck = neck(pose, nk) && nk.allFinite();
    auto joint = [&](int j, Vec3& out) {
      if (j == kNeckIndex) {
        out = nk;
        return have_neck;
      }
      if (!pose.valid.test(static_cast<std::size_t>(j))) return false;
      out = pose.positions.col(j);
      return bool(out.allFinite());
    };
    for (int i = 0; i < kCapsuleCount; ++i) {
      const auto& c = kBodyCapsules[static_cast<std::size_t>(i)];
      const auto k = static_cast<std::size_t>(i);
      present[k] = joint(c.a, a[k]) && joint(c.b, b[k]);
      radius[k] = Scalar(c.radius);
      count += present[k] ? 1 : 0;
    }
    centre.setZero();
    bound = 0;
    if (count == 0) return;
    for (int i = 0; i < kCapsuleCount; ++i)
      if (present[static_cast<std::size_t>(i)]) centre += a[static_cast<std::size_t>(i)] + b[static_cast<std::size_t>(i)];
    centre /= Scalar(2 * count);
    for (int i = 0; i < kCapsuleCount; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (present[k])
        bound = std::max(bound, std::max((a[k] - centre).norm(), (b[k] - centre).norm()) + radius[k]);
    }
  }
};

namespace detail {

/// Closest points of the segments [p0, p1] and [q0, q1]: parameters s (on p) and t (on q)
/// in [0, 1]; returns the squared distance. The standard clamped solution of the 2x2 normal
/// equations (degenerate segments handled).
template <typename Scalar>
Scalar segment_segment_distance2(const Eigen::Matrix<Scalar, 3, 1>& p0, const Eigen::Matrix<Scalar, 3, 1>& p1,
                                 const Eigen::Matrix<Scalar, 3, 1>& q0, const Eigen::Matrix<Scalar, 3, 1>& q1,
                                 Scalar& s, Scalar& t) noexcept {
  const Eigen::Matrix<Scalar, 3, 1> d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const Scalar a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const Scalar tiny = Scalar(1e-12);
  if (a <= tiny && e <= tiny) {
    s = t = 0;
    return r.squaredNorm();
  }
  if (a <= tiny) {
    s = 0;
    t = std::clamp(f / e, Scalar(0), Scalar(1));
  } else {
    const Scalar c = d1.dot(r);
    if (e <= tiny) {
      t = 0;
      s = std::clamp(-c / a, Scalar(0), Scalar(1));
    } else {
      const Scalar b = d1.dot(d2), den = a * e - b * b;
      s = den > tiny ? std::clamp((b * f - c * e) / den, Scalar(0), Scalar(1)) : Scalar(0);
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, Scalar(0), Scalar(1));
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, Scalar(0), Scalar(1));
      }
    }
  }
  return (p0 + d1 * s - (q0 + d2 * t)).squaredNorm();
}

}  // namespace detail

/// True when the sight line from `eye` to `p` passes through one of `body`'s capsules in
/// front of p. The last 2 cm before p are not tested (a joint touching a partner's capsule
/// is not hidden by it).
template <typename Scalar>
bool hidden_by(const Eigen::Matrix<Scalar, 3, 1>& eye, const Eigen::Matrix<Scalar, 3, 1>& p,
               const BodyCapsules<Scalar>& body) noexcept {
  const Eigen::Matrix<Scalar, 3, 1> seg = p - eye;
  const Scalar len = seg.norm();
  if (!(len > Scalar(0.05))) return false;
  const Eigen::Matrix<Scalar, 3, 1> end = eye + seg * ((len - Scalar(0.02)) / len);
  if (body.count == 0) return false;
  {  // the bounding sphere first: most sight lines miss it
    Scalar s = 0, t = 0;
    if (detail::segment_segment_distance2<Scalar>(eye, end, body.centre, body.centre, s, t) >= body.bound * body.bound)
      return false;
  }
  for (int i = 0; i < kCapsuleCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!body.present[k]) continue;
    Scalar s = 0, t = 0;
    const Scalar d2 = detail::segment_segment_distance2<Scalar>(eye, end, body.a[k], body.b[k], s, t);
    if (d2 < body.radius[k] * body.radius[k]) return true;
  }
  return false;
}

/// Valid joints of `pose` hidden behind `other` seen from `eye` (perspective), and the valid count.
template <typename Scalar>
int joints_hidden_by(const SkeletonFrame<Scalar>& pose, const BodyCapsules<Scalar>& other,
                     const Eigen::Matrix<Scalar, 3, 1>& eye, int& valid) noexcept {
  int hidden = 0;
  valid = 0;
  for (int j = 0; j < kJointCount; ++j) {
    if (!pose.valid.test(static_cast<std::size_t>(j)) || !pose.positions.col(j).allFinite()) continue;
    ++valid;
    if (hidden_by<Scalar>(eye, pose.positions.col(j), other)) ++hidden;
  }
  return hidden;
}

/// Mutual occlusion of two people from a camera at `eye`: the fraction of the valid joints of
/// both that are hidden behind the other person's body (capsules above). 0 .. 1; NaN when
/// neither has a valid joint.
template <typename Scalar>
Scalar mutual_occlusion(const SkeletonFrame<Scalar>& a, const SkeletonFrame<Scalar>& b,
                        const Eigen::Matrix<Scalar, 3, 1>& eye) noexcept {
  const BodyCapsules<Scalar> ca(a), cb(b);
  int na = 0, nb = 0;
  const int ha = joints_hidden_by(a, cb, eye, na), hb = joints_hidden_by(b, ca, eye, nb);
  if (na + nb == 0) return std::numeric_limits<Scalar>::quiet_NaN();
  return Scalar(ha + hb) / Scalar(na + nb);
}

}  // namespace act::viewpoint
