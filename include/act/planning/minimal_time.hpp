// act/planning/minimal_time.hpp: the exact minimal feasible duration of a min-snap segment.
//
// Beyond the paper. Its policy tries T0, 1.2 T0, ..., 1.2^5 T0 and gives up. With a moving
// start the set of feasible T is not an interval (a short T can be infeasible, a longer one
// feasible, a longer one again infeasible because the start velocity and acceleration are
// carried for longer), so stretching can miss feasible times or step over the smallest one.
//
// Every coefficient of the segment is a cubic in T (closed_form.hpp), so each constraint of
// feasibility.hpp / safety_sphere.hpp is a *bivariate* polynomial G(tau, T) (degree <= 14 in
// tau, <= 6 in T), and at a fixed tau a polynomial of degree <= 6 in T (a "row").
//
// Sweep (MinimalTimeSearch, the default). From T = Tmin upwards, with everything left of T
// proven infeasible:
//   - witness: the constraints sampled at T (16 tau, vectorised Horner), the worst sample of
//     each violated one refined by parabola fits (after a jump: the last witness followed
//     locally first); a sample with G + tol < 0 is a proof that the certificate at T fails;
//   - jump: its row p(T') = G(tau, T') + tol(T') is < 0 at T; the first root of p above T
//     is bracketed by Bernstein hull clipping (detail::first_root_above, bernstein_root.hpp: each step proves
//     p < 0 on a window by the convex hull, quadratic near a simple root), so [T, r) is
//     proven infeasible and T := r (the farthest r over the violated constraints);
//   - no witness at T: certify T itself (the start of the range), else T + delta (delta =
//     resolution / 8, x4 while undecided): certified -> the answer, with only [T, T + delta)
//     unproven (< resolution); a witness there -> jump again (from T if its row holds there;
//     otherwise from T + delta, counted in `unresolved`).
// Near the answer the argmin over tau moves little, so each jump's error is quadratic in the
// previous one: 2-5 steps and about one certificate per search. What the sweep does not
// settle in kMaxSweeps steps goes to the branch and bound from where it stopped.
//
// Branch and bound (detail::BranchAndBoundSearch, minimal_time_branch_and_bound.hpp): the
// previous default, the fallback and the reference of tests/planning/test_minimal_time.cpp.
// Both: the T returned is certified feasible (the same univariate certificates as a
// paper-policy segment), and no feasible T lies below it except inside unproven pieces
// narrower than the resolution (MinimalTimeResult::unresolved, ReplanOutput::unresolved).
// "None in [Tmin, Tmax]" is reported as such. noexcept, fixed size, no allocation.
// Files: minimal_time_types.hpp (MinimalTimeParams, MinimalTimeResult, the certificate both
// searches share), minimal_time_branch_and_bound.hpp, bernstein_root.hpp (the jump's root
// bracketing), this one (the sweep, MinimalTimeStats); including this header gives all of them.
#pragma once

#include <act/planning/bernstein_root.hpp>
#include <act/planning/closed_form.hpp>
#include <act/planning/feasibility.hpp>
#include <act/planning/minimal_time_branch_and_bound.hpp>
#include <act/planning/minimal_time_types.hpp>
#include <act/planning/polynomial.hpp>
#include <act/planning/safety_sphere.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace act::planning {

/// Counters of the sweep (MinimalTimeSearch::stats(); for the benchmark and the report).
struct MinimalTimeStats {
  long searches = 0;       ///< run() calls
  long sample_jumps = 0;   ///< jumps proven from a sampled witness
  long certificates = 0;   ///< univariate certified checks
  long polish_gaps = 0;    ///< jumps that left an unproven gap narrower than the resolution
  long fallbacks = 0;      ///< searches finished by the branch and bound
};

