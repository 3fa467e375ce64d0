// SubjectTracker (issue 14 item 1) on constructed subjects: two walkers crossing paths (same
// body, then different bodies), one leaving the view and coming back (short: by position;
// long: by body proportions), one leaving for good, NaN and missing joints, a third person,
// capacity overflow, one refiner per subject (bit-identical to a refiner of its own), bad
// parameters, bad times, and no allocation per frame. Detections are given in a shuffled
// order every frame: the tracker never sees who is who.
#include <act/mocap/resample.hpp>
#include <act/mocap/synthetic.hpp>
#include <act/refinement/subject_tracker.hpp>

#include "alloc_counter.hpp"
#include "check.hpp"

#include <cstdint>
#include <cstdio>
#include <vector>

namespace {

using act::refinement::DetectionOutcome;
using act::refinement::SubjectStatus;
using Seq = act::SkeletonSequence<double>;
using Frame = act::SkeletonFrame<double>;
using Tracker = act::refinement::SubjectTracker<double, 4>;

constexpr double kRate = 30;

/// The synthetic walker at 30 Hz with a body scaled by `scale` (every length).
Seq walker(double scale, double duration = 16) {
  act::mocap::SyntheticParams p;
  p.duration_s = duration;
  auto& b = p.body;
  for (double* v : {&b.hip_half_width, &b.hip_drop, &b.thigh, &b.shin, &b.ankle_height, &b.shoulder_half_width, &b.torso,
                    &b.upper_arm, &b.forearm, &b.head_top})
    *v *= scale;
  return act::mocap::resample(act::mocap::synthetic_clip(p), kRate);
}

/// Rigid motion of a whole sequence in the ground plane: rotate by yaw about z, then shift.
Seq moved(const Seq& s, double yaw, const Eigen::Vector3d& shift) {
  Seq out = s;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (auto& f : out.frames)
    for (int j = 0; j < act::kJointCount; ++j)
      if (f.valid.test(static_cast<std::size_t>(j))) f.positions.col(j) = R * f.positions.col(j) + shift;
  return out;
}

/// Two walkers on crossing paths: A heads east, B west, point-symmetric about a centre that
/// A's pelvis passes at t_cross, offset sideways by `miss` metres (pelvis distance 2 miss then).
std::pair<Seq, Seq> crossing(double scale_b, double miss, double t_cross = 5) {
  const Seq a0 = walker(1.0), b0 = walker(scale_b);
  const Seq a = moved(a0, -act::frames::pi<double>() / 2, {-6, 0, 0});
  const auto k = static_cast<std::size_t>(t_cross * kRate);
  Eigen::Vector3d c = a.frames[k].position(act::Joint::hip);
  c.z() = 0;
  c.y() += miss;
  // B = point reflection of B's own walk through c: rotate by +90 deg and place at 2 c - A's start.
  Seq b = moved(b0, act::frames::pi<double>() / 2, {6 + 2 * c.x(), 2 * c.y(), 0});
  return {a, b};
}

struct Lcg {  // deterministic shuffling of the detection order
  std::uint64_t s = 12345;
  bool bit() { return ((s = s * 6364136223846793005ULL + 1442695040888963407ULL) >> 33) & 1u; }
};

/// Feeds the sequences (nullptr frames = not in view) and counts identity switches: the
/// id each truth index got first must be the one it gets on every later frame.
struct Run {
  Tracker tracker;
  std::vector<int> truth_id;  // per truth subject, -1 until first id
  int switches = 0, frames_seen_with_id = 0;
  Lcg rng;
  explicit Run(int n, const act::refinement::SubjectTrackerParams& p = {}) : tracker(p), truth_id(static_cast<std::size_t>(n), -1) {}

