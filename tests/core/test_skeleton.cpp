#include <act/core/skeleton.hpp>

#include "check.hpp"

using act::Joint;
using F = act::SkeletonFrame<double>;

static F tpose() {
  F f;
  f.set(Joint::Head, {0, 0, 1.75});
  f.set(Joint::Nose, {0.1, 0, 1.65});
  f.set(Joint::Hip, {0, 0, 1.0});
  f.set(Joint::LeftShoulder, {0, 0.2, 1.45});
  f.set(Joint::RightShoulder, {0, -0.2, 1.45});
  f.set(Joint::LeftElbow, {0, 0.5, 1.45});
  f.set(Joint::RightElbow, {0, -0.5, 1.45});
  f.set(Joint::LeftHand, {0, 0.75, 1.45});
  f.set(Joint::RightHand, {0, -0.75, 1.45});
  f.set(Joint::LeftKnee, {0, 0.1, 0.5});
  f.set(Joint::RightKnee, {0, -0.1, 0.5});
  f.set(Joint::LeftFoot, {0, 0.1, 0.08});
  f.set(Joint::RightFoot, {0, -0.1, 0.08});
  return f;
}

int main() {
  static_assert(act::kJointCount == 13);
  ACT_CHECK(act::name(Joint::RightFoot) == "right_foot");
  ACT_CHECK(act::index(Joint::Head) == 0 && act::index(Joint::RightFoot) == 12);

  F f = tpose();
  ACT_CHECK(f.all_valid());
  Eigen::Vector3d c, n;
  ACT_CHECK(act::centroid(f, c));
  ACT_CHECK_NEAR(c.y(), 0.0, 1e-12);
  ACT_CHECK_NEAR(c.x(), 0.1 / 13, 1e-12);
  ACT_CHECK(act::neck(f, n));
  ACT_CHECK_NEAR((n - Eigen::Vector3d(0, 0, 1.45)).norm(), 0.0, 1e-12);

  // A rigid shift of 0.3 m moves every limb end by 0.3 m.
  F g = f;
  g.positions.colwise() += Eigen::Vector3d(0.3, 0, 0);
  ACT_CHECK_NEAR(act::mean_limb_distance(f, g), 0.3, 1e-12);
  ACT_CHECK_NEAR(act::mean_joint_distance(f, g), 0.3, 1e-12);

  // Moving one hand by 0.4 m changes only the forearm limb, by half of that.
  F h = f;
  h.set(Joint::LeftHand, f.position(Joint::LeftHand) + Eigen::Vector3d(0, 0, 0.4));
  const auto d = act::limb_distances(f, h);
  int changed = 0;
  for (double v : d) changed += v > 1e-12;
  ACT_CHECK(changed == 1);
  ACT_CHECK_NEAR(act::mean_limb_distance(f, h), 0.2 / act::kLimbCount, 1e-12);

  // Invalid joints are left out, never read.
  F k = f;
  k.invalidate(Joint::LeftShoulder);
  ACT_CHECK(!act::neck(k, n));
  ACT_CHECK(!k.all_valid());
  ACT_CHECK(std::isfinite(act::mean_limb_distance(f, k)));
  F none;
  ACT_CHECK(!act::centroid(none, c));
  ACT_CHECK(std::isnan(act::mean_limb_distance(none, f)));
  // A NaN position set through set() is not valid.
  k.set(Joint::Head, Eigen::Vector3d(std::nan(""), 0, 0));
  ACT_CHECK(!k.is_valid(Joint::Head));

  // Limb lengths survive a cast to float.
  const auto ff = f.cast<float>();
  ACT_CHECK_NEAR(act::limb_length(ff, act::kLimbs[1]), 0.4, 1e-6);
  return act::test::finish();
}
