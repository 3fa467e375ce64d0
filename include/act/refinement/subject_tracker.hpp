// act/refinement/subject_tracker.hpp: several people, each with an identity across frames,
// each refined by its own PolynomialRefiner (paper Sec. III.B per person; the paper films one
// person, several is its future work, issue 14 item 1).
//
// Input: the unlabelled skeletons perception found at one instant (OpenPose's PAF association
// groups keypoints into people, but says nothing about who is who from one frame to the next),
// at most MaxSubjects of them (Detections, fixed capacity). Output: one slot per person, with a
// stable integer id, a status (SubjectStatus), the measured and refined pose and the refiner's
// prediction. Documented rules (docs/refinement.md, "Several subjects"):
//
//  * Prediction (for the assignment). A slot last seen at t_s predicts its pose at t as its
//    last measurement shifted by its torso centre's velocity v (EMA over
//    velocity_time_constant_s of the centre of the hip and shoulders valid in both frames,
//    clamped to max_speed_mps), the shift levelling off with velocity_decay_s (a person who
//    left the view does not walk on forever): d = v tau (1 - exp(-(t - t_s) / tau)). The last
//    measurement, not the refined pose: at start-up the refiner's polynomial (Eq. 2-3 on a few
//    noisy samples) can be 0.5 m off, the measurement is only noisy. predict() (for the
//    camera) gives the refiner's model within refiner_horizon_s of t_s, else the shifted
//    refined pose.
//  * Cost and gate. cost(detection, slot) = median over the joints valid in both (>= min_joints)
//    of the joint distance, metres: the median ignores the stereo outliers (0.5 - 2 m on a few
//    limb joints). The pair is allowed when cost <= gate(t - t_s) = min(max_gate_m, gate_base_m
//    + max_speed_mps (t - t_s)): gate_base_m covers the measurement noise (about 0.1 - 0.2 m at
//    5 m) and a frame of limb motion; beyond that a centre cannot leave its prediction faster
//    than a person runs.
//  * Assignment. Optimal over all one-to-one assignments (exhaustive; <= 209 for 4 x 4): first
//    the most pairs, then the least total cost + signature_weight * signature distance.
//  * Signature. Per slot and limb (kLimbs, 12), the median of the last kSignatureWindow measured
//    lengths. Bone lengths are a per-person constant, whatever the pose or the place, so they
//    survive an occlusion of any length; the median ignores stereo outliers. Distance between
//    two signatures: the median over the limbs of |difference| (signature_distance). A single
//    frame's signature is too noisy to veto a match (5 m from a 12 cm baseline: median 0.04 m,
//    p99 0.12 m for the same person), so it only weighs in the cost.
//  * Re-entry. A slot not seen coasts (status coasting) for coast_time_s, where its own gate
//    takes it back by position; then it is dormant: remembered for memory_time_s by signature
//    and last place. A detection no slot took starts a tentative track (id -1, refined as
//    usual). Candidates: the remembered subjects not seen now whose last place is within
//    gate_base_m + max_speed_mps * elapsed (no cap). The track takes a candidate's id back
//    (status re_entered) when its accumulated signature is within reid_early_signature_m of it
//    (a clear match, any frame) or within reid_signature_m at confirm_frames (one decision, on
//    the most evidence), and every other candidate is at least reid_margin_m farther. It gets
//    a new id at once when there is no candidate or all are farther than signature_exclude_m,
//    and at confirm_frames otherwise. Ids are never reused and never change once given.
//  * Split bodies. OpenPose's association can split one body into two partial people; a
//    detection no slot took that lies within duplicate_m (cost) of a subject given a detection
//    in this update is part of that subject and is dropped (dropped_duplicate), not a new person.
//  * Capacity (compile time). At most MaxSubjects people followed at once (seen, tentative or
//    coasting) and 2 MaxSubjects slots, so as many more are remembered (dormant). A new person
//    beyond MaxSubjects followed is dropped (DetectionOutcome::dropped_no_free_slot); when every
//    slot is taken, the oldest dormant memory makes room (counted in TrackResult::forgotten).
//    Detections::push refuses beyond MaxSubjects and counts the refusals (dropped_overflow).
//
// Per-frame path (update, predict): never throws, never allocates (refiners are allocated at
// construction). Depends on Eigen only.
#pragma once

