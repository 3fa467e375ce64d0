// act/refinement/refine_status.hpp: what a skeleton refiner did with one frame, per joint.
//
// Shared by PolynomialRefiner (the paper's predictor + voter, Sec. III.B) and
// KalmanRefiner (the paper's future work, Sec. VII), so a caller can swap one for the
// other. Per-frame code: never throws, never allocates.
#pragma once

#include <act/core/skeleton.hpp>

#include <array>
#include <cstdint>
#include <string_view>

namespace act {

/// Frame-level outcome of a refiner update.
enum class RefineCode : std::uint8_t {
  Ok,                      ///< frame processed; see the per-joint outcomes
  RejectedNonFiniteTime,   ///< t is NaN or infinite: nothing changed, output all-invalid
  RejectedOutOfOrderTime,  ///< t <= time of the last accepted frame: nothing changed, output all-invalid
};

/// Where a refined joint came from, and why.
enum class JointRefinement : std::uint8_t {
  Measured,         ///< measurement agreed with the model (voter: used as is; Kalman: fused with the prior)
  MeasuredNoModel,  ///< measurement used unchecked: too little history for a model (start-up, after a gap)
  Reacquired,       ///< measurement used after too many rejections (max_rejections): the joint's history restarted
  ModelOutlier,     ///< measurement rejected (farther than the voter threshold / outside the Kalman gate): model used
  ModelMissing,     ///< joint not measured in this frame: model used
  ModelNonFinite,   ///< measurement flagged valid but NaN/inf: rejected, model used
  LostMissing,      ///< not measured and no model (or the model is too stale): output invalid
  LostNonFinite,    ///< NaN/inf measurement and no model: output invalid
  NotProcessed,     ///< the whole frame was rejected (see RefineCode)
};

constexpr std::string_view to_string(RefineCode c) noexcept {
  switch (c) {
    case RefineCode::Ok: return "ok";
    case RefineCode::RejectedNonFiniteTime: return "rejected: non-finite timestamp";
    case RefineCode::RejectedOutOfOrderTime: return "rejected: timestamp not after the previous frame";
  }
  return "unknown";
}

constexpr std::string_view to_string(JointRefinement r) noexcept {
  switch (r) {
    case JointRefinement::Measured: return "measured";
    case JointRefinement::MeasuredNoModel: return "measured (no model yet)";
    case JointRefinement::Reacquired: return "measured (reacquired, history restarted)";
    case JointRefinement::ModelOutlier: return "model (measurement rejected as outlier)";
    case JointRefinement::ModelMissing: return "model (joint missing)";
    case JointRefinement::ModelNonFinite: return "model (measurement NaN/inf rejected)";
    case JointRefinement::LostMissing: return "lost (missing, no model)";
    case JointRefinement::LostNonFinite: return "lost (NaN/inf measurement, no model)";
    case JointRefinement::NotProcessed: return "not processed (frame rejected)";
  }
  return "unknown";
}

/// True when the refined joint is the (possibly fused) measurement.
constexpr bool uses_measurement(JointRefinement r) noexcept {
  return r == JointRefinement::Measured || r == JointRefinement::MeasuredNoModel || r == JointRefinement::Reacquired;
}
/// True when the refined joint is the model's value.
constexpr bool uses_model(JointRefinement r) noexcept {
  return r == JointRefinement::ModelOutlier || r == JointRefinement::ModelMissing ||
         r == JointRefinement::ModelNonFinite;
}

/// Result of one refiner update (like Ruckig's Result: check it, never an exception).
struct RefineStatus {
  RefineCode code = RefineCode::Ok;
  std::array<JointRefinement, kJointCount> joints{};

  bool ok() const noexcept { return code == RefineCode::Ok; }
  JointRefinement operator[](Joint j) const noexcept { return joints[static_cast<std::size_t>(index(j))]; }
  int count(JointRefinement r) const noexcept {
    int n = 0;
    for (JointRefinement x : joints) n += (x == r) ? 1 : 0;
    return n;
  }
  static RefineStatus rejected(RefineCode c) noexcept {
    RefineStatus s;
    s.code = c;
    s.joints.fill(JointRefinement::NotProcessed);
    return s;
  }
};

}  // namespace act
