// tests/vehicle/test_autopilot_ardupilot.cpp: the emulator's ArduCopter flavour: modes by
// number, refusals FAILED, NAV_TAKEOFF in GUIDED, position targets followed only once in the
// air, no 2 Hz rule and no offboard loss, GUID_TIMEOUT on velocity targets.
#include "check.hpp"
#include "emulator_harness.hpp"

using namespace act::vehicle;
using namespace act::vehicle::testing;
using V = Eigen::Vector3d;
using R = m::MavResult;

namespace {

int res(R r) { return int(m::raw(r)); }

AutopilotParams ardupilot() {
  AutopilotParams p;
  p.autopilot = AutopilotFlavour::ardupilot;
  return p;
}
int set_mode(Harness& h, std::uint32_t number) {
  return h.command(m::MavCmd::do_set_mode, m::mav_mode_flag::custom_mode_enabled, float(number));
}

void modes_and_refusals() {
  Harness h(ardupilot());
  h.run(0.5);
  m::Heartbeat hb = h.heartbeat();
  ACT_CHECK(hb.autopilot == m::raw(m::MavAutopilot::ardupilotmega));
  ACT_CHECK(hb.custom_mode == 0);  // STABILIZE on the ground
  // Position modes need a position: FAILED (ArduPilot's set_mode() failure).
  ACT_CHECK(set_mode(h, 4) == res(R::failed));
  h.run(1);
  ACT_CHECK(set_mode(h, 4) == res(R::accepted));
  ACT_CHECK(h.ap.mode() == FlightMode::copter_guided);
  h.run(1.01);
  hb = h.heartbeat();
  ACT_CHECK(hb.custom_mode == 4);
  ACT_CHECK(hb.base_mode & m::mav_mode_flag::guided_enabled);
  ACT_CHECK(set_mode(h, 3) == res(R::failed));   // AUTO: not emulated
  ACT_CHECK(set_mode(h, 99) == res(R::failed));  // no such mode
  ACT_CHECK(h.command(m::MavCmd::do_set_mode, 0, 4) == res(R::denied));  // no custom mode flag
  // Take-off refused when disarmed; arming refusals are FAILED.
  ACT_CHECK(h.command(m::MavCmd::nav_takeoff, 0, 0, 0, 0, 0, 0, 3) == res(R::failed));
  h.ap.set_preflight_failure(true);
  ACT_CHECK(h.arm() == res(R::failed));
  ACT_CHECK(h.command(m::MavCmd::component_arm_disarm, 1, 2989) == res(R::accepted));  // forced arm skips checks
  h.ap.set_preflight_failure(false);
  ACT_CHECK(h.ap.armed());
  // A command for another system is not answered at all.
  ACT_CHECK(h.command(m::MavCmd::nav_land, 0, 0, 0, 0, 0, 0, 0, gcs_sys, gcs_comp, 7, 1) == 255);
  ACT_CHECK(h.command_raw(31000) == res(R::unsupported));
}

void guided_flight() {
  Harness h(ardupilot());
  h.run(1.5);
  ACT_CHECK(set_mode(h, 4) == res(R::accepted));
  ACT_CHECK(h.arm() == res(R::accepted));
  // Targets before take-off are ignored (not in the air yet).
  h.setpoint(V(1, 0, -3));
  ACT_CHECK(h.ap.counters().setpoints_ignored == 1);
  // NAV_TAKEOFF 4 m (relative): landed_state TAKEOFF, then IN_AIR, still GUIDED.
  ACT_CHECK(h.command(m::MavCmd::nav_takeoff, 0, 0, 0, 0, 0, 0, 4) == res(R::accepted));
  h.run(1);
  ACT_CHECK(h.ap.landed_state() == m::MavLandedState::takeoff);
  h.setpoint(V(1, 0, -3));
  ACT_CHECK(h.ap.counters().setpoints_tracked == 0);
  h.run(4);
  ACT_CHECK(h.ap.landed_state() == m::MavLandedState::in_air);
  ACT_CHECK_NEAR(h.ap.vehicle_state().position.z(), -4, 0.2);
  ACT_CHECK(h.ap.mode() == FlightMode::copter_guided);
  // No proof-of-life rule: one target is followed at once.
  h.setpoint(V(2, 1, -4));
  ACT_CHECK(h.ap.counters().setpoints_tracked == 1);
  // And no offboard loss: silence for 10 s keeps GUIDED on the last position target.
  h.run(10);
  ACT_CHECK(h.ap.mode() == FlightMode::copter_guided);
  ACT_CHECK((h.ap.vehicle_state().position - V(2, 1, -4)).norm() < 0.1);
  ACT_CHECK(h.ap.counters().offboard_losses == 0);
  // A velocity target times out after GUID_TIMEOUT (3 s): the vehicle stops.
  namespace tm = m::position_target_typemask;
  m::SetPositionTargetLocalNed s;
  s.target_system = 1;
  s.coordinate_frame = 1;
  s.type_mask = tm::position_ignore | tm::acceleration_ignore | tm::yaw_rate_ignore;
  s.vx = 1;
  h.ap.handle(obc_sys, obc_comp, s);
  h.run(2.5);
  ACT_CHECK_NEAR(h.ap.vehicle_state().velocity.x(), 1, 0.1);
  h.run(6);
  ACT_CHECK(std::abs(h.ap.vehicle_state().velocity.x()) < 0.05);
  bool timeout = false;
  for (const auto& e : h.ap.events()) timeout = timeout || e.kind == EventKind::guided_timeout;
  ACT_CHECK(timeout);
  ACT_CHECK(h.ap.mode() == FlightMode::copter_guided);
  // Pilot takeover: LOITER; targets ignored.
  h.ap.pilot_takeover();
  ACT_CHECK(h.ap.mode() == FlightMode::copter_loiter);
  h.setpoint(V(5, 5, -5));
  ACT_CHECK(h.ap.counters().setpoints_after_takeover == 1);
  ACT_CHECK(!h.ap.offboard_active());
  // Disarm in the air: FAILED. LAND: lands and disarms on touchdown.
  ACT_CHECK(h.command(m::MavCmd::component_arm_disarm, 0) == res(R::failed));
  ACT_CHECK(h.command(m::MavCmd::nav_land) == res(R::accepted));
  ACT_CHECK(h.ap.mode() == FlightMode::copter_land);
  h.run(12);
  ACT_CHECK(h.ap.landed());
  ACT_CHECK(!h.ap.armed());
  h.run(1.01);
  ACT_CHECK(h.heartbeat().custom_mode == 9);
}

}  // namespace

int main() {
  modes_and_refusals();
  guided_flight();
  return act::test::finish();
}