  // visible[i]: give subject i's frame (possibly altered) this frame.
  Tracker::Result step(double t, const std::vector<const Frame*>& frames) {
    Tracker::Input in;
    std::vector<int> order;
    for (int i = 0; i < static_cast<int>(frames.size()); ++i)
      if (frames[static_cast<std::size_t>(i)] != nullptr) order.push_back(i);
    if (order.size() >= 2 && rng.bit()) std::swap(order[0], order[1]);
    if (order.size() >= 3 && rng.bit()) std::swap(order[1], order[2]);
    for (int i : order) in.push(*frames[static_cast<std::size_t>(i)]);
    const auto r = tracker.update(t, in);
    for (int d = 0; d < r.detections; ++d) {
      const int slot = r.slot[static_cast<std::size_t>(d)];
      if (slot < 0) continue;
      const int id = tracker.subjects()[static_cast<std::size_t>(slot)].id;
      if (id < 0) continue;
      int& want = truth_id[static_cast<std::size_t>(order[static_cast<std::size_t>(d)])];
      if (want < 0) want = id;
      else if (want != id) ++switches;
      ++frames_seen_with_id;
    }
    return r;
  }
};

void test_crossing(double scale_b, const char* what) {
  const auto [a, b] = crossing(scale_b, 0.2);
  const std::size_t n = std::min(a.size(), b.size());
  double closest = 1e9;
  Run run(2);
  for (std::size_t k = 0; k < n; ++k) {
    closest = std::min(closest, (a.frames[k].position(act::Joint::hip) - b.frames[k].position(act::Joint::hip)).norm());
    const auto r = run.step(a.times[k], {&a.frames[k], &b.frames[k]});
    ACT_CHECK(r.ok());
    if (k > 0) ACT_CHECK(r.visible == 2);
  }
  std::printf("crossing (%s): %zu frames, closest pelvis distance %.2f m, identity switches %d\n", what, n, closest, run.switches);
  ACT_CHECK(closest < 0.5);  // the paths really cross
  ACT_CHECK(run.switches == 0);
  ACT_CHECK(run.truth_id[0] >= 0 && run.truth_id[1] >= 0 && run.truth_id[0] != run.truth_id[1]);
}

/// B out of view over [t0, t1); checks B comes back with its id, and how.
void test_reentry(double t0, double t1, DetectionOutcome expected_way) {
  const auto [a, b] = crossing(1.1, 0.3);
  Run run(2);
  const std::size_t n = std::min(a.size(), b.size());
  bool back = false;
  int frames_to_id = -1;
  DetectionOutcome how = DetectionOutcome::not_processed;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = a.times[k];
    const bool hidden = t >= t0 && t < t1;
    const auto r = run.step(t, {&a.frames[k], hidden ? nullptr : &b.frames[k]});
    if (hidden) {
      ACT_CHECK(r.visible == 1);
      const auto* sb = run.tracker.find(run.truth_id[1]);
      ACT_CHECK(sb != nullptr && !sb->visible());
    }
    if (!hidden && t >= t1 && !back) {
      for (int d = 0; d < r.detections; ++d)
        if (r.outcome[static_cast<std::size_t>(d)] == DetectionOutcome::re_identified ||
            (r.outcome[static_cast<std::size_t>(d)] == DetectionOutcome::matched &&
             run.tracker.subjects()[static_cast<std::size_t>(r.slot[static_cast<std::size_t>(d)])].status ==
                 SubjectStatus::re_entered))
          how = r.outcome[static_cast<std::size_t>(d)];
      const auto* sb = run.tracker.find(run.truth_id[1]);
      if (sb != nullptr && sb->visible()) back = true, frames_to_id = static_cast<int>(std::lround((t - t1) * kRate)) + 1;
      ACT_CHECK(r.new_subjects == 0);  // never a new id for B
    }
  }
  std::printf("B out of view %.1f s (%.1f - %.1f s): back with its id %s after %d frame(s) (%s), switches %d\n", t1 - t0, t0,
              t1, back ? "yes" : "NO", frames_to_id, std::string(act::refinement::to_string(how)).c_str(), run.switches);
  ACT_CHECK(back);
  ACT_CHECK(how == expected_way);
  ACT_CHECK(run.switches == 0);
  ACT_CHECK(frames_to_id >= 1 && frames_to_id <= run.tracker.params().confirm_frames);
}

