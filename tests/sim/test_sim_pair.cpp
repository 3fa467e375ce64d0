// Filming the CMU salsa couple (issue 14's acceptance), ACT_MOCAP_DIR: 60_01 (lead) and 61_01
// (follow), the same take in the same capture frame, replayed together at 25 Hz with perfect
// perception from act_sim's start (4 m in front of the lead, 1.5 m above its centre):
//  * ACT aimed at the lead, the partner unknown to it: it enters the partner's 2 m sphere;
//  * with the partner known (ACT aimed at the lead with the partner an obstacle, ACT filming
//    the pair, Active Track on the pair's centroid) nobody comes within 2 m of either dancer;
//  * the group mode: both dancers fully in frame on >= 95 % of the frames, and a mutual
//    occlusion lower than Active Track's and than single-subject ACT's (either variant).
// The same numbers as `act_sim --clip 60_01 --partner 61_01` (docs/results.md).
// Identity from the tracker (`--perception stereo`): both measured skeletons with act_sim's stereo
// noise, unlabelled, in an order shuffled per frame, through the SubjectTracker
// (TrackedGroupActSystem): no identity switch, the filmed person the lead (the one the start
// faces), the same flight as with the truth's labels, and the acceptance above still holds.
#include <act/mocap/load.hpp>
#include <act/mocap/resample.hpp>
#include <act/sim/group_systems.hpp>
#include <act/viewpoint/body_model.hpp>
#include <act/viewpoint/group_view.hpp>
#include <act/viewpoint/metrics.hpp>

#include "check.hpp"

#include <cstdio>

namespace sim = act::sim;
namespace cine = act::cinematographer;

namespace {
bool axis_of(const act::SkeletonFrame<double>& f, Eigen::Vector3d& a) {
  const auto d = act::viewpoint::compute_view_descriptor(f);
  if (!d.ok()) return false;
  a = d.best_view_axis();
  return true;
}
bool group_view_of(const act::SkeletonFrame<double>& a, const act::SkeletonFrame<double>& b, Eigen::Vector3d& centre,
                   Eigen::Vector3d& direction) {
  act::viewpoint::GroupViewParams<double> gp;
  gp.max_step = gp.max_turn = act::frames::pi<double>();
  act::viewpoint::GroupViewSelector<double, 2> sel(gp);
  act::viewpoint::GroupPoses<double, 2> P;
  P.pose = {&a, &b};
  P.count = 2;
  Eigen::Vector3d c;
  if (!act::centroid(a, c)) return false;
  const auto g = sel.update(P, 0.0, act::CameraPose<double>{Eigen::Vector3d(c + Eigen::Vector3d(5, 0, 1)), 0, 0});
  if (g.subjects < 2 || g.view.descriptor_status != act::viewpoint::DescriptorStatus::ok) return false;
  centre = g.view.subject_centre;
  direction = g.view.best_view;
  return true;
}
double occlusion_of(const act::SkeletonFrame<double>& a, const act::SkeletonFrame<double>& b, const Eigen::Vector3d& eye) {
  return act::viewpoint::mutual_occlusion(a, b, eye);
}

void print(const sim::ClipSummary& s) {
  const auto& P = s.pair;
  std::printf("%-12s frames %ld  both in frame %5.1f%%  occlusion %.3f (%4.1f%% of frames)  group view within 30 %5.1f%%  "
              "min distance lead %.2f m  follow %.2f m  frames < 2 m: %ld / %ld\n",
              s.system.c_str(), s.frames, 100 * P.fraction_both_in_frame, P.mean_occlusion, 100 * P.fraction_occluded,
              100 * P.group_angles.fraction_within_30(), s.min_distance_m, P.min_partner_distance_m, P.frames_lead_within_radius,
              P.frames_partner_within_radius);
}
}  // namespace

