// act/refinement/subject_types.hpp: the vocabulary of SubjectTracker (subject_tracker.hpp,
// issue 14): the detections of one instant, the slot and detection outcomes, the parameters,
// one tracked subject, one update's result, and the body-proportion signature (limb lengths).
// Per-frame types: fixed sizes, no allocation. Depends on Eigen only.
#pragma once

#include <act/core/error.hpp>
#include <act/core/skeleton.hpp>
#include <act/refinement/polynomial_refiner.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>

namespace act::refinement {

/// The skeletons measured at one instant, unlabelled, at most Max of them.
template <typename Scalar = double, int Max = 4>
struct Detections {
  static_assert(Max >= 1 && Max <= 8, "exhaustive assignment: at most 8 subjects");
  std::array<SkeletonFrame<Scalar>, Max> frames{};
  int count = 0;
  int overflow = 0;  ///< pushes refused since clear() (more people than capacity)

  void clear() noexcept { count = 0, overflow = 0; }
  /// Adds one skeleton; false (and counted in overflow) when full.
  bool push(const SkeletonFrame<Scalar>& f) noexcept {
    if (count >= Max) return ++overflow, false;
    frames[static_cast<std::size_t>(count++)] = f;
    return true;
  }
};

enum class SubjectStatus : std::uint8_t {
  empty,        ///< free slot
  tentative,    ///< seen, no id yet: waiting for signature evidence (re-entry or new person)
  tracked,      ///< seen in this update, and in the previous one
  new_subject,  ///< seen in this update: a new id
  re_entered,   ///< seen in this update after missing at least one (coasting or remembered): old id kept
  coasting,     ///< not seen in this update, predicted (t - last_seen <= coast_time_s)
  dormant,      ///< not seen for longer: remembered by signature and last place only
};

/// What happened to one detection.
enum class DetectionOutcome : std::uint8_t {
  matched,                 ///< assigned to a slot that was tracked or coasting
  re_identified,           ///< a tentative track that got a remembered id back by its signature
  tentative,               ///< assigned to a tentative track (no id yet)
  new_subject,             ///< started a subject with a new id
  dropped_too_few_joints,  ///< fewer than min_joints finite valid joints: ignored
  dropped_no_free_slot,    ///< every slot holds a subject being tracked or coasting: ignored
  dropped_duplicate,       ///< within duplicate_m of a subject already given a detection now (a body split in two): ignored
  not_processed,           ///< the whole update was rejected (see TrackCode)
};

enum class TrackCode : std::uint8_t {
  ok,
  rejected_non_finite_time,    ///< t is NaN or infinite: nothing changed
  rejected_out_of_order_time,  ///< t <= time of the previous update: nothing changed
};

constexpr std::string_view to_string(SubjectStatus s) noexcept {
  switch (s) {
    case SubjectStatus::empty: return "empty";
    case SubjectStatus::tentative: return "tentative";
    case SubjectStatus::tracked: return "tracked";
    case SubjectStatus::new_subject: return "new_subject";
    case SubjectStatus::re_entered: return "re_entered";
    case SubjectStatus::coasting: return "coasting";
    case SubjectStatus::dormant: return "dormant";
  }
  return "unknown";
}
constexpr std::string_view to_string(DetectionOutcome o) noexcept {
  switch (o) {
    case DetectionOutcome::matched: return "matched";
    case DetectionOutcome::re_identified: return "re_identified";
    case DetectionOutcome::tentative: return "tentative";
    case DetectionOutcome::new_subject: return "new_subject";
    case DetectionOutcome::dropped_too_few_joints: return "dropped_too_few_joints";
    case DetectionOutcome::dropped_no_free_slot: return "dropped_no_free_slot";
    case DetectionOutcome::dropped_duplicate: return "dropped_duplicate";
    case DetectionOutcome::not_processed: return "not_processed";
  }
  return "unknown";
}
constexpr std::string_view to_string(TrackCode c) noexcept {
  switch (c) {
    case TrackCode::ok: return "ok";
    case TrackCode::rejected_non_finite_time: return "rejected_non_finite_time";
    case TrackCode::rejected_out_of_order_time: return "rejected_out_of_order_time";
  }
  return "unknown";
}

/// Seen in this update (the pose is a measurement of now).
constexpr bool is_visible(SubjectStatus s) noexcept {
  return s == SubjectStatus::tentative || s == SubjectStatus::tracked || s == SubjectStatus::new_subject ||
         s == SubjectStatus::re_entered;
}
/// Has an id and is seen or predicted now (what a camera can film: the cinematographer's subjects).
constexpr bool is_followed(SubjectStatus s) noexcept {
  return s == SubjectStatus::tracked || s == SubjectStatus::new_subject || s == SubjectStatus::re_entered ||
         s == SubjectStatus::coasting;
}

struct SubjectTrackerParams {
  PolynomialRefinerParams refiner{};  ///< one refiner per slot (the paper's, Sec. III.B)
  double gate_base_m = 0.5;           ///< [m] gate for a subject seen in the previous frame (> 0)
  double max_speed_mps = 4.0;         ///< [m/s] how fast a centre may leave its prediction (> 0): the gate's growth
  double max_gate_m = 3.0;            ///< [m] cap of the position gate (>= gate_base_m)
  double coast_time_s = 1.5;          ///< [s] a subject not seen is predicted and gated this long (> 0)
  double memory_time_s = 60;          ///< [s] then remembered by signature this long (>= coast_time_s)
  double refiner_horizon_s = 0.25;    ///< [s] the refiner's prediction is used this long after the last sight (>= 0)
  double velocity_time_constant_s = 0.3;  ///< [s] EMA of the centre's velocity (> 0)
  double velocity_decay_s = 1.0;      ///< [s] tau: a lost subject's predicted shift levels off (> 0)
  int min_joints = 3;                 ///< finite valid joints a detection needs, and joints a cost needs ([1, 13])
  double duplicate_m = 0.25;          ///< [m] an unmatched detection this close (cost) to a subject seen now is part of it (> 0)
  double signature_weight = 0.5;      ///< position cost per metre of single-frame signature distance (>= 0)
  double signature_exclude_m = 0.10;  ///< [m] a tentative track this far from every remembered body is new at once (> 0)
  int min_signature_limbs = 6;        ///< limbs a signature distance needs ([1, 12])
  int min_signature_samples = 5;      ///< samples a limb's median needs to count ([1, 32])
  double reid_signature_m = 0.015;    ///< [m] re-identification threshold at confirm_frames (median limb-length difference, > 0)
  double reid_early_signature_m = 0.005;  ///< [m] the same before confirm_frames: only a clear match (<= reid_signature_m)
  double reid_margin_m = 0.01;        ///< [m] the runner-up must be this much farther (>= 0)
  int confirm_frames = 30;            ///< a tentative track decides after this many frames (1 s at 30 Hz, [1, 1000])