#include <act/core/error.hpp>
#include <act/core/skeleton.hpp>
#include <act/refinement/polynomial_refiner.hpp>
#include <act/refinement/subject_types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

namespace act::refinement {

template <typename Scalar = double, int MaxSubjects = 4>
class SubjectTracker {
 public:
  static_assert(MaxSubjects >= 1 && MaxSubjects <= 8, "exhaustive assignment: at most 8 subjects");
  static constexpr int kMaxSubjects = MaxSubjects;
  /// Slots: MaxSubjects people followed at once (seen, tentative or coasting), and as many
  /// again remembered (dormant) so that a re-entry never has to evict its own memory.
  static constexpr int kSlots = 2 * MaxSubjects;
  using Frame = SkeletonFrame<Scalar>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Params = SubjectTrackerParams;
  using Refiner = PolynomialRefiner<Scalar>;
  using Subject = TrackedSubject<Scalar>;
  using Input = Detections<Scalar, MaxSubjects>;
  using Result = TrackResult<MaxSubjects>;

  explicit SubjectTracker(const Params& params = {}) : params_((params.validate(), params)) {
    refiners_.reserve(static_cast<std::size_t>(kSlots));  // setup: the only allocation
    for (int s = 0; s < kSlots; ++s) refiners_.emplace_back(params_.refiner);
    reset();
  }

  const Params& params() const noexcept { return params_; }

  void reset() noexcept {
    for (auto& s : slots_) s = Subject{};
    for (auto& r : refiners_) r.reset();
    for (auto& w : windows_) w = Window{};
    next_id_ = 0;
    has_time_ = false;
  }

