// act/sim/group_systems.hpp: the camera systems of a two-subject run (issue 14), behind the
// simulator's step_pair (simulator.hpp, Partner):
//  * GroupActSystem: act::cinematographer::GroupCinematographer with the subject as index 0
//    and the partner as index 1, in GroupMode::group (the pair's view) or GroupMode::target
//    (the paper's view of the subject, the partner an obstacle);
//  * PairActiveTrackSystem: the Active Track baseline following the pair's centroid (a
//    tracker's box around both): it is fed the "pair skeleton", joint by joint the midpoint
//    of the two people's joints (the one seen when only one is), whose centroid is the pair's.
//  * TrackedGroupActSystem: GroupActSystem fed by identity from the tracker instead of the
//    truth's labels: both measured skeletons unlabelled, in an order shuffled per frame
//    (seeded), through cinematographer::TrackedGroupInput (refinement::SubjectTracker; the
//    filmed person is the one the drone faces at the start); it reports the ids given to the
//    truth's subject and partner (IdentityRecord) for the simulator's identity-switch count.
// ACT aimed at the subject with the partner unknown is the plain ActSystem (systems.hpp): it
// has no step_pair, so the simulator hands it the subject only.
#pragma once

#include <act/cinematographer/group.hpp>
#include <act/cinematographer/tracked_group.hpp>
#include <act/sim/systems.hpp>

#include <cstdint>
#include <random>

namespace act::sim {

/// Joint by joint the midpoint of a and b (the valid one where only one is).
inline SkeletonFrame<double> pair_skeleton(const SkeletonFrame<double>& a, const SkeletonFrame<double>& b) noexcept {
  SkeletonFrame<double> m;
  for (int j = 0; j < kJointCount; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const bool va = a.valid.test(k), vb = b.valid.test(k);
    if (va && vb) m.positions.col(j) = 0.5 * (a.positions.col(j) + b.positions.col(j));
    else if (va) m.positions.col(j) = a.positions.col(j);
    else if (vb) m.positions.col(j) = b.positions.col(j);
    if (va || vb) m.valid.set(k);
  }
  return m;
}

class GroupActSystem {
 public:
  using Core = cinematographer::GroupCinematographer<double, 4>;
  explicit GroupActSystem(const Core::Params& p = {}, const Core::RefinerParams& refiner = {}) : core_(p, refiner) {}
  const planning::DynamicLimits<double>& limits() const noexcept { return core_.params().loop.planning.limits; }
  void reset(const DroneState&, double gimbal_pitch) { core_.reset(gimbal_pitch); }

  /// The subject alone (no partner given): a group of one.
  SystemCommand<Segment> step(double t, const SkeletonFrame<double>& measured, const DroneState& now) {
    in_.count = 1;
    in_.measured[0] = measured;
    return run(t, now);
  }
  SystemCommand<Segment> step_pair(double t, const SkeletonFrame<double>& subject, const SkeletonFrame<double>& partner,
                                   const DroneState& now) {
    in_.count = 2;
    in_.measured[0] = subject;
    in_.measured[1] = partner;
    return run(t, now);
  }
  /// A group's frame made by the caller (TrackedGroupActSystem: indices from the tracker).
  SystemCommand<Segment> step_input(double t, const Core::Input& in, const DroneState& now) {
    in_ = in;
    return run(t, now);
  }
  const Core& core() const noexcept { return core_; }
  const Core::Output& last_output() const noexcept { return out_; }