  void validate() const {
    refiner.validate(32, 7);
    if (!(gate_base_m > 0)) throw InvalidParameter("SubjectTrackerParams::gate_base_m", "must be > 0");
    if (!(max_speed_mps > 0 && std::isfinite(max_speed_mps)))
      throw InvalidParameter("SubjectTrackerParams::max_speed_mps", "must be finite and > 0");
    if (!(max_gate_m >= gate_base_m)) throw InvalidParameter("SubjectTrackerParams::max_gate_m", "must be >= gate_base_m");
    if (!(coast_time_s > 0)) throw InvalidParameter("SubjectTrackerParams::coast_time_s", "must be > 0");
    if (!(memory_time_s >= coast_time_s))
      throw InvalidParameter("SubjectTrackerParams::memory_time_s", "must be >= coast_time_s");
    if (!(refiner_horizon_s >= 0)) throw InvalidParameter("SubjectTrackerParams::refiner_horizon_s", "must be >= 0");
    if (!(velocity_time_constant_s > 0))
      throw InvalidParameter("SubjectTrackerParams::velocity_time_constant_s", "must be > 0");
    if (!(velocity_decay_s > 0)) throw InvalidParameter("SubjectTrackerParams::velocity_decay_s", "must be > 0");
    if (min_joints < 1 || min_joints > kJointCount)
      throw InvalidParameter("SubjectTrackerParams::min_joints", "must be in [1, 13]");
    if (!(duplicate_m > 0)) throw InvalidParameter("SubjectTrackerParams::duplicate_m", "must be > 0");
    if (!(signature_exclude_m > 0)) throw InvalidParameter("SubjectTrackerParams::signature_exclude_m", "must be > 0");
    if (!(signature_weight >= 0 && std::isfinite(signature_weight)))
      throw InvalidParameter("SubjectTrackerParams::signature_weight", "must be finite and >= 0");
    if (min_signature_limbs < 1 || min_signature_limbs > kLimbCount)
      throw InvalidParameter("SubjectTrackerParams::min_signature_limbs", "must be in [1, 12]");
    if (min_signature_samples < 1 || min_signature_samples > 32)
      throw InvalidParameter("SubjectTrackerParams::min_signature_samples", "must be in [1, 32]");
    if (!(reid_signature_m > 0)) throw InvalidParameter("SubjectTrackerParams::reid_signature_m", "must be > 0");
    if (!(reid_early_signature_m > 0 && reid_early_signature_m <= reid_signature_m))
      throw InvalidParameter("SubjectTrackerParams::reid_early_signature_m", "must be in (0, reid_signature_m]");
    if (!(reid_margin_m >= 0)) throw InvalidParameter("SubjectTrackerParams::reid_margin_m", "must be >= 0");
    if (confirm_frames < 1 || confirm_frames > 1000)
      throw InvalidParameter("SubjectTrackerParams::confirm_frames", "must be in [1, 1000]");
  }
};

/// Limb lengths of one person (metres, kLimbs order), NaN where unknown.
template <typename Scalar>
using BodySignature = std::array<Scalar, kLimbCount>;

/// Median over the limbs known in both of |a - b| (metres); NaN with fewer than min_limbs.
template <typename Scalar>
Scalar signature_distance(const BodySignature<Scalar>& a, const BodySignature<Scalar>& b, int min_limbs) noexcept {
  std::array<Scalar, kLimbCount> d{};
  int n = 0;
  for (int l = 0; l < kLimbCount; ++l) {
    const auto i = static_cast<std::size_t>(l);
    if (std::isfinite(a[i]) && std::isfinite(b[i])) d[static_cast<std::size_t>(n++)] = std::abs(a[i] - b[i]);
  }
  if (n < min_limbs || n == 0) return std::numeric_limits<Scalar>::quiet_NaN();
  std::sort(d.begin(), d.begin() + n);
  return n % 2 == 1 ? d[static_cast<std::size_t>(n / 2)]
                    : Scalar(0.5) * (d[static_cast<std::size_t>(n / 2 - 1)] + d[static_cast<std::size_t>(n / 2)]);
}

/// The measured limb lengths of one skeleton (NaN where an end is invalid).
template <typename Scalar>
BodySignature<Scalar> limb_signature(const SkeletonFrame<Scalar>& f) noexcept {
  BodySignature<Scalar> s{};
  for (int l = 0; l < kLimbCount; ++l) s[static_cast<std::size_t>(l)] = limb_length(f, kLimbs[static_cast<std::size_t>(l)]);
  return s;
}

/// One slot of the tracker: a person and what the tracker knows of them.
template <typename Scalar = double>
struct TrackedSubject {
  using Frame = SkeletonFrame<Scalar>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  static constexpr int kSignatureWindow = 32;

