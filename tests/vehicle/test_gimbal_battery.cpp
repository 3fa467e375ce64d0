// tests/vehicle/test_gimbal_battery.cpp: the gimbal (slew rate, range, earth-frame yaw,
// the manager's primary-control rule, mount and none protocols), the battery drain model and
// that the emulator's per-step calls allocate nothing.
#include "alloc_counter.hpp"
#include "check.hpp"
#include "emulator_harness.hpp"

using namespace act::vehicle;
using namespace act::vehicle::testing;
using V = Eigen::Vector3d;
using R = m::MavResult;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;
int res(R r) { return int(m::raw(r)); }

void gimbal_model() {
  Gimbal g;
  GimbalTarget t;
  t.pitch = -60 * kDeg;
  g.set_target(t);
  // 90 deg/s: 60 deg takes 0.667 s.
  double reached = -1;
  for (int k = 1; k <= 1000; ++k) {
    g.step(0.002, 0);
    ACT_CHECK(std::abs(g.pitch_rate()) <= 90 * kDeg + 1e-9);
    if (reached < 0 && std::abs(g.pitch() + 60 * kDeg) < 1e-9) reached = k * 0.002;
  }
  ACT_CHECK_NEAR(reached, 2.0 / 3.0, 0.003);
  // Range: pitch clamped to [-90, +30].
  t.pitch = 80 * kDeg;
  g.set_target(t);
  for (int k = 0; k < 2000; ++k) g.step(0.002, 0);
  ACT_CHECK_NEAR(g.pitch(), 30 * kDeg, 1e-12);
  ACT_CHECK(g.at_pitch_limit());
  // Earth-frame yaw: the gimbal counter-rotates as the vehicle turns (within its slew rate).
  t.pitch = 0;
  t.yaw = 0.5;
  t.yaw_frame = GimbalYawFrame::earth;
  g.set_target(t);
  double vehicle_yaw = 0;
  for (int k = 0; k < 3000; ++k) {
    vehicle_yaw = act::frames::wrap_angle(vehicle_yaw + 0.5 * 0.002);  // 29 deg/s
    g.step(0.002, vehicle_yaw);
    if (k > 1000) ACT_CHECK_NEAR(act::frames::wrap_angle(g.yaw_earth() - 0.5), 0, 1e-9);
  }
  // Rate mode.
  GimbalTarget r;
  r.pitch = GimbalTarget::nan;
  r.pitch_rate = -10 * kDeg;
  g.reset();
  g.set_target(r);
  for (int k = 0; k < 500; ++k) g.step(0.002, 0);
  ACT_CHECK_NEAR(g.pitch(), -10 * kDeg, 1e-9);
}