  /// One capture instant: the unlabelled detections at time t (s, strictly increasing).
  Result update(Scalar t, const Input& in) noexcept {
    Result res;
    res.detections = std::clamp(in.count, 0, MaxSubjects);
    res.outcome.fill(DetectionOutcome::not_processed);
    res.slot.fill(-1);
    if (!std::isfinite(t)) return res.code = TrackCode::rejected_non_finite_time, res;
    if (has_time_ && !(t > last_time_)) return res.code = TrackCode::rejected_out_of_order_time, res;
    has_time_ = true;
    last_time_ = t;
    const int nd = res.detections;
    res.dropped_overflow = std::max(0, in.overflow) + std::max(0, in.count - MaxSubjects);

    // Clean detections: a joint flagged valid but not finite is not a measurement.
    std::array<bool, MaxSubjects> usable{};
    for (int d = 0; d < nd; ++d) {
      Frame& f = det_[static_cast<std::size_t>(d)];
      f = in.frames[static_cast<std::size_t>(d)];
      for (int j = 0; j < kJointCount; ++j)
        if (f.valid.test(static_cast<std::size_t>(j)) && !f.positions.col(j).allFinite()) f.invalidate(static_cast<Joint>(j));
      usable[static_cast<std::size_t>(d)] = static_cast<int>(f.valid.count()) >= params_.min_joints;
      if (!usable[static_cast<std::size_t>(d)]) res.outcome[static_cast<std::size_t>(d)] = DetectionOutcome::dropped_too_few_joints;
      det_sig_[static_cast<std::size_t>(d)] = limb_signature(f);
    }

    // Age the slots and predict the ones that can be matched by position.
    for (int s = 0; s < kSlots; ++s) {
      Subject& sub = slots_[static_cast<std::size_t>(s)];
      sub.detection = -1;
      sub.match_cost = sub.signature_distance = std::numeric_limits<Scalar>::quiet_NaN();
      if (sub.status == SubjectStatus::empty) continue;
      const Scalar elapsed = t - sub.last_seen;
      if (sub.status == SubjectStatus::tentative && elapsed > Scalar(params_.coast_time_s)) {
        free_slot(s);  // a tentative track that vanished: it was never anyone
        continue;
      }
      if (elapsed > Scalar(params_.memory_time_s)) {
        free_slot(s);
        continue;
      }
      predict_slot(s, t, pred_[static_cast<std::size_t>(s)], false);
    }

    // Candidates for the assignment: tracked, new, re-entered, coasting and tentative slots.
    allowed_.fill(false);
    for (int d = 0; d < nd; ++d) {
      if (!usable[static_cast<std::size_t>(d)]) continue;
      for (int s = 0; s < kSlots; ++s) {
        const Subject& sub = slots_[static_cast<std::size_t>(s)];
        if (sub.status == SubjectStatus::empty || sub.status == SubjectStatus::dormant) continue;
        const Scalar elapsed = t - sub.last_seen;
        if (elapsed > Scalar(params_.coast_time_s)) continue;  // becomes dormant below
        Scalar c;
        if (!pose_cost(det_[static_cast<std::size_t>(d)], pred_[static_cast<std::size_t>(s)], c)) continue;
        if (c > gate(elapsed)) continue;
        const Scalar sd = signature_distance(det_sig_[static_cast<std::size_t>(d)], sub.signature, params_.min_signature_limbs);
        allowed_[idx(d, s)] = true;
        cost_[idx(d, s)] = c + (std::isfinite(sd) ? Scalar(params_.signature_weight) * sd : Scalar(0));
        pos_cost_[idx(d, s)] = c;
        sig_cost_[idx(d, s)] = sd;
      }
    }
    assign(nd);

    // Apply the matches.
    std::array<bool, kSlots> taken{};
    for (int d = 0; d < nd; ++d) {
      const int s = best_[static_cast<std::size_t>(d)];
      if (s < 0) continue;
      taken[static_cast<std::size_t>(s)] = true;
      Subject& sub = slots_[static_cast<std::size_t>(s)];
      const SubjectStatus before = sub.status;
      sub.match_cost = pos_cost_[idx(d, s)];
      sub.signature_distance = sig_cost_[idx(d, s)];
      observe(s, d, t);
      res.slot[static_cast<std::size_t>(d)] = s;
      if (before == SubjectStatus::tentative) {
        sub.status = SubjectStatus::tentative;
        res.outcome[static_cast<std::size_t>(d)] = DetectionOutcome::tentative;
      } else {
        sub.status = before == SubjectStatus::coasting ? SubjectStatus::re_entered : SubjectStatus::tracked;
        res.outcome[static_cast<std::size_t>(d)] = DetectionOutcome::matched;
      }
    }

    // Unmatched detections start tentative tracks (or are dropped when no slot is free).
    for (int d = 0; d < nd; ++d) {
      if (!usable[static_cast<std::size_t>(d)] || best_[static_cast<std::size_t>(d)] >= 0) continue;
      if (duplicate_of_seen(d, taken)) {  // OpenPose can split one body into two partial people
        res.outcome[static_cast<std::size_t>(d)] = DetectionOutcome::dropped_duplicate;
        continue;
      }
      const int s = free_slot_index(taken, res);
      if (s < 0) {
        res.outcome[static_cast<std::size_t>(d)] = DetectionOutcome::dropped_no_free_slot;
        continue;
      }
      taken[static_cast<std::size_t>(s)] = true;
      Subject& sub = slots_[static_cast<std::size_t>(s)];
      sub = Subject{};
      windows_[static_cast<std::size_t>(s)] = Window{};
      refiners_[static_cast<std::size_t>(s)].reset();
      sub.status = SubjectStatus::tentative;
      sub.first_seen = t;
      observe(s, d, t);
      res.slot[static_cast<std::size_t>(d)] = s;
      res.outcome[static_cast<std::size_t>(d)] = DetectionOutcome::tentative;
    }

    // Tentative tracks: re-identify, or give a new id (see the file comment).
    for (int s = 0; s < kSlots; ++s) {
      Subject& sub = slots_[static_cast<std::size_t>(s)];
      if (sub.status != SubjectStatus::tentative || sub.detection < 0) continue;
      const int d = sub.detection;
      int best = -1;
      Scalar best_d = std::numeric_limits<Scalar>::infinity(), second_d = best_d;
      bool plausible = false, undecided = false;
      for (int o = 0; o < kSlots; ++o) {
        const Subject& old = slots_[static_cast<std::size_t>(o)];
        if (o == s || old.id < 0 || taken[static_cast<std::size_t>(o)] || old.visible()) continue;
        const Scalar elapsed = t - old.last_seen;
        Vec3 a, b;
        if (!torso_centre(sub.measured, a) || !torso_centre(pred_[static_cast<std::size_t>(o)], b)) continue;
        if ((a - b).norm() > Scalar(params_.gate_base_m) + Scalar(params_.max_speed_mps) * elapsed) continue;
        plausible = true;
        const Scalar sd = signature_distance(sub.signature, old.signature, params_.min_signature_limbs);
        if (!std::isfinite(sd)) {
          undecided = true;
          continue;
        }
        if (sd < best_d) second_d = best_d, best_d = sd, best = o;
        else if (sd < second_d) second_d = sd;
      }
      // One decision at confirm_frames, on the most evidence; before it only a clear match.
      const bool deadline = sub.frames_seen >= params_.confirm_frames;
      const Scalar threshold = Scalar(deadline ? params_.reid_signature_m : params_.reid_early_signature_m);
      const bool confident = best >= 0 && best_d <= threshold &&
                             second_d >= best_d + Scalar(params_.reid_margin_m) && !undecided;
      if (confident) {
        adopt(best, s, t);
        res.slot[static_cast<std::size_t>(d)] = best;
        res.outcome[static_cast<std::size_t>(d)] = DetectionOutcome::re_identified;
        taken[static_cast<std::size_t>(best)] = true;
        continue;
      }
      // A new id at once when nobody remembered can be here (too far, or another body beyond the
      // veto); else after confirm_frames, when the evidence stayed ambiguous.
      const bool excluded = !plausible || (!undecided && best_d > Scalar(params_.signature_exclude_m));
      if (excluded || deadline) {
        sub.id = next_id_++;
        sub.status = SubjectStatus::new_subject;
        res.outcome[static_cast<std::size_t>(d)] = DetectionOutcome::new_subject;
      }
    }

    // Status of the slots not seen, and the counts.
    for (int s = 0; s < kSlots; ++s) {
      Subject& sub = slots_[static_cast<std::size_t>(s)];
      if (sub.status == SubjectStatus::empty) continue;
      if (sub.detection < 0 && sub.status != SubjectStatus::tentative)
        sub.status = (t - sub.last_seen <= Scalar(params_.coast_time_s)) ? SubjectStatus::coasting : SubjectStatus::dormant;
      switch (sub.status) {
        case SubjectStatus::tracked: ++res.visible; break;
        case SubjectStatus::new_subject: ++res.visible, ++res.new_subjects; break;
        case SubjectStatus::re_entered: ++res.visible, ++res.re_entered; break;
        case SubjectStatus::coasting: ++res.coasting; break;
        case SubjectStatus::tentative: ++res.tentative; break;
        default: break;
      }
    }
    for (int d = 0; d < nd; ++d) {
      const DetectionOutcome o = res.outcome[static_cast<std::size_t>(d)];
      if (o == DetectionOutcome::dropped_too_few_joints || o == DetectionOutcome::dropped_no_free_slot ||
          o == DetectionOutcome::dropped_duplicate)
        ++res.dropped;
    }
    res.dropped += res.dropped_overflow;
    return res;
  }