/// The minimal feasible T by a sweep over T (see the file comment, "Sweep"): fixed size, no
/// allocation, noexcept. Same constructor, options and result as the branch and bound
/// (detail::BranchAndBoundSearch), which it calls for what it does not settle in
/// `kMaxSweeps` steps.
template <typename S>
class MinimalTimeSearch : public detail::SegmentFamilyCheck<S> {
  using Base = detail::SegmentFamilyCheck<S>;
  using Base::fam_;
  using Base::lim_;
  using Base::has_subject_;
  using Base::subjects_;
  using Base::radius_;

 public:
  using Base::check;
  using Base::certified;
  static constexpr int kSamples = 16;    ///< tau samples of the witness search, k / kSamples, k = 1..kSamples
  static constexpr int kMaxSweeps = 40;  ///< steps before the branch and bound takes over

  /// subject == nullptr: dynamics only (no safety sphere).
  MinimalTimeSearch(const MinSnapFamily<S>& fam, const DynamicLimits<S>& lim, const SubjectPrediction<S>* subject,
                    S radius) noexcept
      : Base(fam, lim, subject, radius) {
    setup();
  }
  /// subjects == nullptr or empty: dynamics only. Each subject is its own constraint (its
  /// sphere around its own predicted motion), so the answer is the minimal T clear of all.
  MinimalTimeSearch(const MinSnapFamily<S>& fam, const DynamicLimits<S>& lim, const SubjectSet<S>* subjects,
                    S radius) noexcept
      : Base(fam, lim, subjects, radius) {
    setup();
  }

  MinimalTimeResult<S> run(const MinimalTimeParams<S>& o, MinimalTimeStats* stats = nullptr) const noexcept {
    MinimalTimeStats local;
    MinimalTimeStats& st = stats != nullptr ? *stats : local;
    ++st.searches;
    MinimalTimeResult<S> res;
    if (!o.valid()) return res;
    const S Tmax = o.max_duration;
    S T = o.min_duration;
    bool at_root = false;  // T was reached by a jump (a row root): certify just above it
    Lead lead;
    bool settled = false;  // the last jump was shorter than the margin: go to the certificate
    S delta = o.resolution / S(8);
    for (int step = 0; step < kMaxSweeps; ++step) {
      if (!(T <= Tmax)) return res;  // proven infeasible on [min_duration, Tmax]
      ++res.intervals;
      bool whole = false;
      const AtT z = prepare(T);
      // The last witness, followed to the new T (where the jump left it just at zero), then
      // the samples.
      S next = T;
      if (!settled) {
        if (lead.tau >= S(0)) next = local_jump(z, Tmax, lead, whole);
        if (!whole && !(next > T)) next = sampled_jump(z, Tmax, lead, whole);
      }
      if (whole) return res;
      if (next > T) {
        ++st.sample_jumps;
        settled = next - T < S(0.5) * delta;  // within the margin: certify next, no more samples
        T = next;
        at_root = true;
        continue;
      }
      settled = false;
      if (!at_root) {  // a plain point (the start of the range): it may itself be the answer
        ++st.certificates;
        const CheckResult<S> c = check(T, o.certify_depth);
        if (c.ok()) return found(res, T);
        if (!c.undecided) {
          const S n = row_jump(c, T, T, Tmax, whole);
          if (whole) return res;
          if (n > T) {
            T = n;
            at_root = true;
            continue;
          }
        }
      }
      // No witness at T: T is (nearly) the first feasible time. Certify with a margin.
      const S Tc = std::min(T + delta, Tmax);
      ++st.certificates;
      const CheckResult<S> c = check(Tc, o.certify_depth);
      if (c.ok()) return found(res, Tc);  // [T, Tc) (< resolution) is the only unproven part
      if (c.undecided) {  // too close to a tangency to decide: a larger margin
        delta *= S(4);
        if (delta > o.resolution) break;
        continue;
      }
      S n = row_jump(c, Tc, T, Tmax, whole);  // the witness at Tc, extended back to T if it holds there
      if (whole) return res;
      if (!(n > T)) {
        n = row_jump(c, Tc, Tc, Tmax, whole);
        if (!whole && !(n > Tc)) break;
        ++st.polish_gaps;
        ++res.unresolved;  // [T, Tc) skipped without a proof
        if (whole) return res;
      }
      T = n;
      at_root = true;
    }
    ++st.fallbacks;  // rare: hand the rest of the range to the branch and bound
    const detail::BranchAndBoundSearch<S> bb(fam_, lim_, &subjects_, radius_);
    MinimalTimeParams<S> rest = o;
    rest.min_duration = std::min(T, Tmax);
    const MinimalTimeResult<S> r = bb.run(rest);
    MinimalTimeResult<S> out = r;
    out.intervals += res.intervals;
    out.unresolved += res.unresolved;
    return out;
  }