 private:
  SystemCommand<Segment> run(double t, const DroneState& now) {
    core_.update(t, in_, now, out_);
    const auto& o = out_.loop;
    SystemCommand<Segment> c;
    c.gimbal_pitch = o.gimbal_pitch;
    c.gimbal_yaw = o.gimbal_yaw;
    c.retries = o.retries;
    using S = cinematographer::CinematographerStatus;
    const bool stretched = o.has_segment() && o.status != S::escape && o.plan_status == planning::PlanStatus::ok_after_stretch;
    if (o.status == S::escape) c.status = status_code(o.status, o.escape_status);
    else if (o.status == S::held_view || o.status == S::view_skipped) c.status = status_code(o.status, o.view_status);
    else if (o.status == S::plan_rejected || o.status == S::retreat || o.status == S::fallback)
      c.status = status_code(o.status, o.plan_status);
    else c.status = status_code(o.status);
    c.status.stretched = stretched;
    if (o.has_segment()) c.target = o.target;
    else if (o.replan_tried || o.status == S::view_skipped) c.target = o.viewpoint.position;
    if (o.has_segment()) c.plan = &o.segment;
    return c;
  }
  Core core_;
  Core::Input in_;
  Core::Output out_;
};

/// GroupActSystem with identity from the tracker (see the file comment).
class TrackedGroupActSystem {
 public:
  using Core = GroupActSystem::Core;
  using Identity = cinematographer::TrackedGroupInput<double, Core::kMaxSubjects>;
  TrackedGroupActSystem(const Core::Params& p, const Core::RefinerParams& refiner, std::uint64_t shuffle_seed,
                        const refinement::SubjectTrackerParams& tracker = {})
      : base_(p, refiner), identity_(tracker), seed_(shuffle_seed), rng_(shuffle_seed) {}
  const planning::DynamicLimits<double>& limits() const noexcept { return base_.limits(); }
  void reset(const DroneState& s, double gimbal_pitch) {
    base_.reset(s, gimbal_pitch);
    identity_.reset();
    rng_.seed(seed_);
    subject_first_ = -1;
    record_ = IdentityRecord{};
  }
  /// The subject alone: one detection, through the tracker all the same.
  SystemCommand<Segment> step(double t, const SkeletonFrame<double>& measured, const DroneState& now) {
    det_.clear();
    det_.push(measured);
    identity_.update(t, det_, now.position, now.yaw);
    record_.subject_id = identity_.id_of_detection(0);
    record_.partner_id = -1;
    return finish(t, now);
  }
  SystemCommand<Segment> step_pair(double t, const SkeletonFrame<double>& subject, const SkeletonFrame<double>& partner,
                                   const DroneState& now) {
    const bool swap = (rng_() >> 63) != 0;  // the order perception would give: none in particular
    det_.clear();
    det_.push(swap ? partner : subject);
    det_.push(swap ? subject : partner);
    identity_.update(t, det_, now.position, now.yaw);
    record_.subject_id = identity_.id_of_detection(swap ? 1 : 0);
    record_.partner_id = identity_.id_of_detection(swap ? 0 : 1);
    return finish(t, now);
  }
  IdentityRecord identity() const noexcept { return record_; }
  const Identity& tracked() const noexcept { return identity_; }
  const GroupActSystem& group() const noexcept { return base_; }

 private:
  SystemCommand<Segment> finish(double t, const DroneState& now) {
    if (subject_first_ < 0) subject_first_ = record_.subject_id;
    record_.target_is_subject = identity_.id_at(0) >= 0 && identity_.id_at(0) == subject_first_;
    return base_.step_input(t, identity_.input(), now);
  }
  GroupActSystem base_;
  Identity identity_;
  Identity::Detections det_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  int subject_first_ = -1;
  IdentityRecord record_;
};

/// Active Track on the pair's centroid.
class PairActiveTrackSystem {
 public:
  explicit PairActiveTrackSystem(const cinematographer::ActiveTrackParams<double>& p = {}) : base_(p) {}
  const planning::DynamicLimits<double>& limits() const noexcept { return base_.limits(); }
  /// The first poses of both (the offset it keeps is from the pair's centroid).
  void set_first_poses(const SkeletonFrame<double>& a, const SkeletonFrame<double>& b) { base_.set_first_pose(pair_skeleton(a, b)); }
  void reset(const DroneState& s, double gimbal_pitch) { base_.reset(s, gimbal_pitch); }
  SystemCommand<Segment> step(double t, const SkeletonFrame<double>& measured, const DroneState& now) {
    return base_.step(t, measured, now);
  }
  SystemCommand<Segment> step_pair(double t, const SkeletonFrame<double>& a, const SkeletonFrame<double>& b, const DroneState& now) {
    pair_ = pair_skeleton(a, b);
    return base_.step(t, pair_, now);
  }

 private:
  ActiveTrackSystem base_;
  SkeletonFrame<double> pair_;
};

}  // namespace act::sim
