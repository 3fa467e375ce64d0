// act/mocap/resample.hpp: anti-aliased resampling of a skeleton sequence to a
// camera rate (e.g. 120 Hz MoCap -> 25 or 30 Hz).
//
// Why: picking every 4.8th frame folds everything above the new Nyquist rate into
// the band a predictor fits (hand and foot impacts in dances and runs carry energy
// up to ~10 Hz). Method (docs/skeleton.md): each coordinate is convolved with a
// Blackman-windowed sinc, evaluated directly at each output time (so any rate ratio
// works, 4.8 included, and up-sampling is band-limited interpolation).
//   reference rate  f_r = min(new rate, native rate)
//   cut-off (-6 dB) f_c = 0.4 f_r;  Blackman transition 0.3 f_r .. 0.5 f_r
//   length          L   = 5.5 / (0.2 f_r) = 27.5 / f_r (Blackman: transition 5.5 / L),
//                   half-width 13.75 / f_r; see kernel_half_width()
// so motion below 0.3 f_r (9 Hz at 30 Hz, 7.5 Hz at 25 Hz) passes within 0.2 %
// and what would alias (>= 0.5 f_r) is attenuated by >= 70 dB. The kernel is
// symmetric: no delay. Edges: point reflection about the end sample
// (x(t0 - s) = 2 x(t0) - x(t0 + s)), which keeps position and velocity continuous,
// so a walker's drift is not bent at the ends. Invalid samples: filled by linear
// interpolation between the joint's nearest valid samples for filtering only; the
// output joint is invalid when an invalid input lies within the kernel's main lobe
// (|t - t_k| < 1 / (2 f_c)) or the joint has no valid sample on one side.
#pragma once

#include <act/core/error.hpp>
#include <act/core/skeleton.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace act::mocap {

struct ResampleFilter {
  double cutoff_hz;      ///< -6 dB point of the windowed sinc
  double half_width_s;   ///< kernel support is [-half_width, +half_width]
};

/// The filter resample() uses for a native and a target rate.
inline ResampleFilter resample_filter(double native_hz, double rate_hz) {
  const double fr = std::min(native_hz, rate_hz);
  // Blackman: transition width ~ 5.5 / (kernel length in s); a 0.2 f_r wide
  // transition (0.3 .. 0.5 f_r) needs a length of 27.5 / f_r.
  return {0.4 * fr, 0.5 * 27.5 / fr};
}