  /// All kSlots slots (empty ones have status empty).
  const std::array<Subject, kSlots>& subjects() const noexcept { return slots_; }
  /// The slot holding id, or nullptr (never seen, or forgotten).
  const Subject* find(int id) const noexcept {
    if (id < 0) return nullptr;
    for (const Subject& s : slots_)
      if (s.id == id && s.status != SubjectStatus::empty) return &s;
    return nullptr;
  }
  /// The refiner of id's slot, or nullptr.
  const Refiner* refiner(int id) const noexcept {
    const Subject* s = find(id);
    return s ? &refiners_[static_cast<std::size_t>(s - slots_.data())] : nullptr;
  }
  /// Subjects with an id seen now or coasting (the cinematographer's subject count).
  int subject_count() const noexcept {
    int n = 0;
    for (const Subject& s : slots_) n += s.followed() ? 1 : 0;
    return n;
  }
  /// id's predicted pose at time t (the rule of the file comment); false when unknown.
  bool predict(int id, Scalar t, Frame& out) const noexcept {
    const Subject* s = find(id);
    if (s == nullptr || !std::isfinite(t)) return false;
    predict_slot(static_cast<int>(s - slots_.data()), t, out, true);
    return out.valid.any();
  }

 private:
  struct Window {  // last kSignatureWindow measured lengths per limb (ring)
    std::array<std::array<Scalar, Subject::kSignatureWindow>, kLimbCount> v{};
    std::array<int, kLimbCount> n{};
    std::array<int, kLimbCount> head{};
  };