 private:
  /// Constraint kinds: k_clear + i is the clearance from subject i.
  enum Kind : int { k_speed = 0, k_accel = 1, k_yaw = 2, k_clear = 3, k_kinds = 3 + kMaxSubjects };

  void setup() noexcept {
    use_speed_ = std::isfinite(lim_.max_speed);
    use_accel_ = std::isfinite(lim_.max_acceleration);
    use_yaw_ = std::isfinite(lim_.max_yaw_rate);
    use_clear_ = has_subject_ && radius_ > S(0);
    n_kinds_ = k_clear + std::max(1, subjects_.size());  // one (disabled) clearance kind without subjects
  }
  const SubjectPrediction<S>& subject_of(int k) const noexcept { return subjects_[std::max(0, k - k_clear)]; }
  /// The witness of the last jump: its kind, yaw sign and tau (-1: none).
  struct Lead {
    int kind = 0;
    int sign = 1;
    S tau = S(-1);
  };

  static MinimalTimeResult<S> found(MinimalTimeResult<S> r, S T) noexcept {
    r.found = true;
    r.duration = T;
    return r;
  }

  /// The segment at T prepared for sampling: derivative coefficients in normalised time and
  /// the scales of the normalised margins.
  struct AtT {
    S T;
    std::array<std::array<S, 8>, 3> p;  ///< position, per axis
    std::array<std::array<S, 7>, 4> v;  ///< d/dtau (x, y, z, yaw)
    std::array<std::array<S, 6>, 3> a;  ///< d^2/dtau^2
    S inv_s, inv_a, inv_y, inv_r;       ///< 1/(vmax T)^2, 1/(amax T^2)^2, 1/(wmax T), 1/r^2
  };

  AtT prepare(S T) const noexcept {
    AtT z;
    z.T = T;
    for (int ax = 0; ax < 4; ++ax) {
      const auto& K = fam_.cubics_in_T(ax);
      std::array<S, 8> c;
      for (int j = 0; j < 8; ++j) c[j] = K(j, 0) + T * (K(j, 1) + T * (K(j, 2) + T * K(j, 3)));
      for (int j = 1; j < 8; ++j) z.v[ax][j - 1] = S(j) * c[j];
      if (ax == axis_yaw) break;
      z.p[ax] = c;
      for (int j = 2; j < 8; ++j) z.a[ax][j - 2] = S(j * (j - 1)) * c[j];
    }
    const S ls = lim_.max_speed * T, la = lim_.max_acceleration * T * T;
    z.inv_s = S(1) / (ls * ls);
    z.inv_a = S(1) / (la * la);
    z.inv_y = S(1) / (lim_.max_yaw_rate * T);
    z.inv_r = use_clear_ ? S(1) / (radius_ * radius_) : S(0);
    return z;
  }