void test_leaves_for_good() {
  const auto [a, b] = crossing(1.1, 0.3);
  Run run(2);
  const std::size_t n = std::min(a.size(), b.size());
  const double t_leave = 8;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = a.times[k];
    const auto r = run.step(t, {&a.frames[k], t < t_leave ? &b.frames[k] : nullptr});
    if (t >= t_leave) {
      const auto* sa = run.tracker.find(run.truth_id[0]);
      ACT_CHECK(sa != nullptr && sa->status == SubjectStatus::tracked);
      const bool coasting = t - t_leave < run.tracker.params().coast_time_s - 1e-9;
      ACT_CHECK(r.subject_count() == (coasting ? 2 : 1));
      // A's refined pose follows A.
      if (sa != nullptr) ACT_CHECK(act::mean_joint_distance(sa->refined, a.frames[k]) < 0.02);
    }
  }
  const auto* sb = run.tracker.find(run.truth_id[1]);
  ACT_CHECK(sb != nullptr && sb->status == SubjectStatus::dormant);  // remembered (memory_time_s = 60 s)
  ACT_CHECK(run.switches == 0);
  std::printf("B left at %.0f s for good: A tracked on every frame, switches %d\n", t_leave, run.switches);
}

void test_bad_joints() {
  const auto [a, b] = crossing(1.1, 0.2);
  Run run(3);
  const std::size_t n = std::min(a.size(), b.size());
  int dropped = 0;
  for (std::size_t k = 0; k < n; ++k) {
    Frame fa = a.frames[k], fb = b.frames[k], junk = b.frames[k];
    // A: a NaN flagged valid, and the legs missing every 3rd frame; B: the arms NaN, flagged valid.
    fa.positions(0, act::index(act::Joint::head)) = std::numeric_limits<double>::quiet_NaN();
    if (k % 3 == 0)
      for (auto j : {act::Joint::left_knee, act::Joint::right_knee, act::Joint::left_foot, act::Joint::right_foot}) fa.invalidate(j);
    for (auto j : {act::Joint::left_elbow, act::Joint::left_hand, act::Joint::right_elbow})
      fb.positions.col(act::index(j)).setConstant(std::numeric_limits<double>::quiet_NaN());
    // A third "detection" with two joints: ignored, reported.
    junk.valid.reset();
    junk.valid.set(0), junk.valid.set(1);
    const auto r = run.step(a.times[k], {&fa, &fb, &junk});
    for (int d = 0; d < r.detections; ++d) dropped += r.outcome[static_cast<std::size_t>(d)] == DetectionOutcome::dropped_too_few_joints;
    ACT_CHECK(r.dropped == 1);
    const auto* sa = run.tracker.find(run.truth_id[0]);
    if (sa != nullptr) ACT_CHECK(sa->refined.positions.allFinite() || !sa->refined.all_valid());
  }
  std::printf("NaN / missing joints: switches %d, %d too-few-joint detections dropped\n", run.switches, dropped);
  ACT_CHECK(run.switches == 0);
  ACT_CHECK(dropped == static_cast<int>(n));
  ACT_CHECK(run.truth_id[2] == -1);
}

void test_split_body() {
  // OpenPose sometimes splits one body into two partial people: every 5th frame A also comes as
  // a second detection with its legs only (2 cm off). Not a new person, and A keeps its id.
  const auto [a, b] = crossing(1.1, 0.3);
  Run run(3);
  int dup = 0, news = 0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    Frame legs;
    for (auto j : {act::Joint::hip, act::Joint::left_knee, act::Joint::right_knee, act::Joint::left_foot, act::Joint::right_foot})
      legs.set(j, a.frames[k].position(j) + Eigen::Vector3d(0.02, 0, 0));
    const auto r = run.step(a.times[k], {&a.frames[k], &b.frames[k], k % 5 == 4 ? &legs : nullptr});
    for (int d = 0; d < r.detections; ++d) {
      dup += r.outcome[static_cast<std::size_t>(d)] == DetectionOutcome::dropped_duplicate;
      news += r.outcome[static_cast<std::size_t>(d)] == DetectionOutcome::new_subject;
    }
  }
  std::printf("split body: %d partial copies dropped as duplicates, %d new ids, switches %d\n", dup, news, run.switches);
  ACT_CHECK(dup == static_cast<int>(std::min(a.size(), b.size()) / 5));
  ACT_CHECK(news == 2 && run.switches == 0 && run.truth_id[2] == -1);
}

