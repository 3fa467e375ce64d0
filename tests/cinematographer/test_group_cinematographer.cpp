// The group loop (act/cinematographer/group.hpp), no data needed (act's synthetic subjects):
//  1. one subject in target mode is the single-subject Cinematographer, bit for bit, frame
//     for frame (the synthetic walker and dancer, the drone flying every segment handed over);
//  2. a couple, one of whom disappears: the group mode keeps filming the one left (a segment
//     most frames, that subject in frame, its 2 m sphere kept), and so does target mode aimed
//     at the one left; aimed at the one who left it answers no_subject;
//  3. every known person is an obstacle: target mode never flies into the partner's sphere;
//  4. no allocation per update with two subjects; parameters validated.
#include "alloc_counter.hpp"

#include <act/cinematographer/group.hpp>
#include <act/mocap/resample.hpp>
#include <act/mocap/synthetic.hpp>
#include <act/sim/metrics.hpp>
#include <act/sim/simulator.hpp>

#include "check.hpp"

#include <cmath>

namespace cine = act::cinematographer;
using V3 = Eigen::Vector3d;
using Group = cine::GroupCinematographer<double, 4>;

namespace {

act::SkeletonSequence<double> clip(act::mocap::SyntheticMotion m, double seconds) {
  act::mocap::SyntheticParams p;
  p.motion = m;
  p.duration_s = seconds;
  return act::mocap::resample(act::mocap::synthetic_clip(p), 25.0);
}

act::SkeletonFrame<double> shifted(const act::SkeletonFrame<double>& f, const V3& d) {
  act::SkeletonFrame<double> g = f;
  for (int j = 0; j < act::kJointCount; ++j) g.positions.col(j) += d;
  return g;
}

bool same_segment(const act::planning::MinSnapSegment<double>& a, const act::planning::MinSnapSegment<double>& b) {
  if (a.duration() != b.duration()) return false;
  for (double tau : {0.0, 0.04, 0.5 * a.duration(), a.duration()}) {
    const auto sa = a.state(tau), sb = b.state(tau);
    if (!(sa.position == sb.position) || !(sa.velocity == sb.velocity) || sa.yaw != sb.yaw) return false;
  }
  return true;
}

}  // namespace