  /// Normalised margin k at tau: speed 1 - |f'|^2/(vmax T)^2, acceleration
  /// 1 - |f''|^2/(amax T^2)^2, yaw rate 1 - |f_yaw'|/(wmax T), clearance |f - s|^2/r^2 - 1 (a
  /// disabled constraint: 1). A value below -kRelativeTolerance is a witness: the certificate
  /// at T fails there too.
  S margin(const AtT& z, int k, S tau, int& yaw_sign) const noexcept {
    if (k == k_yaw) {
      S y = z.v[axis_yaw][6];
      for (int j = 5; j >= 0; --j) y = y * tau + z.v[axis_yaw][j];
      yaw_sign = y >= S(0) ? 1 : -1;
      return use_yaw_ ? S(1) - std::abs(y) * z.inv_y : S(1);
    }
    S sum = S(0);
    const S t = tau * z.T;
    for (int ax = 0; ax < 3; ++ax) {
      S q;
      if (k == k_speed) {
        q = z.v[ax][6];
        for (int j = 5; j >= 0; --j) q = q * tau + z.v[ax][j];
      } else if (k == k_accel) {
        q = z.a[ax][5];
        for (int j = 4; j >= 0; --j) q = q * tau + z.a[ax][j];
      } else {
        q = z.p[ax][7];
        for (int j = 6; j >= 0; --j) q = q * tau + z.p[ax][j];
        const SubjectPrediction<S>& sj = subject_of(k);
        q -= sj.position[ax] + t * (sj.velocity[ax] + S(0.5) * t * sj.acceleration[ax]);
      }
      sum += q * q;
    }
    switch (k) {
      case k_speed: return use_speed_ ? S(1) - sum * z.inv_s : S(1);
      case k_accel: return use_accel_ ? S(1) - sum * z.inv_a : S(1);
      default: return use_clear_ ? sum * z.inv_r - S(1) : S(1);
    }
  }

  /// The same at the kSamples points k / kSamples, k = 1..kSamples (Horner across the
  /// samples, which vectorises).
  void sample(const AtT& z, std::array<std::array<S, kSamples>, k_kinds>& g,
              std::array<S, kSamples>& yaw_rate) const noexcept {
    std::array<S, kSamples> tau, v2{}, a2{};
    std::array<std::array<S, kSamples>, kMaxSubjects> d2{};
    const int ns = subjects_.size();
    for (int i = 0; i < kSamples; ++i) tau[i] = S(i + 1) / S(kSamples);
    for (int ax = 0; ax < 3; ++ax) {
      std::array<S, kSamples> p, v, ac;
      p.fill(z.p[ax][7]);
      v.fill(z.v[ax][6]);
      ac.fill(z.a[ax][5]);
      for (int j = 6; j >= 0; --j)
        for (int i = 0; i < kSamples; ++i) p[i] = p[i] * tau[i] + z.p[ax][j];
      for (int j = 5; j >= 0; --j)
        for (int i = 0; i < kSamples; ++i) v[i] = v[i] * tau[i] + z.v[ax][j];
      for (int j = 4; j >= 0; --j)
        for (int i = 0; i < kSamples; ++i) ac[i] = ac[i] * tau[i] + z.a[ax][j];
      for (int i = 0; i < kSamples; ++i) {
        v2[i] += v[i] * v[i];
        a2[i] += ac[i] * ac[i];
      }
      for (int s = 0; s < ns; ++s) {
        const SubjectPrediction<S>& sj = subjects_[s];
        const S sp = sj.position[ax], sv = sj.velocity[ax], sa = S(0.5) * sj.acceleration[ax];
        auto& d2s = d2[static_cast<std::size_t>(s)];
        for (int i = 0; i < kSamples; ++i) {
          const S t = tau[i] * z.T;
          const S d = p[i] - (sp + t * (sv + t * sa));
          d2s[i] += d * d;
        }
      }
    }
    yaw_rate.fill(z.v[axis_yaw][6]);
    for (int j = 5; j >= 0; --j)
      for (int i = 0; i < kSamples; ++i) yaw_rate[i] = yaw_rate[i] * tau[i] + z.v[axis_yaw][j];
    const S on_s = use_speed_ ? S(1) : S(0), on_a = use_accel_ ? S(1) : S(0), on_y = use_yaw_ ? S(1) : S(0);
    for (int i = 0; i < kSamples; ++i) {
      g[k_speed][i] = S(1) - on_s * v2[i] * z.inv_s;
      g[k_accel][i] = S(1) - on_a * a2[i] * z.inv_a;
      g[k_yaw][i] = S(1) - on_y * std::abs(yaw_rate[i]) * z.inv_y;
      for (int s = 0; s < n_kinds_ - k_clear; ++s)
        g[k_clear + s][i] = use_clear_ ? d2[static_cast<std::size_t>(s)][i] * z.inv_r - S(1) : S(1);
    }
  }