void test_third_person() {
  const auto [a, b] = crossing(1.1, 0.3);
  const Seq c = moved(walker(0.92), 0, {0.5, -8, 0});  // walks north from the south
  Run run(3);
  const std::size_t n = std::min({a.size(), b.size(), c.size()});
  const double t_in = 6;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = a.times[k];
    const auto r = run.step(t, {&a.frames[k], &b.frames[k], t >= t_in ? &c.frames[k] : nullptr});
    if (t >= t_in && t < t_in + 0.01) {
      int news = 0;
      for (int d = 0; d < r.detections; ++d) news += r.outcome[static_cast<std::size_t>(d)] == DetectionOutcome::new_subject;
      ACT_CHECK(news == 1);  // nobody remembered could be C: a new id at once
    }
    if (t >= t_in) ACT_CHECK(r.subject_count() == 3);
  }
  std::printf("third person at %.0f s: ids %d %d %d, switches %d\n", t_in, run.truth_id[0], run.truth_id[1], run.truth_id[2],
              run.switches);
  ACT_CHECK(run.switches == 0);
  ACT_CHECK(run.truth_id[2] >= 0 && run.truth_id[2] != run.truth_id[0] && run.truth_id[2] != run.truth_id[1]);
}

void test_capacity() {
  // Capacity 2: a third detection is refused by Detections::push and reported.
  const auto [a, b] = crossing(1.1, 0.3);
  const Seq c = moved(walker(0.92), 0, {0.5, -8, 0});
  act::refinement::SubjectTracker<double, 2> tr;
  act::refinement::Detections<double, 2> in;
  int overflow = 0, no_slot = 0;
  int id_c = -1;
  const std::size_t n = std::min({a.size(), b.size(), c.size()});
  for (std::size_t k = 0; k < n; ++k) {
    const double t = a.times[k];
    in.clear();
    in.push(a.frames[k]);
    if (t < 6) in.push(b.frames[k]);  // B leaves at 6 s
    const bool pushed = in.push(c.frames[k]);
    const auto r = tr.update(t, in);
    ACT_CHECK(r.ok());
    if (t < 6) {
      ACT_CHECK(!pushed && r.dropped_overflow == 1 && r.dropped == 1);
      overflow += r.dropped_overflow;
    } else if (t < 6 + tr.params().coast_time_s - 1e-9) {
      // B coasts: two people followed already, C has no slot.
      ACT_CHECK(pushed && r.outcome[1] == DetectionOutcome::dropped_no_free_slot);
      no_slot += r.outcome[1] == DetectionOutcome::dropped_no_free_slot;
    } else if (id_c < 0 && r.slot[1] >= 0) {
      id_c = tr.subjects()[static_cast<std::size_t>(r.slot[1])].id;
    }
  }
  std::printf("capacity 2: %d overflow detections, %d without a slot while B coasted, C's id %d\n", overflow, no_slot, id_c);
  ACT_CHECK(overflow == 180);
  ACT_CHECK(no_slot > 0);
  ACT_CHECK(id_c == 2);
}

void test_one_refiner_per_subject() {
  const auto [a, b] = crossing(1.1, 0.3);
  Run run(2);
  act::refinement::PolynomialRefiner<double> ra, rb;
  Frame outa, outb, pa, pb, qa;
  double worst = 0;
  const double dt = 1 / kRate;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    run.step(a.times[k], {&a.frames[k], &b.frames[k]});
    ra.update(a.times[k], a.frames[k], outa);
    rb.update(a.times[k], b.frames[k], outb);
    const auto* sa = run.tracker.find(run.truth_id[0]);
    const auto* sb = run.tracker.find(run.truth_id[1]);
    ACT_CHECK(sa != nullptr && sb != nullptr);
    if (sa == nullptr || sb == nullptr) return;
    worst = std::max({worst, (sa->refined.positions - outa.positions).cwiseAbs().maxCoeff(),
                      (sb->refined.positions - outb.positions).cwiseAbs().maxCoeff()});
    ra.predict(a.times[k] + dt, pa);
    ACT_CHECK(run.tracker.predict(run.truth_id[0], a.times[k] + dt, qa));
    worst = std::max(worst, (qa.positions - pa.positions).cwiseAbs().maxCoeff());
  }
  std::printf("one refiner per subject: largest difference to a refiner of its own %.3g m\n", worst);
  ACT_CHECK(worst == 0.0);
}