int main() {
  const auto dir = act::test::data_dir("ACT_MOCAP_DIR");
  const sim::ClipReplay lead(act::mocap::resample(act::mocap::load_clip(dir / "60_01.amc"), 25.0));
  const sim::ClipReplay follow(act::mocap::resample(act::mocap::load_clip(dir / "61_01.amc"), 25.0));
  ACT_CHECK(lead.size() == follow.size());
  sim::SimParams sp;
  sp.best_view_axis = &axis_of;
  sp.group_best_view = &group_view_of;
  sp.mutual_occlusion = &occlusion_of;
  sim::PerfectPerception p1, p2;
  const sim::Partner partner{&follow, &p2};

  sim::ActSystem<> act_alone;
  const auto alone = sim::simulate<sim::Segment>(lead, act_alone, p1, sp, "60_01", "act").summary;
  cine::GroupCinematographerParams<double> tp;
  tp.mode = cine::GroupMode::target;
  sim::GroupActSystem act_target(tp);
  const auto target = sim::simulate<sim::Segment>(lead, act_target, p1, sp, "60_01", "act-target", partner).summary;
  cine::GroupCinematographerParams<double> gp;
  gp.mode = cine::GroupMode::group;
  sim::GroupActSystem act_group(gp);
  const auto group = sim::simulate<sim::Segment>(lead, act_group, p1, sp, "60_01", "act-group", partner).summary;
  sim::PairActiveTrackSystem at;
  at.set_first_poses(lead.frame(0), follow.frame(0));
  const auto track = sim::simulate<sim::Segment>(lead, at, p1, sp, "60_01", "activetrack", partner).summary;
  // ACT aimed at the lead, the partner unknown, scored on the pair too (the simulator measures the partner anyway).
  sim::ActSystem<> act_alone2;
  const auto alone_pair = sim::simulate<sim::Segment>(lead, act_alone2, p1, sp, "60_01", "act", partner).summary;
  for (const auto* s : {&alone_pair, &target, &group, &track}) print(*s);

  // The partner is never handed to ACT alone: its flight is the single-subject run, unchanged.
  ACT_CHECK(alone_pair.min_distance_m == alone.min_distance_m && alone_pair.replans == alone.replans &&
            alone_pair.angles.counts == alone.angles.counts);
  // Unknown, the partner is flown into: within the 2 m sphere (the issue measured ~1.0 m with an earlier loop).
  ACT_CHECK(alone_pair.pair.min_partner_distance_m < 2.0);
  ACT_CHECK(alone_pair.pair.frames_partner_within_radius > 0);
  // Known, nobody comes within 2 m of either dancer (continuous-time check on the flown path).
  for (const auto* s : {&target, &group, &track}) {
    ACT_CHECK(s->min_distance_m >= 2.0);
    ACT_CHECK(s->pair.min_partner_distance_m >= 2.0);
    ACT_CHECK(s->pair.frames_lead_within_radius == 0 && s->pair.frames_partner_within_radius == 0);
    ACT_CHECK(s->speed_violations == 0 && s->acceleration_violations == 0);
    ACT_CHECK(s->max_continuity_error_position <= 1e-9);
  }
  // The group mode: both in frame, and less occlusion than every single-subject way of filming.
  ACT_CHECK(group.pair.fraction_both_in_frame >= 0.95);
  ACT_CHECK(group.pair.mean_occlusion < track.pair.mean_occlusion);
  ACT_CHECK(group.pair.mean_occlusion < alone_pair.pair.mean_occlusion);
  ACT_CHECK(group.pair.mean_occlusion < target.pair.mean_occlusion);
  ACT_CHECK(group.pair.group_angles.fraction_within_30() > track.pair.group_angles.fraction_within_30());

  // --perception stereo: identity from the tracker (act_sim's seeds: the lead's noise 1, the partner's 2).
  sim::StereoNoiseParams n1, n2;
  n1.seed = 1;
  n2.seed = 2;
  sim::StereoPerception s1({}, n1), s2({}, n2);
  const sim::Partner noisy{&follow, &s2};
  const cine::GroupCinematographer<double, 4>::RefinerParams rp{};
  for (const cine::GroupMode mode : {cine::GroupMode::target, cine::GroupMode::group}) {
    cine::GroupCinematographerParams<double> mp;
    mp.mode = mode;
    const std::string name = mode == cine::GroupMode::group ? "act-group" : "act-target";
    sim::GroupActSystem labelled_sys(mp, rp);
    const auto labelled = sim::simulate<sim::Segment>(lead, labelled_sys, s1, sp, "60_01", name + " labelled", noisy);
    for (const std::uint64_t seed : {1ULL, 7ULL}) {
      sim::TrackedGroupActSystem tracked_sys(mp, rp, seed);
      const auto R = sim::simulate<sim::Segment>(lead, tracked_sys, s1, sp, "60_01", name + " tracked", noisy);
      const auto& T = R.summary;
      print(labelled.summary);
      print(T);
      long with_ids = 0;  // frames where the tracker gave both dancers an id
      for (const auto& fr : R.frames) with_ids += fr.pair.subject_track_id >= 0 && fr.pair.partner_track_id >= 0;
      std::printf("  seed %llu: identity switches %ld, target is the lead %d, both with an id on %ld of %zu frames\n",
                  static_cast<unsigned long long>(seed), T.pair.identity_switches, int(T.pair.target_is_subject), with_ids,
                  R.frames.size());
      if (mode == cine::GroupMode::group) ACT_CHECK(with_ids >= static_cast<long>(0.95 * double(R.frames.size())));
      ACT_CHECK(T.pair.tracked);
      ACT_CHECK(T.pair.identity_switches == 0);
      ACT_CHECK(T.pair.target_is_subject);
      // Filming the pair both stay in the rig's view: with no switch the tracker hands the
      // GroupCinematographer what the labels do, the same flight. Filming the lead they leave it
      // (act-target: ~33 frames without either) and the tracker withholds a returning person until
      // it has re-identified them (and drops a detection of < 3 joints): a different flight, no switch.
      if (mode == cine::GroupMode::group)
        ACT_CHECK(T.min_distance_m == labelled.summary.min_distance_m && T.replans == labelled.summary.replans &&
                  T.pair.min_partner_distance_m == labelled.summary.pair.min_partner_distance_m &&
                  T.pair.mean_occlusion == labelled.summary.pair.mean_occlusion);
      ACT_CHECK(T.min_distance_m >= 2.0 && T.pair.min_partner_distance_m >= 2.0);
      ACT_CHECK(T.pair.frames_lead_within_radius == 0 && T.pair.frames_partner_within_radius == 0);
      ACT_CHECK(T.speed_violations == 0 && T.acceleration_violations == 0);
      if (mode == cine::GroupMode::group) {
        ACT_CHECK(T.pair.fraction_both_in_frame >= 0.95);
        ACT_CHECK(T.pair.mean_occlusion < track.pair.mean_occlusion);
      }
    }
  }
  return act::test::finish();
}