  /// The constraint of kind `k` at fixed tau as a polynomial in T, plus its certificate slack:
  /// p(T) = G(tau, T) + tol(T), so p < 0 is exactly "the certificate at T fails at tau".
  Polynomial<S, 6> row(int k, int yaw_sign, S tau) const noexcept {
    Polynomial<S, 6> p{};
    const S rel = kRelativeTolerance<S>;
    auto cubic = [&](int a, int order) {  // coefficient of T^m of d^order f_a / dtau^order at tau
      std::array<S, 4> q{};
      const auto& K = fam_.cubics_in_T(a);
      for (int m = 0; m <= 3; ++m) {
        S v = S(0);
        for (int i = 7; i >= order; --i) {
          S f = S(1);
          for (int r = 0; r < order; ++r) f *= S(i - r);
          v = v * tau + f * K(i, m);
        }
        q[m] = v;
      }
      return q;
    };
    auto subtract_square = [&](const std::array<S, 4>& q, S sign) {
      for (int i = 0; i <= 3; ++i)
        for (int j = 0; j <= 3; ++j) p.c[i + j] += sign * q[i] * q[j];
    };
    switch (k) {
      case k_speed:
        for (int a = 0; a < 3; ++a) subtract_square(cubic(a, 1), S(-1));
        p.c[2] += (S(1) + rel) * lim_.max_speed * lim_.max_speed;
        break;
      case k_accel:
        for (int a = 0; a < 3; ++a) subtract_square(cubic(a, 2), S(-1));
        p.c[4] += (S(1) + rel) * lim_.max_acceleration * lim_.max_acceleration;
        break;
      case k_yaw: {
        const std::array<S, 4> q = cubic(axis_yaw, 1);
        for (int m = 0; m <= 3; ++m) p.c[m] = -S(yaw_sign) * q[m];
        p.c[1] += (S(1) + rel) * lim_.max_yaw_rate;
        break;
      }
      default: {
        const SubjectPrediction<S>& sj = subject_of(k);
        for (int a = 0; a < 3; ++a) {
          std::array<S, 4> q = cubic(a, 0);
          q[0] -= sj.position[a];
          q[1] -= sj.velocity[a] * tau;
          q[2] -= S(0.5) * sj.acceleration[a] * tau * tau;
          subtract_square(q, S(1));
        }
        p.c[0] -= (S(1) - rel) * radius_ * radius_;
        break;
      }
    }
    return p;
  }

  /// The farthest point r > T up to which some row through a witness at T is proven < 0.
  S extend(int k, int yaw_sign, S tau, S T, S Tmax, bool& whole) const noexcept {
    const Polynomial<S, 6> p = row(k, yaw_sign, tau);
    if (!(p(T) < S(0))) return T;
    return detail::first_root_above<S, 6>(p, T, Tmax, whole);
  }