void test_errors_and_allocation() {
  act::refinement::SubjectTrackerParams p;
  p.gate_base_m = 0;
  ACT_CHECK_THROWS(Tracker{p}, act::InvalidParameter, "gate_base_m");
  p = {};
  p.memory_time_s = 0.5;
  ACT_CHECK_THROWS(Tracker{p}, act::InvalidParameter, "memory_time_s");
  p = {};
  p.confirm_frames = 0;
  ACT_CHECK_THROWS(Tracker{p}, act::InvalidParameter, "confirm_frames");
  p = {};
  p.refiner.voter.threshold = -1;
  ACT_CHECK_THROWS(Tracker{p}, act::InvalidParameter, "threshold");

  const auto [a, b] = crossing(1.1, 0.3);
  const Seq c = moved(walker(0.92), 0, {0.5, -8, 0});
  Tracker tr;
  Tracker::Input in;
  in.push(a.frames[0]);
  ACT_CHECK(tr.update(1.0, in).ok());
  ACT_CHECK(tr.update(1.0, in).code == act::refinement::TrackCode::rejected_out_of_order_time);
  ACT_CHECK(tr.update(std::numeric_limits<double>::quiet_NaN(), in).code == act::refinement::TrackCode::rejected_non_finite_time);
  ACT_CHECK(tr.update(0.5, in).outcome[0] == DetectionOutcome::not_processed);
  ACT_CHECK(act::refinement::to_string(SubjectStatus::re_entered) == "re_entered");
  {  // float compiles and tracks
    act::refinement::SubjectTracker<float, 2> ft;
    act::refinement::Detections<float, 2> fin;
    int seen = 0;
    for (std::size_t k = 0; k < 30; ++k) {
      fin.clear();
      fin.push(a.frames[k].cast<float>());
      fin.push(b.frames[k].cast<float>());
      const auto r = ft.update(static_cast<float>(a.times[k]), fin);
      seen += r.visible;
    }
    ACT_CHECK(seen == 60 && ft.subject_count() == 2);
  }
  ACT_CHECK(act::refinement::to_string(DetectionOutcome::dropped_no_free_slot) == "dropped_no_free_slot");

  // No allocation per frame, through every path: crossing, B out and back (re-identified),
  // C new, a junk detection, an empty frame.
  tr.reset();
  const long before = act::test::allocations();
  int reid = 0, news = 0;
  for (std::size_t k = 0; k < std::min({a.size(), b.size(), c.size()}); ++k) {
    const double t = a.times[k];
    in.clear();
    if (k == 100) {
      const bool ok = tr.update(t, in).ok();  // (ACT_CHECK of a long expression allocates its text)
      ACT_CHECK(ok);
      continue;
    }
    in.push(a.frames[k]);
    if (t < 7 || t > 10) in.push(b.frames[k]);
    if (t > 12) in.push(c.frames[k]);
    Frame junk;
    junk.set(act::Joint::hip, {0, 0, 1});
    in.push(junk);
    const auto r = tr.update(t, in);
    for (int d = 0; d < r.detections; ++d) {
      reid += r.outcome[static_cast<std::size_t>(d)] == DetectionOutcome::re_identified;
      news += r.outcome[static_cast<std::size_t>(d)] == DetectionOutcome::new_subject;
    }
    Frame pred;
    tr.predict(0, t + 1 / kRate, pred);
  }
  const long used = act::test::allocations() - before;
  std::printf("allocation run: %d re-identified, %d new ids, %ld allocations\n", reid, news, used);
  ACT_CHECK(used == 0);
  ACT_CHECK(reid == 1 && news == 3);
}

}  // namespace

int main() {
  test_crossing(1.0, "same body: position only");
  test_crossing(1.1, "B 10 % larger");
  test_reentry(8.0, 8.8, DetectionOutcome::matched);    // < coast_time_s: back by position, at once
  test_reentry(8.0, 11.0, DetectionOutcome::re_identified);  // > coast_time_s: back by body proportions
  test_leaves_for_good();
  test_bad_joints();
  test_split_body();
  test_third_person();
  test_capacity();
  test_one_refiner_per_subject();
  test_errors_and_allocation();
  return act::test::finish();
}
