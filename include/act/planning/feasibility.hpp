// act/planning/feasibility.hpp: certified dynamic-feasibility checks of one segment.
//
// Sec. IV.B checks that the Euclidean speed and acceleration stay below vmax and amax on
// [0, T]. Sampling can miss a peak between samples; these checks cannot. In normalised
// time the constraints are polynomial inequalities on tau in [0, 1]:
//   speed      vmax^2 T^2 - |f'(tau)|^2   >= 0   (degree 12)
//   accel      amax^2 T^4 - |f''(tau)|^2  >= 0   (degree 10)
//   yaw rate   wmax T -+ f_yaw'(tau)      >= 0   (degree 6, both signs)
// formed exactly in the Bernstein basis (derivative and product formulas, no sampling)
// and decided by certify_nonnegative() (bernstein.hpp). A segment is reported feasible
// only with a proof; a violation comes with a witness time; an undecided case (a peak that
// touches the limit to within subdivision depth) is reported as a violation. The only
// permissive slack is kRelativeTolerance = 1e-10 of the squared limit (5e-11 relative on
// the speed itself, 7.5e-11 m/s at 1.5 m/s), which absorbs floating-point rounding and lets
// a start state exactly at a limit be planned from.
#pragma once

#include <act/planning/bernstein.hpp>
#include <act/planning/drone_state.hpp>
#include <act/planning/min_snap_segment.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

