// SubjectTracker on the real salsa couple (CMU 60_01 lead + 61_01 follow: one take, one
// capture frame, 18.7 s; the dancers turn around each other and swap sides several times,
// pelvis distance 0.44 - 2.1 m). Both skeletons are given UNLABELLED, in a shuffled order,
// every frame at 30 Hz; the identity each dancer got first must be the one it has on every
// frame. Clean and through the stereo noise model (act/sim/stereo_noise.hpp) from a fixed
// camera 5 m away; the follow out of view for 3 s and back; the lead gone for good.
#include <act/mocap/load.hpp>
#include <act/mocap/resample.hpp>
#include <act/refinement/subject_tracker.hpp>
#include <act/sim/stereo_noise.hpp>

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

struct Stats {
  int frames = 0;          // frames with both dancers given
  int switches = 0;        // detections that got the other dancer's id (a swap: the error that matters)
  int fragments = 0;       // times a dancer's id changed to a fresh one (a re-entry not recognised)
  int unlabelled = 0;      // detections of a dancer without an id (tentative, dropped)
  int back_after = -1;     // frames from re-entry to the old id (-1: never)
  int new_ids = 0;         // ids given in all
};

/// Another person dancing the same steps: the body scaled by `s` about the pelvis (every limb s times as long).
Frame scaled(const Frame& f, double s) {
  Frame out = f;
  const Eigen::Vector3d hip = f.position(act::Joint::hip);
  for (int j = 0; j < act::kJointCount; ++j)
    if (f.valid.test(static_cast<std::size_t>(j))) out.positions.col(j) = hip + s * (f.positions.col(j) - hip);
  return out;
}

/// hide_follow: [t0, t1) without the follow; lead_until: no lead from then on.
Stats run(const Seq& lead, const Seq& follow, bool noisy, double t0 = -1, double t1 = -1, double lead_until = 1e9,
          std::uint64_t seed = 7, double camera_distance = 5.0, double impostor_scale = 1.0,
          const act::refinement::SubjectTrackerParams& p = {}) {
  Tracker tracker(p);
  act::sim::StereoNoiseParams np;
  np.seed = seed;
  act::sim::StereoNoise<double> noise_a({}, np);
  np.seed = seed + 1000;
  act::sim::StereoNoise<double> noise_b({}, np);
  const auto cam = act::CameraPose<double>::look_at({0.3, 0.2 - camera_distance, 1.6}, {0.3, 0.2, 1.0});
  std::uint64_t rng = 99 + seed;
  Stats st;
  int id[2] = {-1, -1};
  const std::size_t n = std::min(lead.size(), follow.size());
  for (std::size_t k = 0; k < n; ++k) {
    const double t = lead.times[k];
    Frame f[2] = {lead.frames[k], follow.frames[k]};
    if (t1 > 0 && t >= t1 && impostor_scale != 1.0) f[1] = scaled(follow.frames[k], impostor_scale);
    const Frame truth_b = f[1];
    if (noisy) {
      noise_a.measure(cam, lead.frames[k], f[0]);
      noise_b.measure(cam, truth_b, f[1]);
    }
    const bool show[2] = {t < lead_until, !(t >= t0 && t < t1)};
    int order[2] = {0, 1};
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    if ((rng >> 33) & 1u) std::swap(order[0], order[1]);
    Tracker::Input in;
    int who[2] = {-1, -1};
    for (int i : order)
      if (show[i]) who[in.count] = i, in.push(f[i]);
    const auto r = tracker.update(t, in);
    ACT_CHECK(r.ok());
    st.frames += show[0] && show[1];
    for (int d = 0; d < r.detections; ++d) {
      const int s = r.slot[static_cast<std::size_t>(d)];
      const int got = s < 0 ? -1 : tracker.subjects()[static_cast<std::size_t>(s)].id;
      const int i = who[d];
      if (r.outcome[static_cast<std::size_t>(d)] == DetectionOutcome::new_subject) ++st.new_ids;
      if (got < 0) {
        ++st.unlabelled;
        continue;
      }
      if (id[i] < 0) id[i] = got;
      if (got == id[1 - i]) ++st.switches;
      else if (got != id[i]) ++st.fragments, id[i] = got;
      if (i == 1 && t1 > 0 && t >= t1 && st.back_after < 0 && st.fragments == 0 && got == id[1])
        st.back_after = static_cast<int>(std::lround((t - t1) * 30)) + 1;
    }
  }
  return st;
}

}  // namespace