/// Resamples to `rate_hz` from the first sample's time, up to the last, with the
/// anti-aliasing filter above. Throws InvalidParameter for a non-positive rate or a
/// sequence whose times are not uniform at its frame_rate_hz.
inline SkeletonSequence<double> resample(const SkeletonSequence<double>& seq, double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw InvalidParameter("rate_hz", "must be positive and finite");
  SkeletonSequence<double> out;
  out.frame_rate_hz = rate_hz;
  if (seq.empty()) return out;
  const double fs = seq.frame_rate_hz;
  if (!(fs > 0) || !std::isfinite(fs)) throw InvalidParameter("seq.frame_rate_hz", "must be positive and finite");
  if (seq.times.size() != seq.frames.size()) throw InvalidParameter("seq.times", "must have one time per frame");
  const std::size_t n = seq.size();
  const double t0 = seq.times.front(), dt = 1.0 / fs;
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(seq.times[i] - (t0 + static_cast<double>(i) * dt)) > 1e-3 * dt)
      throw InvalidParameter("seq.times", "must be uniform at frame_rate_hz (resample needs a regular input)");

  const ResampleFilter filt = resample_filter(fs, rate_hz);
  const double fc = filt.cutoff_hz, T = filt.half_width_s;
  const double lobe = 0.5 / fc;
  constexpr double kPi = 3.14159265358979323846;

  // Per joint: filled coordinates (3 x n) and the validity of each input sample.
  std::vector<double> x(3 * n * kJointCount);
  std::vector<char> ok(n * kJointCount);
  std::vector<char> any(kJointCount, 0);
  for (int j = 0; j < kJointCount; ++j) {
    auto at = [&](std::size_t i, int c) -> double& { return x[(static_cast<std::size_t>(j) * n + i) * 3 + static_cast<std::size_t>(c)]; };
    long last = -1;
    for (std::size_t i = 0; i < n; ++i) {
      const bool v = seq.frames[i].valid.test(static_cast<std::size_t>(j)) && seq.frames[i].positions.col(j).allFinite();
      ok[static_cast<std::size_t>(j) * n + i] = v;
      if (!v) continue;
      for (int c = 0; c < 3; ++c) at(i, c) = seq.frames[i].positions(c, j);
      // fill the gap (last, i) linearly, or the leading run with this sample
      for (long g = last + 1; g < static_cast<long>(i); ++g)
        for (int c = 0; c < 3; ++c) {
          const double a = last < 0 ? 1.0 : double(g - last) / double(static_cast<long>(i) - last);
          const double xl = last < 0 ? at(i, c) : at(static_cast<std::size_t>(last), c);
          at(static_cast<std::size_t>(g), c) = xl + a * (at(i, c) - xl);
        }
      last = static_cast<long>(i);
      any[static_cast<std::size_t>(j)] = 1;
    }
    if (last >= 0)
      for (std::size_t g = static_cast<std::size_t>(last) + 1; g < n; ++g)
        for (int c = 0; c < 3; ++c) at(g, c) = at(static_cast<std::size_t>(last), c);
  }

  const double duration = static_cast<double>(n - 1) * dt;
  const std::size_t m = static_cast<std::size_t>(std::floor(duration * rate_hz + 1e-9)) + 1;
  out.times.reserve(m);
  out.frames.reserve(m);
  const long half = static_cast<long>(std::ceil(T * fs));
  std::vector<double> w(static_cast<std::size_t>(2 * half + 1));
  const long N = static_cast<long>(n);
  for (std::size_t o = 0; o < m; ++o) {
    const double t = static_cast<double>(o) / rate_hz;  // relative to t0
    const double u = t * fs;                           // fractional input index
    const long k0 = static_cast<long>(std::floor(u)) - half;
    double wsum = 0;
    for (long k = k0; k <= k0 + 2 * half; ++k) {
      const double s = (static_cast<double>(k) - u) * dt;
      double h = 0;
      if (std::abs(s) < T) {
        const double a = 2 * fc * s;
        const double sinc = a == 0 ? 1.0 : std::sin(kPi * a) / (kPi * a);
        const double win = 0.42 + 0.5 * std::cos(kPi * s / T) + 0.08 * std::cos(2 * kPi * s / T);
        h = sinc * win;
      }
      w[static_cast<std::size_t>(k - k0)] = h;
      wsum += h;
    }
    SkeletonFrame<double> f;
    for (int j = 0; j < kJointCount; ++j) {
      if (!any[static_cast<std::size_t>(j)]) continue;
      const std::size_t base = static_cast<std::size_t>(j) * n;
      bool valid = true;
      Eigen::Vector3d acc = Eigen::Vector3d::Zero();
      for (long k = k0; k <= k0 + 2 * half && valid; ++k) {
        const double h = w[static_cast<std::size_t>(k - k0)];
        if (h == 0) continue;
        // point reflection at the ends: x(-k) = 2 x(0) - x(k), x(N-1+k) = 2 x(N-1) - x(N-1-k)
        long kk = k;
        double sign = 1;
        Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
        if (k < 0 || k >= N) {
          const long p = k < 0 ? 0 : N - 1;
          kk = std::clamp(2 * p - k, 0L, N - 1);
          sign = -1;
          pivot = 2.0 * Eigen::Vector3d(x[(base + static_cast<std::size_t>(p)) * 3], x[(base + static_cast<std::size_t>(p)) * 3 + 1],
                                        x[(base + static_cast<std::size_t>(p)) * 3 + 2]);
        }
        const std::size_t q = base + static_cast<std::size_t>(kk);
        if (!ok[q] && std::abs((static_cast<double>(k) - u) * dt) < lobe) valid = false;
        acc += h * (pivot + sign * Eigen::Vector3d(x[q * 3], x[q * 3 + 1], x[q * 3 + 2]));
      }
      // invalid before the joint's first / after its last valid sample
      if (valid) {
        const long ki = std::clamp(static_cast<long>(std::lround(u)), 0L, N - 1);
        long a = ki, b = ki;
        while (a >= 0 && !ok[base + static_cast<std::size_t>(a)]) --a;
        while (b < N && !ok[base + static_cast<std::size_t>(b)]) ++b;
        if (a < 0 || b >= N) valid = false;
      }
      if (valid) f.set(static_cast<Joint>(j), acc / wsum);
    }
    out.push_back(t0 + t, f);
  }
  return out;
}

}  // namespace act::mocap
