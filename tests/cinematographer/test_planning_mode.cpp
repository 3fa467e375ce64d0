// The reachable planning mode (act/cinematographer/planning_mode.hpp): its rules on their own
// (the step never turns more than its angle, the carrot never reaches further than its
// distance or the braking distance, the hysteresis needs gate_release to end a hold), its
// parameters checked at construction, the paper mode untouched (the default, and bit for bit
// the same flight when named), and on CMU clips (ACT_MOCAP_DIR) every invariant of the
// flown path (2 m sphere, speed and acceleration limits, continuity up to jerk and yaw jerk),
// the gate's holds switching less often than the paper's, and no allocation per frame.
#include <act/cinematographer/cinematographer.hpp>
#include <act/mocap/load.hpp>
#include <act/mocap/resample.hpp>
#include <act/sim/systems.hpp>
#include <act/viewpoint/metrics.hpp>

#include "alloc_counter.hpp"
#include "check.hpp"

#include <cmath>
#include <cstdio>
#include <type_traits>

namespace cin = act::cinematographer;
namespace sim = act::sim;
using Eigen::Vector3d;

namespace {
bool axis_of(const act::SkeletonFrame<double>& f, Eigen::Vector3d& a) {
  const auto d = act::viewpoint::compute_view_descriptor(f);
  if (!d.ok()) return false;
  a = d.best_view_axis();
  return true;
}

cin::CinematographerParams<double> reachable() {
  cin::CinematographerParams<double> p;
  p.planning_mode = cin::PlanningMode::reachable;
  return p;
}

void check_invariants(const sim::ClipResult& R) {
  const auto& S = R.summary;
  std::printf("%-8s %-10s within30 %5.1f%%  min distance %.3f m  max v %.3f  max a %.3f  rms jerk %.2f  continuity %.1e %.1e "
              "%.1e %.1e yaw jerk %.1e\n",
              S.clip.c_str(), S.system.c_str(), 100 * S.angles.fraction_within_30(), S.min_distance_m, S.max_speed,
              S.max_acceleration, S.rms_jerk, S.max_continuity_error_position, S.max_continuity_error_velocity,
              S.max_continuity_error_acceleration, S.max_continuity_error_jerk, S.max_continuity_error_yaw_jerk);
  ACT_CHECK(S.min_distance_m >= 2.0);
  ACT_CHECK(S.speed_violations == 0);
  ACT_CHECK(S.acceleration_violations == 0);
  ACT_CHECK(S.max_speed <= 1.5 * (1 + 1e-9));
  ACT_CHECK(S.max_acceleration <= 2.5 * (1 + 1e-9));
  ACT_CHECK(S.max_continuity_error_position <= 1e-9);
  ACT_CHECK(S.max_continuity_error_velocity <= 1e-9);
  ACT_CHECK(S.max_continuity_error_acceleration <= 1e-9);
  ACT_CHECK(S.max_continuity_error_jerk <= 1e-9);
  ACT_CHECK(S.max_continuity_error_yaw_jerk <= 1e-9);
  ACT_CHECK(S.replans > 0);
}

/// Frames where the view switched between held (gated) and fresh.
long hold_switches(const sim::ClipResult& R) {
  long n = 0;
  bool prev = false;
  for (const auto& f : R.frames) {
    const bool held = act::sim::to_string(f.status).rfind("held_view", 0) == 0;
    n += held != prev ? 1 : 0;
    prev = held;
  }
  return n;
}
}  // namespace