int main() {
  const auto dir = act::test::data_dir("ACT_MOCAP_DIR");
  const Seq lead = act::mocap::resample(act::mocap::load_clip(dir / "60_01.amc"), 30.0);
  const Seq follow = act::mocap::resample(act::mocap::load_clip(dir / "61_01.amc"), 30.0);
  ACT_CHECK(lead.size() > 500 && follow.size() == lead.size());

  // Body signatures: the two dancers differ by 2.7 cm (median over the 12 limbs).
  const double sig = act::refinement::signature_distance(act::refinement::limb_signature(lead.frames[0]),
                                                         act::refinement::limb_signature(follow.frames[0]), 6);
  std::printf("salsa: %zu frames at 30 Hz; lead vs follow body signature %.4f m\n", lead.size(), sig);
  ACT_CHECK(sig > 0.02);

  // The whole take, unlabelled and shuffled: no switch, both labelled on every frame but the first.
  Stats s = run(lead, follow, false);
  std::printf("whole take, clean: %d switches, %d unlabelled detections, %d ids\n", s.switches, s.unlabelled, s.new_ids);
  ACT_CHECK(s.switches == 0 && s.fragments == 0 && s.new_ids == 2 && s.unlabelled == 0);
  s = run(lead, follow, true);
  std::printf("whole take, stereo noise (camera 5 m away): %d switches, %d unlabelled, %d ids\n", s.switches, s.unlabelled,
              s.new_ids);
  ACT_CHECK(s.switches == 0 && s.new_ids == 2 && s.unlabelled == 0);

  // The follow out of view for 3 s (longer than coast_time_s): back with her id, by body proportions.
  s = run(lead, follow, false, 8.0, 11.0);
  std::printf("follow hidden 8 - 11 s, clean: %d switches, back with her id after %d frame(s), %d ids\n", s.switches,
              s.back_after, s.new_ids);
  ACT_CHECK(s.switches == 0 && s.back_after >= 1 && s.back_after <= 30 && s.new_ids == 2);
  s = run(lead, follow, true, 8.0, 11.0);
  std::printf("follow hidden 8 - 11 s, stereo noise: %d switches, back with her id after %d frame(s), %d ids\n", s.switches,
              s.back_after, s.new_ids);
  ACT_CHECK(s.switches == 0 && (s.back_after > 0) != (s.fragments == 1));
  // Short occlusion (0.6 s): back by position at once.
  s = run(lead, follow, true, 8.0, 8.6);
  std::printf("follow hidden 8 - 8.6 s, stereo noise: %d switches, back after %d frame(s)\n", s.switches, s.back_after);
  ACT_CHECK(s.switches == 0 && s.back_after == 1 && s.new_ids == 2);

  // Over 20 noise seeds and two camera distances: identity switches on the whole take, and how
  // often a 3 s absence ends with the old id (else a new one; a wrong old id is a switch).
  for (double dist : {3.0, 5.0}) {
    int sw = 0, sw_hidden = 0, back = 0, extra_ids = 0, runs = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed, ++runs) {
      const Stats w = run(lead, follow, true, -1, -1, 1e9, seed, dist);
      sw += w.switches + w.fragments;  // no occlusion: any id change is an error
      const Stats h = run(lead, follow, true, 8.0, 11.0, 1e9, seed, dist);
      sw_hidden += h.switches;
      back += h.back_after > 0;
      extra_ids += h.new_ids - 2;
    }
    std::printf("stereo noise, camera %.0f m, %d seeds: whole take %d switches; follow hidden 3 s: %d switches, back with "
                "her id in %d runs, %d new ids instead\n", dist, runs, sw, sw_hidden, back, extra_ids);
    ACT_CHECK(sw == 0 && sw_hidden == 0);
    ACT_CHECK(back + extra_ids == runs);  // every re-entry is either the old id or an honest new one
    if (dist < 4) ACT_CHECK(back == runs);
  }

  // An impostor: the follow hidden at 8 s and, at 11 s, someone 8 % larger dancing her steps
  // where she would be. A new id, not hers (clean; and through the noise, 20 seeds per distance).
  s = run(lead, follow, false, 8.0, 11.0, 1e9, 7, 5.0, 1.08);
  std::printf("impostor (8 %% larger) at the follow's place, clean: got her id %s, %d ids\n", s.back_after > 0 ? "YES" : "no",
              s.new_ids);
  ACT_CHECK(s.back_after < 0 && s.new_ids == 3);
  for (double dist : {3.0, 5.0}) {
    int stolen = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed)
      stolen += run(lead, follow, true, 8.0, 11.0, 1e9, seed, dist, 1.08).back_after > 0;
    std::printf("impostor, stereo noise, camera %.0f m, 20 seeds: took the follow's id in %d runs\n", dist, stolen);
    ACT_CHECK(stolen <= (dist < 4 ? 0 : 2));  // measured 0 and 1 (2026-12-21)
  }

  // The lead gone for good at 10 s: the follow keeps her id on every frame.
  s = run(lead, follow, true, -1, -1, 10.0);
  std::printf("lead gone at 10 s, stereo noise: %d switches, %d unlabelled\n", s.switches, s.unlabelled);
  ACT_CHECK(s.switches == 0 && s.unlabelled == 0);
  return act::test::finish();
}
