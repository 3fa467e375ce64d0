// act/sim/clip_replay.hpp: a MoCap clip replayed at the camera rate.
//
// The paper's stereo cameras run at 25 Hz (Sec. V), so the simulator feeds the
// cinematographer one skeleton every 1/25 s. The clip is expected already at that rate
// (act::mocap::resample does the anti-aliased resampling); ClipReplay also gives the
// ground-truth pose at any time in between (linear interpolation per joint), which the
// simulator uses to check the drone's clearance from the subject along the flown path,
// not only at frame times.
#pragma once

#include <act/core/error.hpp>
#include <act/core/skeleton.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>

namespace act::sim {

class ClipReplay {
 public:
  /// `seq` must be non-empty with strictly increasing times. Times are shifted so the
  /// first frame is at t = 0.
  explicit ClipReplay(SkeletonSequence<double> seq) : seq_(std::move(seq)) {
    if (seq_.empty()) throw InvalidParameter("clip", "has no frames");
    if (seq_.times.size() != seq_.frames.size()) throw InvalidParameter("clip", "times and frames differ in size");
    const double t0 = seq_.times.front();
    for (std::size_t i = 0; i < seq_.size(); ++i) {
      seq_.times[i] -= t0;
      if (i > 0 && !(seq_.times[i] > seq_.times[i - 1]))
        throw InvalidParameter("clip", "times must be strictly increasing (frame " + std::to_string(i) + ")");
    }
  }

  std::size_t size() const noexcept { return seq_.size(); }
  double time(std::size_t k) const noexcept { return seq_.times[k]; }
  const SkeletonFrame<double>& frame(std::size_t k) const noexcept { return seq_.frames[k]; }
  double duration() const noexcept { return seq_.duration(); }
  double rate_hz() const noexcept {
    return seq_.size() > 1 ? double(seq_.size() - 1) / seq_.duration() : seq_.frame_rate_hz;
  }
  const SkeletonSequence<double>& sequence() const noexcept { return seq_; }

  /// Ground truth at time t (clamped to the clip): per-joint linear interpolation between
  /// the neighbouring frames; a joint is valid when it is valid in both.
  void pose_at(double t, SkeletonFrame<double>& out) const noexcept {
    if (t <= seq_.times.front()) {
      out = seq_.frames.front();
      return;
    }
    if (t >= seq_.times.back()) {
      out = seq_.frames.back();
      return;
    }
    const auto it = std::upper_bound(seq_.times.begin(), seq_.times.end(), t);
    const std::size_t k1 = static_cast<std::size_t>(it - seq_.times.begin()), k0 = k1 - 1;
    const double s = (t - seq_.times[k0]) / (seq_.times[k1] - seq_.times[k0]);
    const auto& a = seq_.frames[k0];
    const auto& b = seq_.frames[k1];
    out.valid = a.valid & b.valid;
    out.positions = (1 - s) * a.positions + s * b.positions;
    for (int j = 0; j < kJointCount; ++j)
      if (!out.valid.test(static_cast<std::size_t>(j)))
        out.positions.col(j).setConstant(std::numeric_limits<double>::quiet_NaN());
  }

 private:
  SkeletonSequence<double> seq_;
};

}  // namespace act::sim
