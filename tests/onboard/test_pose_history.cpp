// PoseHistory (act/onboard/pose_history.hpp): exact on linear motion, slerp on a constant-rate
// yaw, every status, the two streams interpolated separately at the query time, the clock
// map applied, no allocation per push or query, and one producer with three readers hammering
// it concurrently: every answer a reader gets is a consistent pose (never a torn mix of two
// writes), the producer never waits.
#include <act/core/frames.hpp>
#include <act/onboard/pose_history.hpp>
#include <act/perception/stereo_recording.hpp>  // pose_at: the recorded log's interpolation (Eigen only)

#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "check.hpp"

using namespace act::onboard;
using V3 = Eigen::Vector3d;
using Q = Eigen::Quaterniond;
using S = PoseQueryStatus;

namespace {

// A yaw about W's z (B level): the rotation B -> W at ENU yaw psi.
Q yaw_q(double psi) { return Q(Eigen::AngleAxisd(psi, V3::UnitZ())); }
double yaw_of(const Q& q) {
  const V3 f = q * V3::UnitX();
  return std::atan2(f.y(), f.x());
}

ClockMap offset_map(double offset) {
  ClockMap m;
  m.offset = offset;
  m.valid = true;
  return m;
}

}  // namespace

int main() {
  const V3 p0(1.0, -2.0, 3.0), vel(0.7, -0.3, 0.2);
  const double yaw_rate = 0.9;  // rad/s
  const double theta = 100.0;   // our time = autopilot time + 100 s

  // ---- live and replayed: the recorded pose log's pose_at and the live history interpolate
  // with the same code (act/core/pose_interpolation.hpp), so a replay puts a frame where the
  // live run put it: the same samples (on one clock), the same pose, bit for bit, between
  // samples; a curved path and a tumbling attitude so that the interpolation is not trivial.
  {
    PoseHistory h;
    h.set_clock(offset_map(0.0));
    std::vector<act::perception::PoseSample> log;
    for (int k = 0; k < 60; ++k) {
      const double a = 5.0 + 0.02 * k + 1e-4 * (k % 3);  // uneven spacing
      const V3 p(std::sin(a), std::cos(2 * a), 0.3 * a);
      const Q q = (Q(Eigen::AngleAxisd(0.9 * a, V3(0.2, 0.3, 1.0).normalized())) * yaw_q(0.1 * a)).normalized();
      ACT_CHECK(h.push_position(a, p, V3::Zero()) == PosePushStatus::stored);
      ACT_CHECK(h.push_attitude(a, q, V3::Zero()) == PosePushStatus::stored);
      act::perception::PoseSample s;
      s.time_s = a, s.p_W = p, s.q_WB = q.normalized();  // what push_attitude keeps
      log.push_back(s);
    }
    int same = 0, queries = 0;
    for (double t = 5.001; t < 6.17; t += 0.0037) {
      const PoseQuery live = h.query(t);
      act::perception::PoseSample replay;
      const bool got = act::perception::pose_at(log, t, replay);
      if (live.status != S::ok) continue;
      ++queries;
      ACT_CHECK(got);
      same += got && live.position == replay.p_W && live.attitude.coeffs() == replay.q_WB.coeffs();
    }
    std::printf("live history vs recorded log: %d of %d poses bit for bit equal\n", same, queries);
    ACT_CHECK(queries > 250 && same == queries);
  }

  // ---- linear motion, constant-rate yaw, separate streams: position at 50 Hz from a = 10 s,
  // attitude at 40 Hz offset by 7 ms (their own stamps).
  {
    PoseHistory h;
    ACT_CHECK(h.query(110.0).status == S::no_clock);
    h.set_clock(offset_map(theta));
    ACT_CHECK(h.query(110.0).status == S::empty);
    for (int k = 0; k < 100; ++k) {
      const double a = 10.0 + 0.02 * k;
      ACT_CHECK(h.push_position(a, p0 + vel * a, vel) == PosePushStatus::stored);
    }
    ACT_CHECK(h.query(110.5).attitude_status == S::empty && h.query(110.5).status == S::empty);
    for (int k = 0; k < 80; ++k) {
      const double a = 10.007 + 0.025 * k;
      ACT_CHECK(h.push_attitude(a, yaw_q(yaw_rate * a), V3(0, 0, yaw_rate)) == PosePushStatus::stored);
    }
    double worst_p = 0, worst_yaw = 0;
    for (double a = 10.01; a < 11.97; a += 0.0037) {
      const PoseQuery q = h.query(a + theta);
      ACT_CHECK(q.status == S::ok);
      ACT_CHECK_NEAR(q.autopilot_time, a, 1e-12);
      worst_p = std::max(worst_p, (q.position - (p0 + vel * a)).norm());
      ACT_CHECK((q.velocity - vel).norm() < 1e-12);
      worst_yaw = std::max(worst_yaw, std::abs(act::frames::wrap_angle(yaw_of(q.attitude) - yaw_rate * a)));
      ACT_CHECK_NEAR(q.body_rates.z(), yaw_rate, 1e-12);
    }
    std::printf("linear motion: worst position error %.2e m, worst yaw error %.2e rad\n", worst_p, worst_yaw);
    ACT_CHECK(worst_p < 1e-9);
    ACT_CHECK(worst_yaw < 1e-9);  // slerp is constant-rate: exact on a constant-rate yaw
    // before the oldest sample of either stream
    ACT_CHECK(h.query(theta + 9.99).status == S::before_history);
    ACT_CHECK(h.query(theta + 10.003).position_status == S::ok);
    ACT_CHECK(h.query(theta + 10.003).attitude_status == S::before_history);
    // after the newest: extrapolated with the last velocity / rate up to 50 ms, then stale
    const double a_last = 10.0 + 0.02 * 99, a_att_last = 10.007 + 0.025 * 79;
    const PoseQuery e = h.query(theta + a_last + 0.03);
    ACT_CHECK(e.position_status == S::extrapolated && e.attitude_status == S::extrapolated && e.valid());
    ACT_CHECK((e.position - (p0 + vel * (a_last + 0.03))).norm() < 1e-9);
    ACT_CHECK_NEAR(act::frames::wrap_angle(yaw_of(e.attitude) - yaw_rate * (a_last + 0.03)), 0.0, 1e-9);
    const PoseQuery st = h.query(theta + a_att_last + 0.051);
    ACT_CHECK(st.attitude_status == S::stale && st.status == S::stale && !st.valid());
    // a clock map with drift is applied as ClockMap::to_autopilot
    ClockMap drift = offset_map(theta);
    drift.drift = 1e-4;
    drift.a_ref = 10.0;
    h.set_clock(drift);
    const PoseQuery qd = h.query(drift.to_local(11.0));
    ACT_CHECK_NEAR(qd.autopilot_time, 11.0, 1e-9);
    ACT_CHECK((qd.position - (p0 + vel * 11.0)).norm() < 1e-9);
  }

  // ---- gap: a stream that missed 150 ms is not bridged; pushes out of order or NaN dropped;
  // the ring keeps the newest `capacity` samples; clear() (a reboot) empties it.
  {
    PoseHistoryParams p;
    p.capacity = 16;
    PoseHistory h(p);
    h.set_clock(offset_map(0));
    for (int k = 0; k < 5; ++k) h.push_position(1.0 + 0.02 * k, V3::Zero(), V3::Zero());
    h.push_position(1.08 + 0.15, V3::Zero(), V3::Zero());
    for (int k = 0; k < 5; ++k) h.push_attitude(1.0 + 0.05 * k, Q::Identity(), V3::Zero());
    ACT_CHECK(h.query(1.15).position_status == S::gap);
    ACT_CHECK(h.query(1.15).status == S::gap);
    ACT_CHECK(h.query(1.05).status == S::ok);
    ACT_CHECK(h.push_position(1.0, V3::Zero(), V3::Zero()) == PosePushStatus::out_of_order);
    ACT_CHECK(h.push_position(1.23, V3::Zero(), V3::Zero()) == PosePushStatus::out_of_order);  // duplicate stamp
    ACT_CHECK(h.push_position(2.0, V3(NAN, 0, 0), V3::Zero()) == PosePushStatus::not_finite);
    ACT_CHECK(h.push_attitude(2.0, Q(0, 0, 0, 0), V3::Zero()) == PosePushStatus::not_finite);
    for (int k = 0; k < 40; ++k) h.push_position(2.0 + 0.02 * k, V3::Zero(), V3::Zero());
    ACT_CHECK(h.position_samples() == 16);
    ACT_CHECK(h.query(2.0 + 0.02 * 23).position_status == S::before_history);  // overwritten
    ACT_CHECK(h.query(2.0 + 0.02 * 24).position_status == S::ok);
    h.clear();
    ACT_CHECK(h.position_samples() == 0 && h.query(2.5).status == S::empty);
    bool threw = false;
    try {
      PoseHistoryParams bad;
      bad.max_gap_s = -1;
      PoseHistory x(bad);
    } catch (const act::InvalidParameter& e) {
      threw = std::string(e.what()).find("max_gap_s") != std::string::npos;
    }
    ACT_CHECK(threw);
    ACT_CHECK(to_string(S::before_history) == "before_history" && to_string(S::contended) == "contended");
  }

  // ---- no allocation per push or query.
  {
    PoseHistory h;
    h.set_clock(offset_map(0));
    const long before = act::test::allocations();
    double sum = 0;
    for (int k = 0; k < 1000; ++k) {
      h.push_position(0.01 * k, V3(k, 0, 0), V3(100, 0, 0));
      h.push_attitude(0.01 * k + 0.003, yaw_q(0.01 * k), V3::Zero());
      sum += h.query(0.01 * k - 0.2).position.x();
    }
    const long during = act::test::allocations() - before;
    ACT_CHECK(during == 0);
    ACT_CHECK(sum > 0);
  }

  // ---- one producer, three readers, concurrently: the producer pushes linear motion at full
  // speed (capacity 64, so slots are overwritten under the readers); every answer with a pose
  // must be the analytic truth at its autopilot time (a torn read would mix two samples'
  // fields, or an overwritten slot with a live one, and miss it by far more than 1e-6).
  {
    PoseHistoryParams p;
    p.capacity = 64;
    p.max_gap_s = 1.0;
    PoseHistory h(p);
    h.set_clock(offset_map(theta));
    std::atomic<bool> stop{false};
    std::atomic<double> newest{0.0};
    std::atomic<long> answers{0}, posed{0}, wrong{0}, contended{0};
    std::vector<std::thread> readers;
    for (int r = 0; r < 3; ++r)
      readers.emplace_back([&, r] {
        std::uint64_t x = 88172645463325252ull + r;
        while (!stop.load(std::memory_order_relaxed)) {
          x ^= x << 13, x ^= x >> 7, x ^= x << 17;
          const double a = newest.load(std::memory_order_relaxed) - 0.08 * static_cast<double>(x % 1000) / 1000.0;
          const PoseQuery q = h.query(a + theta);
          answers.fetch_add(1, std::memory_order_relaxed);
          if (q.status == S::contended) contended.fetch_add(1, std::memory_order_relaxed);
          if (!q.valid()) continue;
          posed.fetch_add(1, std::memory_order_relaxed);
          const double aq = q.autopilot_time;
          const bool ok = (q.position - (p0 + vel * aq)).norm() < 1e-6 && (q.velocity - vel).norm() < 1e-9 &&
                          std::abs(act::frames::wrap_angle(yaw_of(q.attitude) - yaw_rate * aq)) < 1e-6;
          if (!ok) wrong.fetch_add(1, std::memory_order_relaxed);
        }
      });
    long pushed = 0;
    for (int k = 0; k < 400000; ++k) {
      const double a = 0.001 * k;
      h.push_position(a, p0 + vel * a, vel);
      h.push_attitude(a + 0.0004, yaw_q(yaw_rate * (a + 0.0004)), V3(0, 0, yaw_rate));
      newest.store(a, std::memory_order_relaxed);
      ++pushed;
    }
    stop.store(true);
    for (auto& t : readers) t.join();
    std::printf("stress: %ld pushes, %ld queries, %ld with a pose, %ld contended, %ld wrong\n", pushed, answers.load(),
                posed.load(), contended.load(), wrong.load());
    ACT_CHECK(wrong.load() == 0);
    ACT_CHECK(posed.load() > 0);
    ACT_CHECK(pushed == 400000);
  }
  return act::test::finish();
}
