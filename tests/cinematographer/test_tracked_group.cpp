// TrackedGroupInput (tracked_group.hpp): unlabelled skeletons in a different order every frame
// become the GroupCinematographer's indices by the documented rules:
//  * index 0 is the person the drone faces at the first frame with ids (here the one on the
//    left, not the first detection nor the first id), the other then index 1;
//  * the order of the detections does not matter: every frame each index holds the same
//    person's measurement;
//  * a person who appears later takes the next free index; one who leaves for a moment gets
//    an empty frame at their index and the same index back when seen again;
//  * no allocation per frame.
#include <act/cinematographer/tracked_group.hpp>
#include <act/mocap/synthetic.hpp>

#include "alloc_counter.hpp"
#include "check.hpp"

#include <cmath>
#include <cstdio>

namespace {
using Frame = act::SkeletonFrame<double>;

bool same(const Frame& a, const Frame& b) {
  if (a.valid != b.valid || a.valid.none()) return false;
  for (int j = 0; j < act::kJointCount; ++j)
    if (a.valid.test(static_cast<std::size_t>(j)) && (a.positions.col(j) - b.positions.col(j)).norm() > 1e-12) return false;
  return true;
}
}  // namespace

int main() {
  namespace cin = act::cinematographer;
  // Three people of different proportions, standing 5 m ahead: A straight ahead of the origin,
  // B to its left (+y), C to its right, appearing later.
  act::mocap::SyntheticBody ba, bb, bc;
  bb.thigh = 0.50, bb.torso = 0.46;
  bc.upper_arm = 0.34, bc.shin = 0.47;
  const act::mocap::detail::SyntheticPose q{};
  const double rate = 25;
  const Eigen::Vector3d drone(0, 0, 1.5);
  const double yaw = std::atan2(2.0, 5.0);  // the drone faces B

  cin::TrackedGroupInput<double, 4> tg;
  cin::TrackedGroupInput<double, 4>::Detections det;
  int id_a = -1, id_b = -1, id_c = -1;
  long ok_frames = 0, allocs = 0;
  for (int k = 0; k < 120; ++k) {
    const double t = k / rate, dx = 0.02 * k;  // everyone walks slowly forward
    const Frame a = act::mocap::detail::synthetic_frame(ba, 5 + dx, 0, q);
    const Frame b = act::mocap::detail::synthetic_frame(bb, 5 + dx, 2, q);
    const Frame c = act::mocap::detail::synthetic_frame(bc, 5 + dx, -2, q);
    const bool c_here = k >= 30;
    const bool b_here = !(k >= 60 && k < 70);  // B leaves the view for 0.4 s
    // A different order every frame (the detector's order means nothing).
    const Frame* people[3] = {&a, b_here ? &b : nullptr, c_here ? &c : nullptr};
    det.clear();
    for (int i = 0; i < 3; ++i) {
      const Frame* p = people[(i + k) % 3];
      if (k % 2 == 1) p = people[(2 - i + k) % 3];
      if (p != nullptr) det.push(*p);
    }
    const long before = act::test::allocations();
    tg.update(t, det, drone, yaw);
    allocs += act::test::allocations() - before;
    const auto& in = tg.input();
    if (k == 0) {
      id_b = tg.id_at(0);
      id_a = tg.id_at(1);
      ACT_CHECK(id_a >= 0 && id_b >= 0 && id_a != id_b);
      ACT_CHECK(tg.tracker().find(id_b) != nullptr);
    }
    if (k == 30) id_c = tg.id_at(2);
    bool ok = tg.id_at(0) == id_b && tg.id_at(1) == id_a && same(in.measured[1], a);
    ok = ok && (b_here ? same(in.measured[0], b) : in.measured[0].valid.none());
    if (c_here) ok = ok && id_c >= 0 && tg.id_at(2) == id_c && same(in.measured[2], c) && in.count == 3;
    else ok = ok && in.count == 2 && tg.id_at(2) == -1;
    if (!ok) std::printf("frame %d: ids at 0..2 = %d %d %d (A %d, B %d, C %d), count %d\n", k, tg.id_at(0), tg.id_at(1),
                         tg.id_at(2), id_a, id_b, id_c, in.count);
    ok_frames += ok ? 1 : 0;
  }
  std::printf("TrackedGroupInput: %ld of 120 frames with every index holding its person; %ld allocations per-frame\n",
              ok_frames, allocs);
  ACT_CHECK(ok_frames == 120);
  ACT_CHECK(allocs == 0);
  return act::test::finish();
}