  static constexpr int kSignatureRefresh = 8;
  static constexpr std::size_t idx(int d, int s) noexcept { return static_cast<std::size_t>(d * kSlots + s); }

  Scalar gate(Scalar elapsed) const noexcept {
    return std::min(Scalar(params_.max_gate_m), Scalar(params_.gate_base_m) + Scalar(params_.max_speed_mps) * elapsed);
  }

  /// The torso centre (hip and shoulders that are valid), else the centroid.
  static bool torso_centre(const Frame& f, Vec3& out) noexcept {
    Vec3 sum = Vec3::Zero();
    int n = 0;
    for (Joint j : {Joint::hip, Joint::left_shoulder, Joint::right_shoulder})
      if (f.is_valid(j)) sum += f.position(j), ++n;
    if (n > 0) return out = sum / Scalar(n), true;
    return centroid(f, out);
  }
  /// Centre over the torso joints valid in both (so a change of visible joints is no motion).
  static bool common_centre(const Frame& a, const Frame& b, Vec3& ca, Vec3& cb) noexcept {
    Frame x = a, y = b;
    x.valid &= b.valid;
    y.valid &= a.valid;
    return torso_centre(x, ca) && torso_centre(y, cb);
  }

  bool pose_cost(const Frame& det, const Frame& pred, Scalar& c) const noexcept {
    const JointMask both = det.valid & pred.valid;
    if (static_cast<int>(both.count()) < std::min(params_.min_joints, static_cast<int>(det.valid.count()))) return false;
    if (both.none()) return false;
    std::array<Scalar, kJointCount> d{};
    int n = 0;
    for (int j = 0; j < kJointCount; ++j)
      if (both.test(static_cast<std::size_t>(j)))
        d[static_cast<std::size_t>(n++)] = (det.positions.col(j) - pred.positions.col(j)).norm();
    std::nth_element(d.begin(), d.begin() + n / 2, d.begin() + n);  // the median: stereo outliers do not count
    c = d[static_cast<std::size_t>(n / 2)];
    return std::isfinite(c);
  }

  void predict_slot(int s, Scalar t, Frame& out, bool use_refiner) const noexcept {
    const Subject& sub = slots_[static_cast<std::size_t>(s)];
    const Scalar elapsed = std::max(Scalar(0), t - sub.last_seen);
    const Scalar tau = Scalar(params_.velocity_decay_s);
    const Vec3 shift = sub.velocity * (tau * (Scalar(1) - std::exp(-elapsed / tau)));
    out = use_refiner ? sub.refined : sub.measured;
    for (int j = 0; j < kJointCount; ++j)
      if (out.valid.test(static_cast<std::size_t>(j))) out.positions.col(j) += shift;
    if (use_refiner && elapsed <= Scalar(params_.refiner_horizon_s) && elapsed > 0) {
      Frame model;
      if (refiners_[static_cast<std::size_t>(s)].predict(t, model))
        for (int j = 0; j < kJointCount; ++j)
          if (model.valid.test(static_cast<std::size_t>(j))) out.set(static_cast<Joint>(j), model.positions.col(j));
    }
  }