namespace act::planning {

/// Which constraint a segment breaks.
enum class Violation : unsigned char { none, speed, acceleration, yaw_rate, clearance };

constexpr std::string_view to_string(Violation v) noexcept {
  switch (v) {
    case Violation::none: return "none";
    case Violation::speed: return "speed";
    case Violation::acceleration: return "acceleration";
    case Violation::yaw_rate: return "yaw_rate";
    case Violation::clearance: return "clearance";
  }
  return "?";
}

/// Outcome of a certified check.
template <typename S>
struct CheckResult {
  Violation violation = Violation::none;
  bool undecided = false;  ///< true: no witness, the check could not prove the bound (treated as violated)
  S time = S(0);           ///< s, where the violation was found (witness or undecided spot)
  int subject = 0;         ///< clearance against a SubjectSet: the index of the subject whose sphere is entered
  bool ok() const noexcept { return violation == Violation::none; }
};

/// Slack of every certified check, relative to the squared (or, for yaw rate, plain) limit.
template <typename S>
constexpr S kRelativeTolerance = S(1e-10);

namespace detail {

template <typename S>
std::array<Bernstein<S, 7>, 4> axis_bernstein(const MinSnapSegment<S>& seg) noexcept {
  std::array<Bernstein<S, 7>, 4> b;
  for (int a = 0; a < 4; ++a) b[a] = to_bernstein<S, 7>(seg.axis(a));
  return b;
}

/// limit2 - sum_a (p_a)^2 in Bernstein form, and the certificate of its sign.
template <typename S, int N>
CheckResult<S> certify_norm_bound(const std::array<Bernstein<S, N>, 3>& p, S limit2, Violation kind, S T,
                                  int depth) noexcept {
  Bernstein<S, 2 * N> g;
  g.fill(limit2);
  for (int a = 0; a < 3; ++a) {
    const Bernstein<S, 2 * N> sq = bernstein_square<S, N>(p[a]);
    for (int i = 0; i <= 2 * N; ++i) g[i] -= sq[i];
  }
  CheckResult<S> r;
  S tau = S(0);
  const SignCertificate c = certify_nonnegative<S, 2 * N>(g, kRelativeTolerance<S> * limit2, tau, depth);
  if (c != SignCertificate::nonnegative) {
    r.violation = kind;
    r.undecided = c == SignCertificate::undecided;
    r.time = tau * T;
  }
  return r;
}

}  // namespace detail

/// Cheap exact witnesses first: |v|^2 and |a|^2 at a few instants (monomial Horner). A
/// sample above the limit is a proof of violation (the value is exact up to rounding); the
/// segments the paper policy stretches are mostly rejected here, before any Bernstein work.
template <typename S>
CheckResult<S> sampled_violation(const MinSnapSegment<S>& seg, const DynamicLimits<S>& lim) noexcept {
  constexpr int kSamples = 6;
  const S T = seg.duration();
  const S v2 = lim.max_speed * lim.max_speed * T * T * (S(1) + kRelativeTolerance<S>);
  const S a2 = lim.max_acceleration * lim.max_acceleration * T * T * T * T * (S(1) + kRelativeTolerance<S>);
  for (int k = 0; k < kSamples; ++k) {
    const S tau = (S(k) + S(0.5)) / S(kSamples);
    S sv = S(0), sa = S(0);
    for (int a = 0; a < 3; ++a) {
      const auto& c = seg.axis(a).c;
      S d1 = S(7) * c[7], d2 = S(42) * c[7];
      for (int j = 6; j >= 1; --j) d1 = d1 * tau + S(j) * c[j];
      for (int j = 6; j >= 2; --j) d2 = d2 * tau + S(j * (j - 1)) * c[j];
      sv += d1 * d1;
      sa += d2 * d2;
    }
    CheckResult<S> r;
    r.time = tau * T;
    if (sv > v2) { r.violation = Violation::speed; return r; }
    if (sa > a2) { r.violation = Violation::acceleration; return r; }
  }
  return {};
}

namespace detail {
/// A speed or acceleration witness of `seg` (x, y, z) on 17 samples (vectorised), the largest
/// of each refined by a parabola through its neighbours: a value above the limit (with the
/// certificates' slack) proves that check_dynamics rejects the segment, up to rounding. The
/// escape's candidates sit at the limits from rest, where the peaks (tau = 1/2 for the speed of
/// a rest-to-rest move) fall between check_dynamics' own six samples.
template <typename S>
bool dense_violation(const MinSnapSegment<S>& seg, const DynamicLimits<S>& lim) noexcept {
  constexpr int n = 16;
  const S T = seg.duration();
  const S v2 = lim.max_speed * lim.max_speed * T * T * (S(1) + kRelativeTolerance<S>);
  const S a2 = lim.max_acceleration * lim.max_acceleration * T * T * T * T * (S(1) + kRelativeTolerance<S>);
  std::array<std::array<S, 7>, 3> d1c;  // d/dtau and d2/dtau2 coefficients
  std::array<std::array<S, 6>, 3> d2c;
  for (int a = 0; a < 3; ++a) {
    const auto& c = seg.axis(a).c;
    for (int j = 1; j <= 7; ++j) d1c[a][j - 1] = S(j) * c[j];
    for (int j = 2; j <= 7; ++j) d2c[a][j - 2] = S(j * (j - 1)) * c[j];
  }
  std::array<S, n + 1> tau, sv{}, sa{};
  for (int k = 0; k <= n; ++k) tau[k] = S(k) / S(n);
  for (int a = 0; a < 3; ++a) {
    std::array<S, n + 1> x, y;
    x.fill(d1c[a][6]);
    y.fill(d2c[a][5]);
    for (int j = 5; j >= 0; --j)
      for (int k = 0; k <= n; ++k) x[k] = x[k] * tau[k] + d1c[a][j];
    for (int j = 4; j >= 0; --j)
      for (int k = 0; k <= n; ++k) y[k] = y[k] * tau[k] + d2c[a][j];
    for (int k = 0; k <= n; ++k) {
      sv[k] += x[k] * x[k];
      sa[k] += y[k] * y[k];
    }
  }
  int iv = 0, ia = 0;
  bool over = false;
  for (int k = 0; k <= n; ++k) {
    over = over || sv[k] > v2 || sa[k] > a2;
    if (sv[k] > sv[iv]) iv = k;
    if (sa[k] > sa[ia]) ia = k;
  }
  if (over) return true;
  auto at = [&](S t, S& v, S& ac) {
    v = S(0);
    ac = S(0);
    for (int a = 0; a < 3; ++a) {
      S x = d1c[a][6], y = d2c[a][5];
      for (int j = 5; j >= 0; --j) x = x * t + d1c[a][j];
      for (int j = 4; j >= 0; --j) y = y * t + d2c[a][j];
      v += x * x;
      ac += y * y;
    }
  };
  auto vertex = [&](const std::array<S, n + 1>& g, int i) {  // of the parabola through i - 1, i, i + 1
    if (i <= 0 || i >= n) return tau[i];
    const S den = g[i - 1] - S(2) * g[i] + g[i + 1];
    if (!(den < S(0))) return tau[i];
    return std::clamp((S(i) - S(0.5) * (g[i + 1] - g[i - 1]) / den) / S(n), S(0), S(1));
  };
  S x, y;
  at(vertex(sv, iv), x, y);
  if (x > v2 || y > a2) return true;
  at(vertex(sa, ia), x, y);
  return x > v2 || y > a2;
}
}  // namespace detail

/// Certified speed, acceleration and yaw-rate check of a segment. Limits may be +inf
/// (that bound is then skipped). depth: subdivision depth of the certificate.
template <typename S>
CheckResult<S> check_dynamics(const MinSnapSegment<S>& seg, const DynamicLimits<S>& lim, int depth = 20) noexcept {
  const S T = seg.duration();
  if (std::isfinite(lim.max_speed) && std::isfinite(lim.max_acceleration)) {
    const CheckResult<S> r = sampled_violation(seg, lim);
    if (!r.ok()) return r;
  }
  const auto b = detail::axis_bernstein(seg);
  std::array<Bernstein<S, 6>, 3> v;
  for (int a = 0; a < 3; ++a) v[a] = bernstein_derivative<S, 7>(b[a]);
  if (std::isfinite(lim.max_speed)) {
    const S l = lim.max_speed * T;
    const CheckResult<S> r = detail::certify_norm_bound<S, 6>(v, l * l, Violation::speed, T, depth);
    if (!r.ok()) return r;
  }
  if (std::isfinite(lim.max_acceleration)) {
    std::array<Bernstein<S, 5>, 3> acc;
    for (int a = 0; a < 3; ++a) acc[a] = bernstein_derivative<S, 6>(v[a]);
    const S l = lim.max_acceleration * T * T;
    const CheckResult<S> r = detail::certify_norm_bound<S, 5>(acc, l * l, Violation::acceleration, T, depth);
    if (!r.ok()) return r;
  }
  if (std::isfinite(lim.max_yaw_rate)) {
    const Bernstein<S, 6> w = bernstein_derivative<S, 7>(b[axis_yaw]);
    const S Ty = seg.yaw_duration();  // the yaw's own time scale (== T unless YawTiming::own)
    const S l = lim.max_yaw_rate * Ty;
    for (int sign = -1; sign <= 1; sign += 2) {
      Bernstein<S, 6> g;
      for (int i = 0; i <= 6; ++i) g[i] = l + S(sign) * w[i];
      S tau = S(0);
      const SignCertificate c = certify_nonnegative<S, 6>(g, kRelativeTolerance<S> * l, tau, depth);
      if (c != SignCertificate::nonnegative) {
        CheckResult<S> r;
        r.violation = Violation::yaw_rate;
        r.undecided = c == SignCertificate::undecided;
        r.time = tau * Ty;
        return r;
      }
    }
  }
  return {};
}

/// The limit the start state itself breaks, if any; then no segment from it is feasible.
/// Besides |v0| > vmax, |a0| > amax, |yaw rate| > max, this includes a start *at* a limit
/// whose derivative points outward (|v0| = vmax with v0.a0 > 0, |a0| = amax with a0.j0 > 0,
/// yaw rate at its limit with the yaw acceleration pushing further): the norm then grows
/// right after t = 0 whatever T is. "At" means within kRelativeTolerance, so this test is
/// conservative by at most that slack.
template <typename S>
Violation start_violation(const DroneState<S>& s, const DynamicLimits<S>& lim) noexcept {
  const S hi = S(1) + kRelativeTolerance<S>, lo = S(1) - kRelativeTolerance<S>;
  const S v2 = s.velocity.squaredNorm(), vm2 = lim.max_speed * lim.max_speed;
  const S a2 = s.acceleration.squaredNorm(), am2 = lim.max_acceleration * lim.max_acceleration;
  const S w = std::abs(s.yaw_rate);
  if (v2 > vm2 * hi || (v2 >= vm2 * lo && s.velocity.dot(s.acceleration) > S(0))) return Violation::speed;
  if (a2 > am2 * hi || (a2 >= am2 * lo && s.acceleration.dot(s.jerk) > S(0))) return Violation::acceleration;
  if (w > lim.max_yaw_rate * hi || (w >= lim.max_yaw_rate * lo && s.yaw_rate * s.yaw_acceleration > S(0)))
    return Violation::yaw_rate;
  return Violation::none;
}

/// Certified z(t) >= min_z over the segment (Bernstein form, as the other checks): the floor
/// of the escapes (escape.hpp) and of ReplanParams::min_z.
template <typename S>
bool certify_above(const MinSnapSegment<S>& seg, S min_z, int depth = 20) noexcept {
  Bernstein<S, 7> z = to_bernstein<S, 7>(seg.axis(axis_z));
  for (int i = 0; i <= 7; ++i) z[i] -= min_z;
  S tau = S(0);
  return certify_nonnegative<S, 7>(z, S(1e-9), tau, depth) == SignCertificate::nonnegative;
}

}  // namespace act::planning