  /// The minimum of margin k near tau (two parabola fits, spacing h then h/4), clamped to
  /// [0, 1]; returns the margin there, with its tau and yaw sign.
  S refine(const AtT& z, int k, S& tau, int& sign, S g_tau, S h) const noexcept {
    for (int round = 0; round < 2; ++round, h *= S(0.25)) {
      const S lo = std::max(tau - h, S(0)), hi = std::min(tau + h, S(1));
      int sm = sign, sp = sign, sv = sign;
      const S gm = margin(z, k, lo, sm), gp = margin(z, k, hi, sp);
      // Vertex of the parabola through (lo, gm), (tau, g), (hi, gp).
      const S d1 = tau - lo, d2 = hi - tau;
      if (!(d1 > S(0)) || !(d2 > S(0))) break;
      const S s1 = (g_tau - gm) / d1, s2 = (gp - g_tau) / d2, curv = (s2 - s1) / (S(0.5) * (d1 + d2));
      if (!(curv > S(0))) break;
      const S t = std::clamp(tau - S(0.5) * (s1 * d2 + s2 * d1) / (d1 + d2) / (S(0.5) * curv), lo, hi);
      const S gv = margin(z, k, t, sv);
      S best = g_tau, bt = tau;
      int bs = sign;
      if (gm < best) { best = gm; bt = lo; bs = sm; }
      if (gp < best) { best = gp; bt = hi; bs = sp; }
      if (gv < best) { best = gv; bt = t; bs = sv; }
      g_tau = best;
      tau = bt;
      sign = bs;
    }
    return g_tau;
  }

  /// Where the last jump's witness went at the new T: refined locally, extended if it is one.
  S local_jump(const AtT& z, S Tmax, Lead& lead, bool& whole) const noexcept {
    int sign = lead.sign;
    S tau = lead.tau;
    const S g0 = margin(z, lead.kind, tau, sign);
    const S gi = refine(z, lead.kind, tau, sign, g0, S(1) / S(4 * kSamples));
    if (!(gi < -kRelativeTolerance<S>)) return z.T;
    const S r = extend(lead.kind, sign, tau, z.T, Tmax, whole);
    if (r > z.T) {
      lead.tau = tau;
      lead.sign = sign;
    }
    return r;
  }

  /// Samples the constraints at T; for every violated one, its worst sample refined by a
  /// parabola, extended as a row in T. Returns the farthest proven point (T if none).
  S sampled_jump(const AtT& z, S Tmax, Lead& lead, bool& whole) const noexcept {
    const S T = z.T;
    std::array<std::array<S, kSamples>, k_kinds> g;
    std::array<S, kSamples> yaw_rate;
    sample(z, g, yaw_rate);
    S best = T;
    const S h = S(1) / S(kSamples);
    for (int k = 0; k < n_kinds_; ++k) {
      int i = 0;
      for (int j = 1; j < kSamples; ++j)
        if (g[k][j] < g[k][i]) i = j;
      if (!(g[k][i] < S(0))) continue;  // no sample anywhere near a violation of this kind
      S tau = S(i + 1) * h;
      int sign = yaw_rate[i] >= S(0) ? 1 : -1;
      const S gi = refine(z, k, tau, sign, g[k][i], h);
      if (!(gi < -kRelativeTolerance<S>)) continue;
      bool w = false;
      const S r = extend(k, sign, tau, T, Tmax, w);
      if (w) {
        whole = true;
        return Tmax;
      }
      if (r > best) {
        best = r;
        lead = Lead{k, sign, tau};
      }
    }
    return best;
  }

  /// Extends the witness of a certificate that failed at Tw as a row from T.
  S row_jump(const CheckResult<S>& c, S Tw, S T, S Tmax, bool& whole) const noexcept {
    whole = false;
    if (c.violation == Violation::none) return T;
    const S tau = std::clamp(c.time / Tw, S(0), S(1));
    int k = k_clear;
    switch (c.violation) {
      case Violation::speed: k = k_speed; break;
      case Violation::acceleration: k = k_accel; break;
      case Violation::yaw_rate: k = k_yaw; break;
      default: k = k_clear + std::clamp(c.subject, 0, std::max(0, subjects_.size() - 1)); break;
    }
    if (k == k_yaw) {
      for (int sign = -1; sign <= 1; sign += 2) {
        const S r = extend(k, sign, tau, T, Tmax, whole);
        if (whole || r > T) return r;
      }
      return T;
    }
    return extend(k, 1, tau, T, Tmax, whole);
  }

  bool use_speed_ = true, use_accel_ = true, use_yaw_ = true, use_clear_ = false;
  int n_kinds_ = k_clear + 1;
};

}  // namespace act::planning