  /// Feed detection d to slot s at time t: refiner, velocity, signature.
  void observe(int s, int d, Scalar t) noexcept {
    Subject& sub = slots_[static_cast<std::size_t>(s)];
    const Frame& m = det_[static_cast<std::size_t>(d)];
    const bool had = sub.frames_seen > 0;
    const Scalar dt = t - sub.last_seen;
    prev_ = sub.measured;
    sub.measured = m;
    sub.refine = refiners_[static_cast<std::size_t>(s)].update(t, m, sub.refined);
    if (!sub.refine.ok() || sub.refined.valid.none()) sub.refined = m;
    Vec3 a, b;
    if (had && dt > 0 && common_centre(prev_, sub.measured, a, b)) {
      Vec3 v = (b - a) / dt;
      const Scalar vmax = Scalar(params_.max_speed_mps);
      if (v.norm() > vmax) v *= vmax / v.norm();
      const Scalar alpha = Scalar(1) - std::exp(-dt / Scalar(params_.velocity_time_constant_s));
      sub.velocity += alpha * (v - sub.velocity);
    }
    sub.detection = d;
    sub.last_seen = t;
    ++sub.frames_seen;
    // Signature: the last kSignatureWindow measured lengths per limb; their median is refreshed
    // on every sample while the window fills and for a tentative track (whose decision needs
    // it), else every kSignatureRefresh samples (a per-person constant: 0.27 s old at most).
    Window& w = windows_[static_cast<std::size_t>(s)];
    const BodySignature<Scalar>& len = det_sig_[static_cast<std::size_t>(d)];
    for (int l = 0; l < kLimbCount; ++l) {
      const auto i = static_cast<std::size_t>(l);
      if (std::isfinite(len[i]) && len[i] > 0) {
        w.v[i][static_cast<std::size_t>(w.head[i])] = len[i];
        w.head[i] = (w.head[i] + 1) % Subject::kSignatureWindow;
        w.n[i] = std::min(w.n[i] + 1, Subject::kSignatureWindow);
      }
    }
    if (sub.status == SubjectStatus::tentative || sub.frames_seen <= Subject::kSignatureWindow ||
        sub.frames_seen % kSignatureRefresh == 0)
      refresh_signature(s);
  }

  void refresh_signature(int s) noexcept {
    Subject& sub = slots_[static_cast<std::size_t>(s)];
    const Window& w = windows_[static_cast<std::size_t>(s)];
    for (int l = 0; l < kLimbCount; ++l) {
      const auto i = static_cast<std::size_t>(l);
      if (w.n[i] < params_.min_signature_samples) {
        sub.signature[i] = std::numeric_limits<Scalar>::quiet_NaN();
        continue;
      }
      std::array<Scalar, Subject::kSignatureWindow> tmp = w.v[i];
      const auto n = static_cast<std::ptrdiff_t>(w.n[i]);
      std::nth_element(tmp.begin(), tmp.begin() + n / 2, tmp.begin() + n);
      sub.signature[i] = tmp[static_cast<std::size_t>(n / 2)];
    }
  }

  /// Remembered slot o takes over tentative slot s (same person back): o keeps its id,
  /// gets s's refiner state, pose and signature evidence; s is freed.
  void adopt(int o, int s, Scalar t) noexcept {
    Subject& old = slots_[static_cast<std::size_t>(o)];
    Subject& tent = slots_[static_cast<std::size_t>(s)];
    const int id = old.id;
    const Scalar first = old.first_seen;
    const int seen = old.frames_seen;
    old = tent;
    old.id = id;
    old.first_seen = first;
    old.frames_seen = seen + tent.frames_seen;
    old.status = SubjectStatus::re_entered;
    old.last_seen = t;
    std::swap(refiners_[static_cast<std::size_t>(o)], refiners_[static_cast<std::size_t>(s)]);
    // Merge the signature evidence: the tentative window's samples are the newest.
    Window& wo = windows_[static_cast<std::size_t>(o)];
    const Window& ws = windows_[static_cast<std::size_t>(s)];
    for (int l = 0; l < kLimbCount; ++l) {
      const auto i = static_cast<std::size_t>(l);
      for (int k = 0; k < ws.n[i]; ++k) {
        const int src = (ws.head[i] - ws.n[i] + k + 2 * Subject::kSignatureWindow) % Subject::kSignatureWindow;
        wo.v[i][static_cast<std::size_t>(wo.head[i])] = ws.v[i][static_cast<std::size_t>(src)];
        wo.head[i] = (wo.head[i] + 1) % Subject::kSignatureWindow;
        wo.n[i] = std::min(wo.n[i] + 1, Subject::kSignatureWindow);
      }
    }
    free_slot(s);
    refresh_signature(o);
  }

  void free_slot(int s) noexcept {
    slots_[static_cast<std::size_t>(s)] = Subject{};
    windows_[static_cast<std::size_t>(s)] = Window{};
  }