int main() {
  // ---- 1. a group of one in target mode == the paper's loop, bit for bit (the walker also
  // from 2.6 m in front: it walks at the drone, the look-ahead escapes).
  struct Case {
    act::mocap::SyntheticMotion motion;
    act::sim::InitialPose start;
  };
  for (const Case& c : {Case{act::mocap::SyntheticMotion::walker, {}}, Case{act::mocap::SyntheticMotion::dancer, {}},
                        Case{act::mocap::SyntheticMotion::walker, {2.6, 0.3, 0}}}) {
    const auto motion = c.motion;
    const auto seq = clip(motion, 12);
    cine::Cinematographer<double> single;
    cine::GroupCinematographerParams<double> gp;
    gp.mode = cine::GroupMode::target;
    gp.target = 0;
    Group group(gp);
    double pitch = 0;
    act::planning::DroneState<double> d1 = act::sim::initial_state(seq.frames[0], c.start, pitch), d2 = d1;
    act::planning::MinSnapSegment<double> s1, s2;
    bool h1 = false, h2 = false;
    double t1 = 0, t2 = 0;
    cine::CinematographerOutput<double> o1;
    Group::Input in;
    in.count = 1;
    Group::Output o2;
    long frames = 0, equal = 0, segments = 0, escapes = 0;
    for (std::size_t k = 0; k < seq.size(); ++k) {
      const double t = seq.times[k];
      if (h1) d1 = s1.state(t - t1);
      if (h2) d2 = s2.state(t - t2);
      single.update(t, seq.frames[k], d1, o1);
      in.measured[0] = seq.frames[k];
      group.update(t, in, d2, o2);
      const auto& g = o2.loop;
      const bool eq = o1.status == g.status && o1.plan_status == g.plan_status && o1.retreat_status == g.retreat_status &&
                      o1.view_status == g.view_status && o1.gimbal_pitch == g.gimbal_pitch && o1.gimbal_yaw == g.gimbal_yaw &&
                      o1.target == g.target && o1.guard == g.guard && o1.escape_status == g.escape_status &&
                      o1.predicted_clearance == g.predicted_clearance && o1.refined_joints == g.refined_joints &&
                      o1.model_joints == g.model_joints && o1.viewpoint.position == g.viewpoint.position &&
                      (!o1.has_segment() || same_segment(o1.segment, g.segment)) && d1.position == d2.position;
      equal += eq ? 1 : 0;
      ++frames;
      segments += o1.has_segment() ? 1 : 0;
      escapes += o1.status == cine::CinematographerStatus::escape ? 1 : 0;
      if (o1.has_segment()) s1 = o1.segment, h1 = true, t1 = t;
      if (g.has_segment()) s2 = g.segment, h2 = true, t2 = t;
    }
    std::printf("%-7s %ld frames, %ld identical (%ld segments, %ld escapes)\n", std::string(act::mocap::to_string(motion)).c_str(),
                frames, equal, segments, escapes);
    ACT_CHECK(frames > 250);
    ACT_CHECK(equal == frames);
    ACT_CHECK(segments > frames / 2);
  }

  // ---- 2-3. a couple (the dancer and a copy of it 1.2 m away, half a turn later); the copy
  // disappears at 4 s.
  const auto dancer = clip(act::mocap::SyntheticMotion::dancer, 12);
  const std::size_t gone = 100;  // frame of t = 4 s
  const V3 offset(1.2, 0.3, 0);
  auto partner_at = [&](std::size_t k) {
    return k < gone ? shifted(dancer.frames[(k + 30) % dancer.size()], offset) : act::SkeletonFrame<double>{};
  };
  for (int mode = 0; mode < 3; ++mode) {  // 0: group, 1: target = the one left, 2: target = the one who left
    cine::GroupCinematographerParams<double> gp;
    gp.mode = mode == 0 ? cine::GroupMode::group : cine::GroupMode::target;
    gp.target = mode == 2 ? 1 : 0;
    Group group(gp);
    double pitch = 0;
    act::planning::DroneState<double> drone = act::sim::initial_state(dancer.frames[0], {4.5, 1.5, 60}, pitch);
    act::planning::MinSnapSegment<double> seg;
    bool have = false;
    double t0 = 0;
    Group::Input in;
    in.count = 2;
    Group::Output out;
    long after = 0, with_segment = 0, in_view = 0, one_known = 0, no_subject = 0, centred_on_left = 0;
    double min_d_left = 1e9, min_d_partner = 1e9;
    act::PinholeCamera<double> cam;
    for (std::size_t k = 0; k < dancer.size(); ++k) {
      const double t = dancer.times[k];
      if (have) drone = seg.state(t - t0);
      in.measured[0] = dancer.frames[k];
      in.measured[1] = partner_at(k);
      V3 c0 = V3::Zero();
      act::centroid(dancer.frames[k], c0);
      min_d_left = std::min(min_d_left, (drone.position - c0).norm());
      if (k < gone) {
        V3 c1 = V3::Zero();
        act::centroid(in.measured[1], c1);
        min_d_partner = std::min(min_d_partner, (drone.position - c1).norm());
      }
      group.update(t, in, drone, out);
      if (out.has_segment()) seg = out.loop.segment, have = true, t0 = t;
      if (k >= gone + 25) {  // 1 s after: the partner's refiner has run out of model (max_gap 0.5 s)
        ++after;
        with_segment += out.has_segment() ? 1 : 0;
        one_known += out.subjects == 1 ? 1 : 0;
        no_subject += out.loop.status == cine::CinematographerStatus::no_subject ? 1 : 0;
        in_view += act::sim::in_frame(dancer.frames[k], act::CameraPose<double>{drone.position, drone.yaw, out.loop.gimbal_pitch}, cam)
                       ? 1
                       : 0;
        centred_on_left += (out.loop.viewpoint.subject_centre - c0).norm() < 0.5 ? 1 : 0;
      }
    }
    std::printf("mode %d: %ld frames after the partner left: %ld with a segment, %ld one subject known, %ld no_subject, %ld the one left "
                "in frame, %ld aimed at it; min distance %.2f m (left), %.2f m (partner, before it left)\n",
                mode, after, with_segment, one_known, no_subject, in_view, centred_on_left, min_d_left, min_d_partner);
    ACT_CHECK(after > 150);
    ACT_CHECK(one_known == after);
    ACT_CHECK(min_d_left >= 2.0);
    ACT_CHECK(min_d_partner >= 2.0);  // target mode included: the partner is an obstacle
    if (mode < 2) {
      ACT_CHECK(with_segment >= after * 8 / 10);
      ACT_CHECK(in_view >= after * 9 / 10);
      ACT_CHECK(centred_on_left >= after * 9 / 10);
      ACT_CHECK(no_subject == 0);
    } else {
      ACT_CHECK(no_subject == after);
    }
  }

  // ---- 4. no allocation per update with two subjects; parameters.
  {
    Group group;
    double pitch = 0;
    act::planning::DroneState<double> drone = act::sim::initial_state(dancer.frames[0], {4.5, 1.5, 60}, pitch);
    Group::Input in;
    in.count = 2;
    Group::Output out;
    act::planning::MinSnapSegment<double> seg;
    bool have = false;
    double t0 = 0;
    const long before = act::test::allocations();
    for (std::size_t k = 0; k < 200; ++k) {
      const double t = dancer.times[k];
      if (have) drone = seg.state(t - t0);
      in.measured[0] = dancer.frames[k];
      in.measured[1] = partner_at(k);
      group.update(t, in, drone, out);
      if (out.has_segment()) seg = out.loop.segment, have = true, t0 = t;
    }
    const long during = act::test::allocations() - before;
    ACT_CHECK(during == 0);
    cine::GroupCinematographerParams<double> bad;
    bad.target = 4;
    ACT_CHECK_THROWS(Group{bad}, act::InvalidParameter, "target");
    bad.target = 0;
    bad.view.frame_margin = -1;
    ACT_CHECK_THROWS(Group{bad}, act::InvalidParameter, "frame_margin");
  }
  return act::test::finish();
}
