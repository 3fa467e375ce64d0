// Built against an installed act: proves headers, targets and the Eigen dependency travel.
#include <act/core.hpp>

#include <cstdio>

int main() {
  act::SkeletonFrame<double> f;
  for (int j = 0; j < act::kJointCount; ++j) f.set(static_cast<act::Joint>(j), Eigen::Vector3d(j, 0, 1));
  Eigen::Vector3d c;
  if (!act::centroid(f, c) || std::abs(c.x() - 6.0) > 1e-12) return 1;
  std::printf("act consumer ok: centroid x = %.1f\n", c.x());
  return 0;
}