  /// Detection d lies within duplicate_m (cost) of a slot that already has a detection now: of its
  /// prediction (a matched slot) or of its measurement (a track started now).
  bool duplicate_of_seen(int d, const std::array<bool, kSlots>& taken) const noexcept {
    for (int s = 0; s < kSlots; ++s) {
      const Subject& sub = slots_[static_cast<std::size_t>(s)];
      if (!taken[static_cast<std::size_t>(s)] || sub.detection < 0) continue;
      const Frame& ref = sub.frames_seen > 1 ? pred_[static_cast<std::size_t>(s)] : sub.measured;
      Scalar c;
      if (pose_cost(det_[static_cast<std::size_t>(d)], ref, c) && c <= Scalar(params_.duplicate_m)) return true;
    }
    return false;
  }

  /// -1 when MaxSubjects people are already followed (seen, tentative or coasting); else an
  /// empty slot, else the dormant slot seen longest ago (its memory is forgotten).
  int free_slot_index(const std::array<bool, kSlots>& taken, Result& res) noexcept {
    int followed = 0;
    for (int s = 0; s < kSlots; ++s) {
      const SubjectStatus st = slots_[static_cast<std::size_t>(s)].status;
      followed += (st != SubjectStatus::empty && st != SubjectStatus::dormant) ? 1 : 0;
    }
    if (followed >= MaxSubjects) return -1;
    for (int s = 0; s < kSlots; ++s)
      if (!taken[static_cast<std::size_t>(s)] && slots_[static_cast<std::size_t>(s)].status == SubjectStatus::empty) return s;
    int oldest = -1;
    for (int s = 0; s < kSlots; ++s) {
      const Subject& sub = slots_[static_cast<std::size_t>(s)];
      if (taken[static_cast<std::size_t>(s)] || sub.status != SubjectStatus::dormant) continue;
      if (oldest < 0 || sub.last_seen < slots_[static_cast<std::size_t>(oldest)].last_seen) oldest = s;
    }
    if (oldest >= 0) ++res.forgotten;
    return oldest;
  }

  /// Exhaustive optimal assignment: most pairs, then least total cost. best_[d] = slot or -1.
  void assign(int nd) noexcept {
    best_.fill(-1);
    cur_.fill(-1);
    best_pairs_ = 0;
    best_cost_ = std::numeric_limits<Scalar>::infinity();
    search(0, nd, 0, Scalar(0), 0u);
  }
  void search(int d, int nd, int pairs, Scalar cost, unsigned used) noexcept {
    if (d == nd) {
      if (pairs > best_pairs_ || (pairs == best_pairs_ && cost < best_cost_)) best_pairs_ = pairs, best_cost_ = cost, best_ = cur_;
      return;
    }
    if (pairs + (nd - d) < best_pairs_) return;  // cannot beat the best pair count
    for (int s = 0; s < kSlots; ++s) {
      if ((used >> s) & 1u || !allowed_[idx(d, s)]) continue;
      cur_[static_cast<std::size_t>(d)] = s;
      search(d + 1, nd, pairs + 1, cost + cost_[idx(d, s)], used | (1u << s));
    }
    cur_[static_cast<std::size_t>(d)] = -1;
    search(d + 1, nd, pairs, cost, used);
  }

  Params params_;
  std::vector<Refiner> refiners_;  // kSlots, allocated once (a refiner is ~90 kB)
  std::array<Subject, kSlots> slots_{};
  std::array<Window, kSlots> windows_{};
  std::array<Frame, MaxSubjects> det_{};
  std::array<Frame, kSlots> pred_{};
  std::array<BodySignature<Scalar>, MaxSubjects> det_sig_{};
  std::array<bool, MaxSubjects * kSlots> allowed_{};
  std::array<Scalar, MaxSubjects * kSlots> cost_{}, pos_cost_{}, sig_cost_{};
  std::array<int, MaxSubjects> best_{}, cur_{};
  int best_pairs_ = 0;
  Scalar best_cost_ = 0;
  Frame prev_;
  int next_id_ = 0;
  bool has_time_ = false;
  Scalar last_time_ = 0;
};

}  // namespace act::refinement