  int id = -1;  ///< stable identity (>= 0); -1 while empty or tentative
  SubjectStatus status = SubjectStatus::empty;
  int detection = -1;        ///< index of this update's detection, -1 when not seen
  Scalar first_seen = 0;     ///< [s]
  Scalar last_seen = 0;      ///< [s]
  int frames_seen = 0;       ///< updates with a detection since the slot (or its tentative track) started
  Scalar match_cost = std::numeric_limits<Scalar>::quiet_NaN();          ///< [m] this update's cost (matched only)
  Scalar signature_distance = std::numeric_limits<Scalar>::quiet_NaN();  ///< [m] detection vs slot, this update
  Frame measured;            ///< the measurement at last_seen (the detection, non-finite joints invalid)
  Frame refined;             ///< refined pose at last_seen
  RefineStatus refine{};     ///< what the refiner did at last_seen
  Vec3 velocity = Vec3::Zero();  ///< [m/s] torso centre (W)
  BodySignature<Scalar> signature{};  ///< median limb lengths (NaN: fewer than min_signature_samples)

  bool visible() const noexcept { return is_visible(status); }
  bool followed() const noexcept { return is_followed(status); }
};

/// What one update did.
template <int Max>
struct TrackResult {
  TrackCode code = TrackCode::ok;
  int detections = 0;  ///< detections given (Detections::count)
  std::array<DetectionOutcome, Max> outcome{};  ///< per detection
  std::array<int, Max> slot{};                  ///< per detection: the slot it went to, -1 if dropped
  int visible = 0;          ///< subjects with an id seen now
  int coasting = 0;         ///< subjects with an id predicted now
  int tentative = 0;
  int new_subjects = 0;
  int re_entered = 0;
  int dropped = 0;          ///< detections ignored (too few joints, no slot) + overflow
  int dropped_overflow = 0; ///< Detections::overflow: people beyond the compile-time capacity
  int forgotten = 0;        ///< dormant identities evicted to make room

  bool ok() const noexcept { return code == TrackCode::ok; }
  /// The subjects a camera can film (visible + coasting): the cinematographer's subject count.
  int subject_count() const noexcept { return visible + coasting; }
};

}  // namespace act::refinement
