// The MAVLink boundary's conversions: W (ENU, origin at home) <-> the autopilot's local NED,
// yaw (ENU from east CCW <-> NED from north CW), the setpoint's fields and type mask, the
// telemetry into W, and the gimbal's three encodings. Every conversion is checked against a
// hand-computed case and by round trip.
#include <act/onboard/gimbal_command.hpp>
#include <act/onboard/local_frame.hpp>

#include "check.hpp"

#include <random>

using namespace act;
using V3 = Eigen::Vector3d;
namespace ob = act::onboard;
namespace mav = act::mavlink;

int main() {
  const double pi = frames::pi<double>();
  ob::LocalFrame f;
  f.home_ned = V3(10, -5, -0.5);  // home 10 m north, 5 m west of the EKF origin, 0.5 m above it

  // ---- positions: 1 m east and 2 m north of home, 3 m up, is NED (12, -4, -3.5).
  const V3 ned = f.to_ned(V3(1, 2, 3));
  ACT_CHECK_NEAR(ned.x(), 12, 1e-12);
  ACT_CHECK_NEAR(ned.y(), -4, 1e-12);
  ACT_CHECK_NEAR(ned.z(), -3.5, 1e-12);
  ACT_CHECK((f.to_world(ned) - V3(1, 2, 3)).norm() < 1e-12);
  ACT_CHECK((f.to_world(f.home_ned)).norm() == 0);  // home is W's origin, on the ground
  // ---- vectors: east velocity is NED +y; up is NED -z.
  ACT_CHECK((ob::LocalFrame::vector_to_ned(V3(1, 0, 0)) - V3(0, 1, 0)).norm() == 0);
  ACT_CHECK((ob::LocalFrame::vector_to_ned(V3(0, 0, 1)) - V3(0, 0, -1)).norm() == 0);
  // ---- yaw: ENU 0 (east) is NED pi/2; ENU pi/2 (north) is NED 0; ENU -pi/2 (south) is NED pi.
  ACT_CHECK_NEAR(ob::LocalFrame::yaw_to_ned(0), pi / 2, 1e-12);
  ACT_CHECK_NEAR(ob::LocalFrame::yaw_to_ned(pi / 2), 0, 1e-12);
  ACT_CHECK_NEAR(std::abs(ob::LocalFrame::yaw_to_ned(-pi / 2)), pi, 1e-12);
  ACT_CHECK_NEAR(ob::LocalFrame::yaw_to_ned(2 * pi + 0.1), pi / 2 - 0.1, 1e-12);  // unwrapped in, wrapped out

  // ---- random round trips.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-50, 50), a(-10, 10);
  double worst = 0;
  for (int i = 0; i < 10000; ++i) {
    const V3 p(u(rng), u(rng), u(rng));
    worst = std::max(worst, (f.to_world(f.to_ned(p)) - p).norm());
    const double y = a(rng);
    worst = std::max(worst, std::abs(frames::wrap_angle(ob::LocalFrame::yaw_to_world(ob::LocalFrame::yaw_to_ned(y)) - y)));
  }
  ACT_CHECK(worst < 1e-12);

  // ---- the setpoint: position, velocity, acceleration in NED, yaw in NED, yaw rate ignored.
  {
    planning::DroneState<double> r;
    r.position = V3(1, 2, 3);
    r.velocity = V3(0.5, -0.25, 0.1);
    r.acceleration = V3(-1, 0.5, 0.2);
    r.yaw = pi / 2 + 0.3;  // 0.3 rad left of north
    r.yaw_rate = 0.2;      // turning left (CCW seen from above)
    const mav::SetPositionTargetLocalNed s = ob::setpoint_from_reference(r, f, 1234, 1, 1);
    ACT_CHECK(s.time_boot_ms == 1234 && s.target_system == 1 && s.target_component == 1);
    ACT_CHECK(s.coordinate_frame == 1);  // MAV_FRAME_LOCAL_NED
    ACT_CHECK(s.type_mask == 0x0800);    // only the yaw rate ignored
    ACT_CHECK_NEAR(s.x, 12, 1e-6);
    ACT_CHECK_NEAR(s.y, -4, 1e-6);
    ACT_CHECK_NEAR(s.z, -3.5, 1e-6);
    ACT_CHECK_NEAR(s.vx, -0.25, 1e-7);
    ACT_CHECK_NEAR(s.vy, 0.5, 1e-7);
    ACT_CHECK_NEAR(s.vz, -0.1, 1e-7);
    ACT_CHECK_NEAR(s.afx, 0.5, 1e-7);
    ACT_CHECK_NEAR(s.afy, -1, 1e-7);
    ACT_CHECK_NEAR(s.afz, -0.2, 1e-7);
    ACT_CHECK_NEAR(s.yaw, -0.3, 1e-7);       // NED: 0.3 rad west of north
    ACT_CHECK_NEAR(s.yaw_rate, -0.2, 1e-7);  // NED yaw rate: clockwise positive
    const mav::SetPositionTargetLocalNed h = ob::hold_setpoint(V3(1, 2, 3), 0.0, f, 0, 1, 1);
    ACT_CHECK(h.vx == 0 && h.vy == 0 && h.vz == 0 && h.afx == 0 && h.afy == 0 && h.afz == 0);
    ACT_CHECK_NEAR(h.yaw, pi / 2, 1e-6);
    ACT_CHECK((ob::setpoint_position_world(s.x, s.y, s.z, f) - r.position).norm() < 1e-5);
  }

  // ---- telemetry: LOCAL_POSITION_NED and ATTITUDE into W.
  {
    ob::VehicleEstimate v;
    ACT_CHECK(!v.valid());
    mav::LocalPositionNed lp;
    lp.time_boot_ms = 777;
    lp.x = 12;
    lp.y = -4;
    lp.z = -3.5f;
    lp.vx = 1;  // north
    ob::apply(lp, f, 2.5, v);
    ACT_CHECK(v.valid() && v.position_time_boot_ms == 777 && v.position_received == 2.5);
    ACT_CHECK((v.position - V3(1, 2, 3)).norm() < 1e-5);
    ACT_CHECK((v.velocity - V3(0, 1, 0)).norm() < 1e-6);
    mav::LocalPositionNed bad = lp;
    bad.x = std::nanf("");
    ob::apply(bad, f, 3.0, v);  // an estimator without a fix: ignored
    ACT_CHECK(v.position_received == 2.5);
    mav::Attitude at;
    at.yaw = 0.0f;        // NED north
    at.yawspeed = 0.5f;   // clockwise
    ob::apply(at, 2.6, v);
    ACT_CHECK_NEAR(v.yaw, pi / 2, 1e-6);
    ACT_CHECK_NEAR(v.yaw_rate, -0.5, 1e-6);
  }

  // ---- gimbal: the quaternion points the camera's x axis along (pan, pitch).
  {
    double worst_dir = 0;
    for (int i = 0; i < 2000; ++i) {
      const double pitch = std::uniform_real_distribution<double>(-pi / 2 + 0.01, pi / 6)(rng);
      const double pan = std::uniform_real_distribution<double>(-pi, pi)(rng);
      const auto q = ob::gimbal_quaternion_ned(pitch, pan);
      const Eigen::Quaterniond Q(q[0], q[1], q[2], q[3]);
      const V3 fwd_ned = Q * V3::UnitX();
      const V3 want_enu = frames::direction_from_yaw_pitch(pan, pitch);
      worst_dir = std::max(worst_dir, (frames::ned_to_enu<double>(fwd_ned) - want_enu).norm());
      ACT_CHECK_NEAR(Q.norm(), 1.0, 1e-6);
    }
    ACT_CHECK(worst_dir < 1e-6);
    const auto a = ob::gimbal_set_attitude(-0.5, 0.0, 1, 1);
    ACT_CHECK(a.flags == (mav::gimbal_manager_flags::yaw_in_earth_frame | mav::gimbal_manager_flags::yaw_lock));
    ACT_CHECK(std::isnan(a.angular_velocity_x));
    const auto py = ob::gimbal_set_pitchyaw(-0.5, 0.0, 1, 1);  // looking east, down 0.5 rad
    ACT_CHECK_NEAR(py.pitch, -0.5, 1e-7);
    ACT_CHECK_NEAR(py.yaw, pi / 2, 1e-6);
    ACT_CHECK(std::isnan(py.pitch_rate));
    // Mount control: degrees, yaw clockwise from the nose. Vehicle faces north (ENU pi/2), the
    // camera east (ENU 0): 90 degrees to the right.
    const auto mc = ob::gimbal_mount_control(-0.5, 0.0, pi / 2, 1, 1);
    ACT_CHECK(mc.command == 205);
    ACT_CHECK_NEAR(mc.param1, -0.5 * 180 / pi, 1e-4);
    ACT_CHECK_NEAR(mc.param3, 90, 1e-4);
    ACT_CHECK(mc.param7 == 2.0f);
  }
  return act::test::finish();
}
