// act/cinematographer/tracked_group.hpp: from unlabelled skeletons to the GroupCinematographer's
// input (issue 14): perception finds people, not who is who; refinement::SubjectTracker gives
// each a stable id across frames, and this maps the ids to GroupInput's indices (the
// GroupCinematographer refines and plans per index).
//
// Rules (docs/cinematographer.md, "Identity from the tracker"):
//  * Index 0 is the filmed person in GroupMode::target: at the first update where the tracker
//    gives ids, the id whose torso centre's horizontal bearing from the drone is nearest the
//    drone's heading (the person the drone faces when filming starts: on the drone, point it
//    at the one to film; in act_sim the start faces the --clip subject). The other ids seen
//    then, and every id given later, take the next free index in the order of their ids.
//  * An id keeps its index while the tracker remembers it (seen, coasting or dormant); an id
//    the tracker forgot frees its index. The filmed person's index 0 is never given to another
//    id (a target lost for good answers no_subject, as with labelled input).
//  * A detection without an id (tentative, dropped) is not handed on: GroupInput's frame for
//    an index whose id is not seen this frame is empty (the GroupCinematographer predicts it).
// Per frame: noexcept, no allocation (the tracker's refiners are allocated at construction).
#pragma once

#include <act/cinematographer/group.hpp>
#include <act/core/frames.hpp>
#include <act/refinement/subject_tracker.hpp>

#include <array>
#include <cmath>

namespace act::cinematographer {

template <typename Scalar = double, int MaxSubjects = 4>
class TrackedGroupInput {
 public:
  using Tracker = refinement::SubjectTracker<Scalar, MaxSubjects>;
  using Detections = typename Tracker::Input;
  using Input = GroupInput<Scalar, MaxSubjects>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;

  explicit TrackedGroupInput(const refinement::SubjectTrackerParams& p = {}) : tracker_(p) { reset(); }

  void reset() noexcept {
    tracker_.reset();
    id_of_index_.fill(-1);
    index_of_detection_.fill(-1);
    id_of_detection_.fill(-1);
    started_ = false;
    in_ = Input{};
  }

  /// One capture instant: the detections at t and the drone's position and yaw (ENU, rad)
  /// for the start's rule. Returns the tracker's result; input() is then the group's frame.
  typename Tracker::Result update(Scalar t, const Detections& d, const Vec3& drone, Scalar drone_yaw) noexcept {
    const typename Tracker::Result r = tracker_.update(t, d);
    index_of_detection_.fill(-1);
    id_of_detection_.fill(-1);
    for (auto& f : in_.measured) f = SkeletonFrame<Scalar>{};
    // Forgotten ids free their index (index 0 stays the filmed person's once given).
    for (int i = 1; i < MaxSubjects; ++i)
      if (id_of_index_[static_cast<std::size_t>(i)] >= 0 && tracker_.find(id_of_index_[static_cast<std::size_t>(i)]) == nullptr)
        id_of_index_[static_cast<std::size_t>(i)] = -1;
    const auto& slots = tracker_.subjects();
    if (!started_) {  // the start's rule: the id nearest the heading takes index 0
      int best = -1;
      Scalar best_angle = Scalar(10);
      for (const auto& s : slots) {
        if (s.id < 0 || s.detection < 0) continue;
        Vec3 c;
        if (!centroid(s.measured, c)) continue;
        const Scalar bearing = std::atan2(c.y() - drone.y(), c.x() - drone.x());
        const Scalar a = std::abs(frames::wrap_angle(bearing - drone_yaw));
        if (a < best_angle) best_angle = a, best = s.id;
      }
      if (best >= 0) {
        id_of_index_[0] = best;
        started_ = true;
      }
    }
    if (started_) {  // every id seen now without an index takes the next free one, in id order
      for (;;) {
        int next = -1;
        for (const auto& s : slots)
          if (s.id >= 0 && s.detection >= 0 && index_of(s.id) < 0 && (next < 0 || s.id < next)) next = s.id;
        if (next < 0) break;
        int free = -1;
        for (int i = 1; i < MaxSubjects && free < 0; ++i)
          if (id_of_index_[static_cast<std::size_t>(i)] < 0) free = i;
        if (free < 0) break;  // more people than indices: the later ones are not filmed
        id_of_index_[static_cast<std::size_t>(free)] = next;
      }
    }
    in_.count = 0;
    for (const auto& s : slots) {
      if (s.id < 0 || s.detection < 0) continue;
      id_of_detection_[static_cast<std::size_t>(s.detection)] = s.id;
      const int i = index_of(s.id);
      if (i < 0) continue;
      index_of_detection_[static_cast<std::size_t>(s.detection)] = i;
      in_.measured[static_cast<std::size_t>(i)] = s.measured;
    }
    for (int i = 0; i < MaxSubjects; ++i)
      if (id_of_index_[static_cast<std::size_t>(i)] >= 0) in_.count = i + 1;
    return r;
  }

  const Input& input() const noexcept { return in_; }
  const Tracker& tracker() const noexcept { return tracker_; }
  /// The tracker's id of this update's detection d (-1: none), and its group index (-1: none).
  int id_of_detection(int d) const noexcept {
    return d >= 0 && d < MaxSubjects ? id_of_detection_[static_cast<std::size_t>(d)] : -1;
  }
  int index_of_detection(int d) const noexcept {
    return d >= 0 && d < MaxSubjects ? index_of_detection_[static_cast<std::size_t>(d)] : -1;
  }
  /// The id at group index i (-1: free); index 0 is the filmed person (-1 before the start).
  int id_at(int i) const noexcept { return i >= 0 && i < MaxSubjects ? id_of_index_[static_cast<std::size_t>(i)] : -1; }
  int index_of(int id) const noexcept {
    if (id < 0) return -1;
    for (int i = 0; i < MaxSubjects; ++i)
      if (id_of_index_[static_cast<std::size_t>(i)] == id) return i;
    return -1;
  }

 private:
  Tracker tracker_;
  std::array<int, MaxSubjects> id_of_index_{};
  std::array<int, MaxSubjects> index_of_detection_{}, id_of_detection_{};
  bool started_ = false;
  Input in_;
};

}  // namespace act::cinematographer