void gimbal_manager() {
  Harness h;
  h.ap.reset_airborne(V(0, 0, -5), 0);
  // Nobody in control yet: set-points ignored, commands DENIED.
  m::GimbalManagerSetPitchyaw py;
  py.target_system = 1;
  py.pitch = float(-45 * kDeg);
  py.yaw = NAN;
  py.pitch_rate = NAN;
  py.yaw_rate = NAN;
  h.ap.handle(obc_sys, obc_comp, py);
  ACT_CHECK(h.ap.counters().gimbal_setpoints_ignored == 1);
  ACT_CHECK(h.command(m::MavCmd::do_gimbal_manager_pitchyaw, -30, 0, NAN, NAN, 0, 0, 0, obc_sys, obc_comp) == res(R::denied));
  // act_onboard takes primary control (param1/2 = its own ids).
  ACT_CHECK(h.command(m::MavCmd::do_gimbal_manager_configure, obc_sys, obc_comp, -1, -1, 0, 0, 0, obc_sys, obc_comp) ==
            res(R::accepted));
  h.run(0.5);
  m::GimbalManagerStatus gs;
  ACT_CHECK(h.last(gs));
  ACT_CHECK(gs.primary_control_sysid == obc_sys && gs.primary_control_compid == obc_comp);
  ACT_CHECK_NEAR(h.ap.streams().rate_hz(Stream::gimbal_manager_status), 5, 1e-12);
  ACT_CHECK_NEAR(h.ap.streams().rate_hz(Stream::gimbal_device_attitude_status), 10, 1e-12);
  // Now the primary's set-points move it at 90 deg/s; another component's do not.
  h.ap.handle(obc_sys, obc_comp, py);
  h.run(0.25);
  ACT_CHECK_NEAR(h.ap.gimbal().pitch(), -22.5 * kDeg, 0.2 * kDeg);
  h.run(0.5);
  ACT_CHECK_NEAR(h.ap.gimbal().pitch(), -45 * kDeg, 1e-6);
  py.pitch = 0;
  h.ap.handle(gcs_sys, gcs_comp, py);
  h.run(0.5);
  ACT_CHECK_NEAR(h.ap.gimbal().pitch(), -45 * kDeg, 1e-6);
  // GIMBAL_MANAGER_SET_ATTITUDE, earth-frame yaw (quaternion of pitch -20, yaw 30 deg).
  m::GimbalManagerSetAttitude sa;
  sa.target_system = 1;
  sa.flags = m::gimbal_manager_flags::yaw_in_earth_frame;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(30 * kDeg, V::UnitZ()) * Eigen::AngleAxisd(-20 * kDeg, V::UnitY());
  sa.q = {float(q.w()), float(q.x()), float(q.y()), float(q.z())};
  sa.angular_velocity_x = sa.angular_velocity_y = sa.angular_velocity_z = NAN;
  h.ap.handle(obc_sys, obc_comp, sa);
  h.run(1.5);
  ACT_CHECK_NEAR(h.ap.gimbal().pitch(), -20 * kDeg, 1e-4);
  ACT_CHECK_NEAR(h.ap.gimbal().yaw_earth(), 30 * kDeg, 1e-3);
  h.clear();
  h.run(0.2);
  m::GimbalDeviceAttitudeStatus ds;
  ACT_CHECK(h.last(ds));
  ACT_CHECK(ds.flags & m::gimbal_device_flags::yaw_in_vehicle_frame);
  const Eigen::Quaterniond dq(ds.q[0], ds.q[1], ds.q[2], ds.q[3]);
  const V fwd = dq * V::UnitX();
  ACT_CHECK_NEAR(std::atan2(fwd.y(), fwd.x()) + ds.delta_yaw, 30 * kDeg, 1e-3);
  ACT_CHECK_NEAR(std::asin(-fwd.z()), -20 * kDeg, 1e-3);  // NED: looking down is +z
  ACT_CHECK(h.count<m::GimbalDeviceAttitudeStatus>() == 2);
  // DO_GIMBAL_MANAGER_PITCHYAW from the primary: ACCEPTED.
  ACT_CHECK(h.command(m::MavCmd::do_gimbal_manager_pitchyaw, -90, 0, NAN, NAN, 0, 0, 0, obc_sys, obc_comp) ==
            res(R::accepted));
  h.run(1.5);
  ACT_CHECK_NEAR(h.ap.gimbal().pitch(), -90 * kDeg, 1e-9);
  // Release (-3) by the primary.
  ACT_CHECK(h.command(m::MavCmd::do_gimbal_manager_configure, -3, -3, -1, -1, 0, 0, 0, obc_sys, obc_comp) ==
            res(R::accepted));
  ACT_CHECK(h.ap.gimbal_primary_sysid() == 0);
}

void gimbal_mount_and_none() {
  AutopilotParams p;
  p.gimbal = GimbalProtocol::mount;
  Harness h(p);
  h.run(1);
  ACT_CHECK(h.count<m::GimbalManagerStatus>() == 0);
  ACT_CHECK(h.command(m::MavCmd::do_gimbal_manager_configure, obc_sys, obc_comp, -1, -1, 0, 0, 0, obc_sys, obc_comp) ==
            res(R::unsupported));
  ACT_CHECK(h.set_interval(m::GimbalManagerStatus::msg_id, 100000) == res(R::failed));
  // DO_MOUNT_CONTROL: param1 pitch, param3 yaw (deg), param7 = MAV_MOUNT_MODE_MAVLINK_TARGETING.
  ACT_CHECK(h.command(m::MavCmd::do_mount_control, -30, 0, 45, 0, 0, 0, 2) == res(R::accepted));
  h.run(1);
  ACT_CHECK_NEAR(h.ap.gimbal().pitch(), -30 * kDeg, 1e-9);
  ACT_CHECK_NEAR(h.ap.gimbal().yaw_relative(), 45 * kDeg, 1e-9);
  p.gimbal = GimbalProtocol::none;
  Harness n(p);
  n.run(1);
  ACT_CHECK(n.command(m::MavCmd::do_mount_control, -30, 0, 45, 0, 0, 0, 2) == res(R::unsupported));
  ACT_CHECK(n.count<m::GimbalDeviceAttitudeStatus>() == 0);
}