int main() {
  // ---- the rules on their own.
  {
    cin::ReachableParams<double> rp;
    act::viewpoint::ViewpointParams<double> vpp;
    // Step: from the +x direction toward +y (90 deg away), at most step_angle (30 deg).
    rp.step_angle = act::deg(30.0);
    const Vector3d centre(0, 0, 1.5);
    const Vector3d d = cin::ReachableView<double>::retreat_direction(Vector3d(4, 0, 0), Vector3d(0, 1, 0), centre, 4, vpp,
                                                                      rp, true);
    ACT_CHECK_NEAR(std::acos(d.dot(Vector3d::UnitX())), act::deg(30.0), 1e-9);
    ACT_CHECK(d.y() > 0);
    // Not out of reach (the sphere rejected the view): the paper's retreat bearing, its elevation
    // turned toward the (horizontal) view's by at most elevation_step (12 deg): 26.6 -> 14.6 deg.
    const Vector3d r = cin::ReachableView<double>::retreat_direction(Vector3d(4, 0, 2), Vector3d(0, 1, 0), centre, 4, vpp,
                                                                      rp, false);
    ACT_CHECK_NEAR(r.y(), 0.0, 1e-12);
    ACT_CHECK_NEAR(std::asin(r.z()), std::atan2(2.0, 4.0) - act::deg(12.0), 1e-9);
    rp.elevation_step = act::deg(180.0);  // all the way: the view's elevation
    ACT_CHECK_NEAR(cin::ReachableView<double>::retreat_direction(Vector3d(4, 0, 2), Vector3d(0, 1, 0), centre, 4, vpp, rp, false).z(),
                   0.0, 1e-12);
    // Carrot: at most carrot_distance ahead at rest, the braking distance v^2 / a at speed.
    act::planning::DroneState<double> s;
    rp.carrot_distance = 2;
    Vector3d c = cin::ReachableView<double>::carrot(Vector3d(10, 0, 0), s, 2.5, rp);
    ACT_CHECK_NEAR(c.x(), 2.0, 1e-12);
    s.velocity = Vector3d(0, 1.5, 0);
    c = cin::ReachableView<double>::carrot(Vector3d(10, 0, 0), s, 2.5, rp);
    ACT_CHECK_NEAR(c.norm(), std::max(2.0, 1.5 * 1.5 / 2.5), 1e-12);
    ACT_CHECK((cin::ReachableView<double>::carrot(Vector3d(1, 0, 0), s, 2.5, rp) - Vector3d(1, 0, 0)).norm() == 0);
    // Arrival lead: the extrapolation beyond the frame the view predicts, capped by the horizon.
    rp.arrival_horizon = 0.3;
    ACT_CHECK_NEAR(cin::ReachableView<double>::lead(Vector3d(1, 0, 0), 2.0, 0.04, rp).x(), 0.3, 1e-12);
    ACT_CHECK_NEAR(cin::ReachableView<double>::lead(Vector3d(1, 0, 0), 0.1, 0.04, rp).x(), 0.06, 1e-12);
  }

  // ---- parameters: checked at construction, naming the field; the paper stays the default.
  {
    ACT_CHECK(cin::CinematographerParams<double>{}.planning_mode == cin::PlanningMode::paper);
    ACT_CHECK(cin::to_string(cin::PlanningMode::reachable) == "reachable");
    auto p = reachable();
    p.reachable.gate_release = 1.2;  // below the Eq. 6 threshold 1.5: no hysteresis
    ACT_CHECK_THROWS(cin::Cinematographer<double>{p}, act::InvalidParameter, "reachable.gate_release");
    p = reachable();
    p.reachable.carrot_distance = 0;
    ACT_CHECK_THROWS(cin::Cinematographer<double>{p}, act::InvalidParameter, "reachable.carrot_distance");
    p = reachable();
    p.reachable.arrival_horizon = std::nan("");
    ACT_CHECK_THROWS(cin::Cinematographer<double>{p}, act::InvalidParameter, "reachable.arrival_horizon");
    p = reachable();
    p.reachable.step_angle = -1;
    ACT_CHECK_THROWS(cin::Cinematographer<double>{p}, act::InvalidParameter, "reachable.step_angle");
    p = reachable();
    p.reachable.elevation_step = 0;
    ACT_CHECK_THROWS(cin::Cinematographer<double>{p}, act::InvalidParameter, "reachable.elevation_step");
  }

  static_assert(noexcept(std::declval<cin::Cinematographer<double>&>().update(
                    0.0, std::declval<const act::SkeletonFrame<double>&>(), std::declval<const act::planning::DroneState<double>&>(),
                    std::declval<cin::CinematographerOutput<double>&>())),
                "the per-frame call is noexcept");

  const auto dir = act::test::data_dir("ACT_MOCAP_DIR");
  sim::SimParams sp;
  sp.best_view_axis = &axis_of;
  sp.substeps = 20;
  sim::PerfectPerception perfect;

  // ---- naming the paper mode flies exactly the default flight.
  {
    const sim::ClipReplay clip(act::mocap::resample(act::mocap::load_clip(dir / "35_01.amc"), 25.0));
    sim::ActSystem<> def;
    auto pp = cin::CinematographerParams<double>{};
    pp.planning_mode = cin::PlanningMode::paper;
    pp.reachable.carrot = false;  // the reachable mode's switches do nothing in the paper mode
    sim::ActSystem<> named(pp);
    const auto A = sim::simulate<sim::Segment>(clip, def, perfect, sp, "35_01", "act");
    const auto B = sim::simulate<sim::Segment>(clip, named, perfect, sp, "35_01", "act paper");
    bool same = A.path.size() == B.path.size();
    for (std::size_t i = 0; same && i < A.path.size(); ++i) same = A.path[i].position == B.path[i].position;
    ACT_CHECK(same);
  }

  // ---- the invariants on CMU clips: walks at the drone, a stylised walk, a dance, a runner,
  //      the martial-arts walk.
  for (const char* name : {"35_01.amc", "120_11.amc", "60_01.amc", "35_17.amc", "135_06.amc"}) {
    const sim::ClipReplay clip(act::mocap::resample(act::mocap::load_clip(dir / name), 25.0));
    sim::ActSystem<> sys(reachable());
    check_invariants(sim::simulate<sim::Segment>(clip, sys, perfect, sp, name, "reachable"));
  }

  // ---- the gate's hysteresis: on a walk that the Eq. 6 gate holds on 45 % of its frames
  //      (35_01: the legs pass each other twice a stride), holds start and end less often.
  {
    const sim::ClipReplay clip(act::mocap::resample(act::mocap::load_clip(dir / "35_01.amc"), 25.0));
    sim::ActSystem<> paper;
    auto p = reachable();
    p.reachable = {};
    p.reachable.arrival = p.reachable.elevation = p.reachable.carrot = p.reachable.step = false;  // hysteresis alone
    sim::ActSystem<> hyst(p);
    const auto P = sim::simulate<sim::Segment>(clip, paper, perfect, sp, "35_01", "paper");
    const auto H = sim::simulate<sim::Segment>(clip, hyst, perfect, sp, "35_01", "hysteresis");
    std::printf("35_01 hold switches: paper %ld, hysteresis %ld\n", hold_switches(P), hold_switches(H));
    ACT_CHECK(hold_switches(H) < hold_switches(P));
  }

  // ---- no allocation per frame in the reachable mode, after construction.
  {
    const sim::ClipReplay clip(act::mocap::resample(act::mocap::load_clip(dir / "60_01.amc"), 25.0));
    cin::Cinematographer<double> c(reachable());
    act::planning::DroneState<double> drone;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    ACT_CHECK(act::centroid(clip.frame(0), centre));
    drone.position = centre + Vector3d(4, 0, 1.5);
    drone.yaw = 3.14159265358979323846;
    cin::CinematographerOutput<double> out;
    const long before = act::test::allocations();
    for (std::size_t k = 0; k < 200 && k < clip.size(); ++k) {
      c.update(clip.time(k), clip.frame(k), drone, out);
      if (out.has_segment()) drone = out.segment.state(1 / 25.0);
    }
    const long during = act::test::allocations() - before;
    ACT_CHECK(during == 0);
  }
  return act::test::finish();
}
