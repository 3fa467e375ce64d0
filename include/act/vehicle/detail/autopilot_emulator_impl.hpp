// act/vehicle/detail/autopilot_emulator_impl.hpp: the message handlers and telemetry of
// AutopilotEmulator (autopilot_emulator.hpp; included from there). What each PX4 /
// ArduPilot rule is and where it comes from: docs/vehicle_sim.md.
#pragma once

namespace act::vehicle {

namespace detail {
// MAV_SYS_STATUS_SENSOR bits the emulated vehicle reports.
inline constexpr std::uint32_t sensor_gyro = 1, sensor_accel = 2, sensor_mag = 4, sensor_baro = 8, sensor_gps = 32,
                               sensor_motors = 1u << 15, sensor_rc = 1u << 16, sensor_ahrs = 1u << 21,
                               sensor_battery = 1u << 25, sensor_prearm = 1u << 28;
inline constexpr double earth_radius_m = 6378137.0;
inline constexpr double deg = 3.14159265358979323846 / 180.0;
inline constexpr std::uint16_t mav_cmd_get_home_position = 410;
inline constexpr int px4_force_disarm = 21196;
inline constexpr int ardupilot_force_arm = 2989;
}  // namespace detail

inline void AutopilotEmulator::handle(std::uint8_t src_sys, std::uint8_t src_comp,
                                      const mavlink::CommandLong& c) noexcept {
  using mavlink::MavCmd;
  using mavlink::MavResult;
  const bool for_us = c.target_system == p_.sysid && (c.target_component == p_.compid || c.target_component == 0);
  if (!for_us) {
    // PX4's mavlink_receiver answers a command for another target with FAILED; ArduPilot's
    // router does not hand it to the vehicle at all.
    if (is_px4()) ack(c.command, MavResult::failed, src_sys, src_comp);
    return;
  }
  ++counters_.commands;
  MavResult r = MavResult::unsupported;
  switch (c.command) {
    case mavlink::raw(MavCmd::component_arm_disarm): r = arm_disarm(c); break;
    case mavlink::raw(MavCmd::do_set_mode):
      r = is_px4() ? do_set_mode_px4(c) : do_set_mode_ardupilot(c);
      break;
    case mavlink::raw(MavCmd::nav_takeoff): r = takeoff(c); break;
    case mavlink::raw(MavCmd::nav_land): {
      bool changed = false;
      r = request_mode(is_px4() ? FlightMode::px4_auto_land : FlightMode::copter_land, changed);
      break;
    }
    case mavlink::raw(MavCmd::nav_return_to_launch): {
      bool changed = false;
      r = request_mode(is_px4() ? FlightMode::px4_auto_rtl : FlightMode::copter_rtl, changed);
      break;
    }
    case mavlink::raw(MavCmd::set_message_interval): {
      const auto id = static_cast<std::uint32_t>(std::lround(c.param1));
      r = streams_.set_interval(id, c.param2, time()) == IntervalResult::accepted ? MavResult::accepted
                                                                                  : MavResult::failed;
      break;
    }
    case mavlink::raw(MavCmd::request_message):
      r = request_message(static_cast<std::uint32_t>(std::lround(c.param1)));
      break;
    case detail::mav_cmd_get_home_position: r = request_message(mavlink::HomePosition::msg_id); break;
    case mavlink::raw(MavCmd::do_gimbal_manager_configure):
    case mavlink::raw(MavCmd::do_gimbal_manager_pitchyaw):
    case mavlink::raw(MavCmd::do_mount_control):
    case mavlink::raw(MavCmd::do_mount_configure): r = gimbal_command(c, src_sys, src_comp); break;
    default: r = MavResult::unsupported; break;
  }
  if (r == MavResult::unsupported) ++counters_.commands_unsupported;
  ack(c.command, r, src_sys, src_comp);
}

inline mavlink::MavResult AutopilotEmulator::arm_disarm(const mavlink::CommandLong& c) noexcept {
  using mavlink::MavResult;
  const long action = std::lround(c.param1);
  const long p2 = std::lround(c.param2);
  if (action != 0 && action != 1) {
    text(mavlink::MavSeverity::critical, "Unsupported ARM_DISARM param");
    return is_px4() ? MavResult::unsupported : MavResult::denied;
  }
  if (action == 1) {
    if (armed_) return MavResult::accepted;  // already armed: PX4 TRANSITION_NOT_CHANGED
    // PX4 runs the checks for any external command, forced or not (Commander::arm(...,
    // cmd.from_external || !forced)); ArduPilot skips them with param2 = 2989.
    const bool checks = is_px4() || p2 != detail::ardupilot_force_arm;
    if (checks) {
      if (const char* why = arming_refusal()) {
        text(mavlink::MavSeverity::critical, why);
        text(mavlink::MavSeverity::critical, is_px4() ? "Arming denied: Resolve system health failures first"
                                                      : "Arm: checks failed");
        log(EventKind::arming_denied);
        return refused();
      }
    }
    arm();
    return MavResult::accepted;
  }
  if (!armed_) return MavResult::accepted;
  const bool forced = p2 == detail::px4_force_disarm;
  const bool on_ground = mc_.state().landed || mc_.state().ground_contact;
  if (!forced && !on_ground) {
    text(mavlink::MavSeverity::critical, "Disarming denied: not landed");
    log(EventKind::disarming_denied);
    return refused();
  }
  disarm();
  text(mavlink::MavSeverity::info, forced && !on_ground ? "Disarmed by external command (forced, in air)"
                                                        : "Disarmed by external command");
  return MavResult::accepted;
}

inline mavlink::MavResult AutopilotEmulator::do_set_mode_px4(const mavlink::CommandLong& c) noexcept {
  namespace f = mavlink::mav_mode_flag;
  const auto base = static_cast<std::uint8_t>(c.param1);
  const auto main = static_cast<std::uint8_t>(c.param2);
  const auto sub = static_cast<std::uint8_t>(c.param3);
  // Commander::handle_command(DO_SET_MODE): the custom mode when flagged, else the base mode.
  enum class Want { none, posctl, takeoff, loiter, rtl, land, offboard, mission, not_emulated, bad_auto };
  Want want = Want::none;
  if (base & f::custom_mode_enabled) {
    switch (main) {
      case 3: want = Want::posctl; break;  // POSCTL (and POSCTL_SLOW)
      case 4:
        switch (sub) {
          case 0: want = Want::mission; break;  // no sub mode: AUTO.MISSION
          case 2: want = Want::takeoff; break;
          case 3: want = Want::loiter; break;
          case 4: want = Want::mission; break;
          case 5: want = Want::rtl; break;
          case 6: want = Want::land; break;
          case 1: case 8: case 9: want = Want::not_emulated; break;  // READY, FOLLOW_TARGET, PRECLAND
          default: want = sub >= 10 && sub <= 17 ? Want::not_emulated : Want::bad_auto; break;  // EXTERNAL1..8
        }
        break;
      case 6: want = Want::offboard; break;
      case 1: case 2: case 5: case 7: case 8: want = Want::not_emulated; break;  // MANUAL ALTCTL ACRO STAB RATTITUDE
      default: want = Want::none; break;  // PX4: no nav state, TRANSITION_NOT_CHANGED -> ACCEPTED
    }
  } else if (base & f::auto_enabled) {
    want = Want::mission;
  } else if (base & f::manual_input_enabled) {
    want = (base & f::guided_enabled) ? Want::posctl : Want::not_emulated;
  }
  bool changed = false;
  switch (want) {
    case Want::none: return mavlink::MavResult::accepted;
    case Want::posctl: return request_mode(FlightMode::px4_posctl, changed);
    case Want::takeoff:
      takeoff_alt_ = p_.takeoff_alt_m;
      return request_mode(FlightMode::px4_auto_takeoff, changed);
    case Want::loiter: return request_mode(FlightMode::px4_auto_loiter, changed);
    case Want::rtl: return request_mode(FlightMode::px4_auto_rtl, changed);
    case Want::land: return request_mode(FlightMode::px4_auto_land, changed);
    case Want::offboard: return request_mode(FlightMode::px4_offboard, changed);
    case Want::mission:
      text(mavlink::MavSeverity::critical, "Switching to Mission is currently not available");
      return refused();  // no mission uploaded: canRun fails
    case Want::bad_auto:
      text(mavlink::MavSeverity::critical, "Unsupported auto mode");
      return refused();
    case Want::not_emulated:
      text(mavlink::MavSeverity::critical, "Mode not emulated by act_vehicle_sim");
      return refused();
  }
  return refused();
}

inline mavlink::MavResult AutopilotEmulator::do_set_mode_ardupilot(const mavlink::CommandLong& c) noexcept {
  const auto base = static_cast<std::uint32_t>(c.param1);
  // GCS_MAVLINK::_set_mode_common: only custom modes; set_mode() failing is FAILED.
  if (!(base & mavlink::mav_mode_flag::custom_mode_enabled)) return mavlink::MavResult::denied;
  FlightMode m{};
  if (!copter_mode_from_number(static_cast<std::uint32_t>(c.param2), m)) {
    text(mavlink::MavSeverity::warning, "Mode change failed: unknown or not emulated");
    return mavlink::MavResult::failed;
  }
  bool changed = false;
  return request_mode(m, changed);
}

inline mavlink::MavResult AutopilotEmulator::takeoff(const mavlink::CommandLong& c) noexcept {
  bool changed = false;
  if (is_px4()) {
    // navigator Takeoff: param7 is AMSL; below home + MIS_TAKEOFF_ALT it is raised to that.
    double rel = p_.takeoff_alt_m;
    if (std::isfinite(c.param7) && home_valid_) {
      rel = double(c.param7) - (p_.home_alt_m - home_.z());
      if (rel < p_.takeoff_alt_m) {
        if (rel < p_.takeoff_alt_m - 0.1) {
          char buf[50];
          std::snprintf(buf, sizeof buf, "Using minimum takeoff altitude: %.2f m", p_.takeoff_alt_m);
          text(mavlink::MavSeverity::critical, buf);
        }
        rel = p_.takeoff_alt_m;
      }
    }
    const double prev = takeoff_alt_;
    takeoff_alt_ = rel;
    const mavlink::MavResult r = request_mode(FlightMode::px4_auto_takeoff, changed);
    if (r != mavlink::MavResult::accepted) takeoff_alt_ = prev;
    return r;
  }
  // ArduCopter: GUIDED only here (Mode::do_user_takeoff), armed and landed; param7 relative.
  if (mode_ != FlightMode::copter_guided || !armed_ || !mc_.state().landed || !std::isfinite(c.param7) ||
      c.param7 <= 0) {
    text(mavlink::MavSeverity::warning, "Takeoff failed: need GUIDED, armed, landed, alt > 0");
    return mavlink::MavResult::failed;
  }
  takeoff_alt_ = c.param7;
  guided_takeoff_ = true;
  takeoff_xy_ = mc_.state().position;
  takeoff_carrot_z_ = mc_.state().position.z();
  takeoff_target_z_ = std::min(home_.z() - takeoff_alt_, takeoff_carrot_z_);
  takeoff_yaw_ = mc_.state().yaw;
  tracked_valid_ = false;
  return mavlink::MavResult::accepted;
}

inline mavlink::MavResult AutopilotEmulator::request_message(std::uint32_t msg_id) noexcept {
  // mavlink_receiver handle_request_message_command: the message now, then ACCEPTED; DENIED
  // when it cannot be sent.
  return send_once(msg_id) ? mavlink::MavResult::accepted : mavlink::MavResult::denied;
}

inline bool AutopilotEmulator::send_once(std::uint32_t msg_id) noexcept {
  if (msg_id == mavlink::HomePosition::msg_id && !home_valid_) return false;
  if ((msg_id == mavlink::GpsGlobalOrigin::msg_id || msg_id == mavlink::LocalPositionNed::msg_id) &&
      !position_valid())
    return false;
  Stream s{};
  if (!streams_.find(msg_id, s)) return false;
  emit(s);
  return true;
}

inline void AutopilotEmulator::handle(std::uint8_t src_sys, std::uint8_t, const mavlink::SetPositionTargetLocalNed& m) noexcept {
  namespace tm = mavlink::position_target_typemask;
  (void)src_sys;
  const bool for_us = m.target_system == p_.sysid && (m.target_component == p_.compid || m.target_component == 0);
  if (!for_us || m.coordinate_frame != mavlink::raw(mavlink::MavFrame::local_ned)) {
    ++counters_.setpoints_rejected;
    return;
  }
  // Per axis: a set "ignore" bit (or a NaN value) leaves the axis unset, as PX4's
  // trajectory_setpoint.
  Setpoint<double> sp;
  const float pv[3] = {m.x, m.y, m.z}, vv[3] = {m.vx, m.vy, m.vz}, av[3] = {m.afx, m.afy, m.afz};
  const std::uint16_t pb[3] = {tm::x_ignore, tm::y_ignore, tm::z_ignore};
  const std::uint16_t vb[3] = {tm::vx_ignore, tm::vy_ignore, tm::vz_ignore};
  const std::uint16_t ab[3] = {tm::ax_ignore, tm::ay_ignore, tm::az_ignore};
  bool any = false, any_pos = false;
  for (int i = 0; i < 3; ++i) {
    if (!(m.type_mask & pb[i]) && std::isfinite(pv[i])) { sp.position[i] = pv[i]; any = any_pos = true; }
    if (!(m.type_mask & vb[i]) && std::isfinite(vv[i])) { sp.velocity[i] = vv[i]; any = true; }
    if (!(m.type_mask & ab[i]) && std::isfinite(av[i])) { sp.acceleration[i] = av[i]; any = true; }
  }
  if (!(m.type_mask & tm::yaw_ignore) && std::isfinite(m.yaw)) sp.yaw = m.yaw;
  if (!(m.type_mask & tm::yaw_rate_ignore) && std::isfinite(m.yaw_rate)) sp.yaw_rate = m.yaw_rate;
  if (!any) {
    ++counters_.setpoints_rejected;
    return;
  }
  if (!std::isfinite(sp.yaw) && !std::isfinite(sp.yaw_rate)) sp.yaw = mc_.state().yaw;  // hold the heading
  const double t = time();
  ++counters_.setpoints_received;
  if (!std::isnan(takeover_t_)) {
    ++counters_.setpoints_after_takeover;
    last_sp_after_takeover_t_ = t;
  }
  last_rx_sp_ = sp;
  last_rx_is_velocity_ = !any_pos;
  // Proof of life: PX4 counts every set-point, in any mode (offboard_control_mode);
  // ArduPilot keeps only its age.
  sp_stream_.on_setpoint(t);
  const bool follow = mode_ == FlightMode::px4_offboard ||
                      (mode_ == FlightMode::copter_guided && landed_state() == mavlink::MavLandedState::in_air);
  if (follow) {
    ++counters_.setpoints_tracked;
    tracked_ = sp;
    tracked_valid_ = true;
    tracked_is_velocity_ = !any_pos;
    guided_stopped_ = false;
  } else {
    ++counters_.setpoints_ignored;
  }
}

// ---- gimbal -----------------------------------------------------------------------------

inline void AutopilotEmulator::apply_gimbal(std::uint32_t flags, double pitch, double yaw, double pitch_rate,
                                            double yaw_rate) noexcept {
  namespace gf = mavlink::gimbal_manager_flags;
  GimbalTarget t = gimbal_.target();
  if (flags & gf::retract) return;  // PX4: not implemented
  if (flags & gf::neutral) {
    t = GimbalTarget{};
    gimbal_.set_target(t);
    gm_flags_ = gf::neutral;
    return;
  }
  const bool earth = (flags & gf::yaw_in_earth_frame) || (flags & gf::yaw_lock);
  if (std::isfinite(pitch)) {
    t.pitch = pitch;
  } else if (std::isfinite(pitch_rate)) {
    t.pitch = GimbalTarget::nan;
    t.pitch_rate = pitch_rate;
  }
  if (std::isfinite(yaw)) {
    t.yaw = yaw;
    t.yaw_frame = earth ? GimbalYawFrame::earth : GimbalYawFrame::vehicle;
  } else if (std::isfinite(yaw_rate)) {
    t.yaw = GimbalTarget::nan;
    t.yaw_rate = yaw_rate;
  }
  gimbal_.set_target(t);
  gm_flags_ = earth ? gf::yaw_in_earth_frame | gf::yaw_lock : gf::yaw_in_vehicle_frame;
  ++counters_.gimbal_setpoints;
}

inline mavlink::MavResult AutopilotEmulator::gimbal_command(const mavlink::CommandLong& c, std::uint8_t sys,
                                                            std::uint8_t comp) noexcept {
  using mavlink::MavCmd;
  using mavlink::MavResult;
  if (p_.gimbal == GimbalProtocol::none) return MavResult::unsupported;
  if (c.command == mavlink::raw(MavCmd::do_mount_control)) {
    // vmount (legacy gimbal v1): param1 pitch, param3 yaw (deg, body frame), param7 mode.
    const long mode = std::lround(c.param7);
    if (mode == 0 || mode == 1) {  // RETRACT / NEUTRAL
      gimbal_.set_target(GimbalTarget{});
    } else if (mode == 2) {  // MAVLINK_TARGETING
      GimbalTarget t;
      t.pitch = double(c.param1) * detail::deg;
      double yaw = double(c.param3) * detail::deg;
      if (yaw > frames::pi<double>()) yaw -= 2 * frames::pi<double>();
      t.yaw = yaw;
      t.yaw_frame = GimbalYawFrame::vehicle;
      gimbal_.set_target(t);
      ++counters_.gimbal_setpoints;
    }
    return MavResult::accepted;
  }
  if (c.command == mavlink::raw(MavCmd::do_mount_configure)) return MavResult::accepted;
  if (p_.gimbal != GimbalProtocol::manager) return MavResult::unsupported;
  if (c.command == mavlink::raw(MavCmd::do_gimbal_manager_configure)) {
    // vmount InputMavlinkGimbalV2: 0..255 set, -1 unchanged, -2 the autopilot itself, -3 release.
    auto pick = [&](long v, std::uint8_t cur, std::uint8_t self, std::uint8_t src) -> std::uint8_t {
      if (v >= 0 && v <= 255) return static_cast<std::uint8_t>(v);
      if (v == -2) return self;
      if (v == -3) return cur == src ? std::uint8_t(0) : cur;
      return cur;
    };
    const std::uint8_t ns = pick(std::lround(c.param1), gm_primary_sys_, p_.sysid, sys);
    const std::uint8_t nc = pick(std::lround(c.param2), gm_primary_comp_, p_.compid, comp);
    gm_secondary_sys_ = pick(std::lround(c.param3), gm_secondary_sys_, p_.sysid, sys);
    gm_secondary_comp_ = pick(std::lround(c.param4), gm_secondary_comp_, p_.compid, comp);
    if (ns != gm_primary_sys_ || nc != gm_primary_comp_) {
      gm_primary_sys_ = ns;
      gm_primary_comp_ = nc;
      log(EventKind::gimbal_control);
    }
    return MavResult::accepted;
  }
  // DO_GIMBAL_MANAGER_PITCHYAW: param1 pitch, param2 yaw (deg), param3/4 rates (deg/s), param5 flags.
  if (!from_gimbal_primary(sys, comp)) {
    ++counters_.gimbal_setpoints_ignored;
    return MavResult::denied;
  }
  apply_gimbal(static_cast<std::uint32_t>(c.param5), double(c.param1) * detail::deg, double(c.param2) * detail::deg,
               double(c.param3) * detail::deg, double(c.param4) * detail::deg);
  return MavResult::accepted;
}

inline void AutopilotEmulator::handle(std::uint8_t src_sys, std::uint8_t src_comp,
                                      const mavlink::GimbalManagerSetAttitude& m) noexcept {
  if (!from_gimbal_primary(src_sys, src_comp) || m.target_system != p_.sysid) {
    ++counters_.gimbal_setpoints_ignored;
    return;
  }
  double pitch = nan(), yaw = nan();
  const double w = m.q[0], x = m.q[1], y = m.q[2], z = m.q[3];
  if (std::isfinite(w) && std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) {
    pitch = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
    yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  }
  apply_gimbal(m.flags, pitch, yaw, m.angular_velocity_y, m.angular_velocity_z);
}

inline void AutopilotEmulator::handle(std::uint8_t src_sys, std::uint8_t src_comp,
                                      const mavlink::GimbalManagerSetPitchyaw& m) noexcept {
  if (!from_gimbal_primary(src_sys, src_comp) || m.target_system != p_.sysid) {
    ++counters_.gimbal_setpoints_ignored;
    return;
  }
  apply_gimbal(m.flags, m.pitch, m.yaw, m.pitch_rate, m.yaw_rate);
}

// ---- telemetry --------------------------------------------------------------------------

inline void AutopilotEmulator::emit(Stream s) noexcept {
  namespace m = mavlink;
  const auto& st = mc_.state();
  const std::uint32_t tb = time_boot_ms();
  const auto t_us = static_cast<std::uint64_t>(double(k_) * mc_.dt() * 1e6 + 0.5);
  auto to_global = [&](const Vec3& ned, std::int32_t& lat, std::int32_t& lon, std::int32_t& alt_mm) {
    const double lat0 = p_.home_lat_deg * detail::deg;
    lat = static_cast<std::int32_t>(std::lround((p_.home_lat_deg + ned.x() / detail::earth_radius_m / detail::deg) * 1e7));
    lon = static_cast<std::int32_t>(
        std::lround((p_.home_lon_deg + ned.y() / (detail::earth_radius_m * std::cos(lat0)) / detail::deg) * 1e7));
    alt_mm = static_cast<std::int32_t>(std::lround((p_.home_alt_m - ned.z()) * 1000.0));
  };
  switch (s) {
    case Stream::heartbeat: {
      m::Heartbeat h;
      h.type = m::raw(m::MavType::quadrotor);
      h.autopilot = m::raw(is_px4() ? m::MavAutopilot::px4 : m::MavAutopilot::ardupilotmega);
      h.base_mode = base_mode(mode_, armed_);
      h.custom_mode = custom_mode(mode_);
      h.system_status = m::raw(armed_ ? m::MavState::active : m::MavState::standby);
      outbox_.push(h);
      if (!std::isnan(takeover_t_) && std::isnan(takeover_reported_t_)) takeover_reported_t_ = time();
      break;
    }
    case Stream::sys_status: {
      m::SysStatus ss;
      const std::uint32_t present = detail::sensor_gyro | detail::sensor_accel | detail::sensor_mag |
                                    detail::sensor_baro | detail::sensor_gps | detail::sensor_motors |
                                    detail::sensor_rc | detail::sensor_ahrs | detail::sensor_battery |
                                    detail::sensor_prearm;
      std::uint32_t health = present;
      if (!position_valid()) health &= ~(detail::sensor_gps | detail::sensor_ahrs);
      if (arming_refusal() != nullptr && !armed_) health &= ~detail::sensor_prearm;
      ss.onboard_control_sensors_present = present;
      ss.onboard_control_sensors_enabled = present;
      ss.onboard_control_sensors_health = health;
      ss.load = 250;
      ss.voltage_battery = static_cast<std::uint16_t>(std::lround(battery_.voltage_v() * 1000.0));
      ss.current_battery = static_cast<std::int16_t>(std::lround(battery_.current_a() * 100.0));
      ss.battery_remaining = static_cast<std::int8_t>(std::lround(battery_.remaining() * 100.0));
      outbox_.push(ss);
      break;
    }
    case Stream::extended_sys_state: {
      m::ExtendedSysState e;
      e.vtol_state = m::raw(m::MavVtolState::undefined);
      e.landed_state = m::raw(landed_state());
      outbox_.push(e);
      break;
    }
    case Stream::home_position: {
      if (!home_valid_) break;
      m::HomePosition h;
      to_global(home_, h.latitude, h.longitude, h.altitude);
      h.x = float(home_.x());
      h.y = float(home_.y());
      h.z = float(home_.z());
      h.q = {float(std::cos(home_yaw_ / 2)), 0.f, 0.f, float(std::sin(home_yaw_ / 2))};
      h.time_usec = t_us;
      outbox_.push(h);
      break;
    }
    case Stream::gps_global_origin: {
      if (!position_valid()) break;
      m::GpsGlobalOrigin g;
      to_global(Vec3::Zero(), g.latitude, g.longitude, g.altitude);
      g.time_usec = t_us;
      outbox_.push(g);
      break;
    }
    case Stream::local_position_ned: {
      if (!position_valid()) break;  // PX4 sends it only with a valid estimate
      m::LocalPositionNed l;
      l.time_boot_ms = tb;
      l.x = float(st.position.x());
      l.y = float(st.position.y());
      l.z = float(st.position.z());
      l.vx = float(st.velocity.x());
      l.vy = float(st.velocity.y());
      l.vz = float(st.velocity.z());
      outbox_.push(l);
      break;
    }
    case Stream::attitude: {
      m::Attitude a;
      a.time_boot_ms = tb;
      a.roll = float(st.roll);
      a.pitch = float(st.pitch);
      a.yaw = float(st.yaw);
      a.rollspeed = float(st.body_rates.x());
      a.pitchspeed = float(st.body_rates.y());
      a.yawspeed = float(st.body_rates.z());
      outbox_.push(a);
      break;
    }
    case Stream::attitude_quaternion: {
      const Eigen::Quaterniond q = st.attitude();
      m::AttitudeQuaternion a;
      a.time_boot_ms = tb;
      a.q1 = float(q.w());
      a.q2 = float(q.x());
      a.q3 = float(q.y());
      a.q4 = float(q.z());
      a.rollspeed = float(st.body_rates.x());
      a.pitchspeed = float(st.body_rates.y());
      a.yawspeed = float(st.body_rates.z());
      outbox_.push(a);
      break;
    }
    case Stream::position_target_local_ned: {
      namespace tm = m::position_target_typemask;
      const auto& sp = active_sp_;
      m::PositionTargetLocalNed p;
      p.time_boot_ms = tb;
      p.coordinate_frame = m::raw(m::MavFrame::local_ned);
      const std::uint16_t pb[3] = {tm::x_ignore, tm::y_ignore, tm::z_ignore};
      const std::uint16_t vb[3] = {tm::vx_ignore, tm::vy_ignore, tm::vz_ignore};
      const std::uint16_t ab[3] = {tm::ax_ignore, tm::ay_ignore, tm::az_ignore};
      float* pf[3] = {&p.x, &p.y, &p.z};
      float* vf[3] = {&p.vx, &p.vy, &p.vz};
      float* af[3] = {&p.afx, &p.afy, &p.afz};
      for (int i = 0; i < 3; ++i) {
        if (std::isfinite(sp.position[i])) *pf[i] = float(sp.position[i]); else p.type_mask |= pb[i];
        if (std::isfinite(sp.velocity[i])) *vf[i] = float(sp.velocity[i]); else p.type_mask |= vb[i];
        if (std::isfinite(sp.acceleration[i])) *af[i] = float(sp.acceleration[i]); else p.type_mask |= ab[i];
      }
      if (std::isfinite(sp.yaw)) p.yaw = float(sp.yaw); else p.type_mask |= tm::yaw_ignore;
      if (std::isfinite(sp.yaw_rate)) p.yaw_rate = float(sp.yaw_rate); else p.type_mask |= tm::yaw_rate_ignore;
      outbox_.push(p);
      break;
    }
    case Stream::gimbal_manager_status: {
      m::GimbalManagerStatus g;
      g.time_boot_ms = tb;
      g.flags = gm_flags_;
      g.gimbal_device_id = 1;  // a non-MAVLink gimbal driven by the autopilot
      g.primary_control_sysid = gm_primary_sys_;
      g.primary_control_compid = gm_primary_comp_;
      g.secondary_control_sysid = gm_secondary_sys_;
      g.secondary_control_compid = gm_secondary_comp_;
      outbox_.push(g);
      break;
    }
    case Stream::gimbal_device_attitude_status: {
      // q: roll 0, horizon-relative pitch, yaw relative to the vehicle (YAW_IN_VEHICLE_FRAME);
      // delta_yaw: the vehicle's heading, which turns it into the earth frame.
      const double hp = gimbal_.pitch() / 2, hy = gimbal_.yaw_relative() / 2;
      m::GimbalDeviceAttitudeStatus g;
      g.time_boot_ms = tb;
      g.q = {float(std::cos(hp) * std::cos(hy)), float(-std::sin(hp) * std::sin(hy)),
             float(std::sin(hp) * std::cos(hy)), float(std::cos(hp) * std::sin(hy))};
      g.angular_velocity_x = 0;
      g.angular_velocity_y = float(gimbal_.pitch_rate());
      g.angular_velocity_z = float(gimbal_.yaw_rate() + st.yaw_rate);
      g.flags = m::gimbal_device_flags::yaw_in_vehicle_frame;
      if (gimbal_.target().yaw_frame == GimbalYawFrame::earth) g.flags |= m::gimbal_device_flags::yaw_lock;
      g.failure_flags = (gimbal_.at_pitch_limit() ? m::gimbal_device_error_flags::at_pitch_limit : 0u) |
                        (gimbal_.at_yaw_limit() ? m::gimbal_device_error_flags::at_yaw_limit : 0u);
      g.delta_yaw = float(st.yaw);
      g.delta_yaw_velocity = float(st.yaw_rate);
      g.gimbal_device_id = 1;
      outbox_.push(g);
      break;
    }
  }
}

}  // namespace act::vehicle