void battery() {
  // Model: hover drains drain_pct_per_min; disarmed only the idle current.
  Battery b;
  for (int k = 0; k < 60 * 500; ++k) b.step(0.002, true, 0.5, 0.5);
  ACT_CHECK_NEAR(b.remaining(), 0.96, 1e-6);
  ACT_CHECK_NEAR(b.current_a(), 12.0, 1e-9);  // 4 %/min of 5000 mAh
  ACT_CHECK_NEAR(b.voltage_v(), 4 * (3.5 + 0.7 * 0.96) - 12 * 0.02, 1e-9);
  // Through the emulator: 60 s hovering from 80 % at 10 %/min -> 70 %, reported by SYS_STATUS.
  AutopilotParams p;
  p.battery.start_remaining = 0.8;
  p.battery.drain_pct_per_min = 10;
  Harness h(p);
  h.ap.reset_airborne(V(0, 0, -5), 0);
  h.run(60);
  ACT_CHECK_NEAR(h.ap.battery().remaining(), 0.70, 0.002);
  m::SysStatus ss;
  ACT_CHECK(h.last(ss));
  ACT_CHECK(ss.battery_remaining == 70);
  ACT_CHECK(std::abs(ss.current_battery - 3000) < 50);  // 30 A
  ACT_CHECK(ss.voltage_battery > 15000 && ss.voltage_battery < 16000);
  const auto all = h.all<m::SysStatus>();
  for (std::size_t i = 1; i < all.size(); ++i) ACT_CHECK(all[i].second.battery_remaining <= all[i - 1].second.battery_remaining);
  ACT_CHECK(all.front().second.battery_remaining == 80);
  // Disarmed on the ground: idle current only.
  Harness g(p);
  g.run(60);
  ACT_CHECK_NEAR(g.ap.battery().remaining(), 0.8 - 0.5 * 60 / (5000 * 3.6), 1e-6);
}

void no_allocation() {
  Harness h;
  h.ap.reset_airborne(V(0, 0, -5), 0);
  h.set_interval(m::LocalPositionNed::msg_id, 20000);
  h.stream(50, 1.5, V(0, 0, -5));
  h.set_offboard();
  h.command(m::MavCmd::do_gimbal_manager_configure, obc_sys, obc_comp, -1, -1, 0, 0, 0, obc_sys, obc_comp);
  std::size_t drained = 0;
  m::SetPositionTargetLocalNed s;
  s.target_system = 1;
  s.coordinate_frame = 1;
  s.type_mask = m::position_target_typemask::acceleration_ignore;
  s.z = -5;
  m::CommandLong c;
  c.target_system = 1;
  c.command = m::raw(m::MavCmd::do_gimbal_manager_pitchyaw);
  c.param1 = -20;
  const long before = act::test::allocations();
  for (int k = 0; k < 2000; ++k) {
    if (k % 10 == 0) h.ap.handle(obc_sys, obc_comp, s);
    if (k % 100 == 0) h.ap.handle(obc_sys, obc_comp, c);
    h.ap.step();
    drained += h.ap.drain([](const OutMessage&) {});
  }
  const long after = act::test::allocations();
  ACT_CHECK(after == before);
  ACT_CHECK(drained > 100);
  ACT_CHECK(h.ap.outbox_dropped() == 0);
}

}  // namespace

int main() {
  gimbal_model();
  gimbal_manager();
  gimbal_mount_and_none();
  battery();
  no_allocation();
  return act::test::finish();
}
