// Several people with identity (issue 14): each camera frame, perception hands over the 3D
// skeletons of everyone it found, unlabelled (OpenPose's PAF association groups keypoints into
// people but does not say who is who from frame to frame); SubjectTracker gives each person a
// stable id, refines each with its own PolynomialRefiner, and predicts each for the planner.
//
// The stand-in for perception: two people walking towards each other and crossing (different
// builds), the second leaving the view for 2.5 s; the detections come in a shuffled order.
#include <act/refinement/subject_tracker.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace {

// A stick figure: 13 joints around a pelvis at (x, y), limbs scaled by `size`.
act::SkeletonFrame<double> person(double x, double y, double size, double t) {
  act::SkeletonFrame<double> f;
  const double swing = 0.25 * std::sin(6 * t);
  const double z_of[act::kJointCount] = {1.75, 1.62, 1.0, 1.45, 1.45, 1.2, 1.2, 0.95, 0.95, 0.55, 0.55, 0.1, 0.1};
  const double side[act::kJointCount] = {0, 0, 0, 0.19, -0.19, 0.22, -0.22, 0.24, -0.24, 0.1, -0.1, 0.1, -0.1};
  const double fwd[act::kJointCount] = {0, 0.1, 0, 0, 0, swing, -swing, 1.5 * swing, -1.5 * swing, -swing, swing, -swing, swing};
  for (int j = 0; j < act::kJointCount; ++j)
    f.set(static_cast<act::Joint>(j), {x + size * fwd[j], y + size * side[j], size * z_of[j]});
  return f;
}

}  // namespace

int main() {
  act::refinement::SubjectTracker<double, 4> tracker;  // up to 4 people; allocates here only
  act::refinement::SubjectTracker<double, 4>::Input detections;
  const double dt = 1.0 / 30;
  for (int k = 0; k <= 300; ++k) {
    const double t = k * dt;
    detections.clear();
    const auto a = person(-4 + 0.8 * t, 0.0, 1.0, t);   // walks east
    const auto b = person(4 - 0.8 * t, 0.3, 1.1, t);    // walks west, 10 % taller
    const bool b_in_view = t < 6 || t > 8.5;
    if (k % 2 == 0 && b_in_view) detections.push(b);    // the order says nothing
    detections.push(a);
    if (k % 2 == 1 && b_in_view) detections.push(b);

    const auto r = tracker.update(t, detections);
    if (!r.ok()) {
      std::printf("frame %d: %s\n", k, std::string(act::refinement::to_string(r.code)).c_str());
      continue;
    }
    if (k % 30 != 0 && r.new_subjects == 0 && r.re_entered == 0) continue;
    std::printf("t = %5.2f s, %d subject(s):", t, r.subject_count());
    for (const auto& s : tracker.subjects()) {
      if (!s.followed()) continue;
      act::SkeletonFrame<double> next;
      tracker.predict(s.id, t + dt, next);  // what the camera planner aims at, per subject
      std::printf("  id %d %s at x = %+.2f m", s.id, std::string(act::refinement::to_string(s.status)).c_str(),
                  next.position(act::Joint::hip).x());
    }
    std::printf("\n");
  }
  return 0;
}
