// act/sim/records.hpp: what the simulator records per frame, along the flown path, and per clip.
#pragma once

#include <act/sim/metrics.hpp>
#include <act/sim/status_code.hpp>

#include <Eigen/Core>

#include <limits>
#include <map>
#include <string>
#include <vector>

namespace act::sim {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One camera frame (t = k / rate): the drone as flown up to t, the camera as it captured
/// the frame (yaw of the drone, gimbal pitch of the last command), the truth, the metrics,
/// and what the system decided at t.
struct FrameRecord {
  double t = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();
  double yaw = 0;             ///< rad (ENU, continuous)
  double gimbal_pitch = 0;    ///< rad (up positive) the frame was captured with
  double camera_yaw = 0;      ///< rad, the optical axis' yaw: the body yaw, or the gimbal pan (SimParams::gimbal_pan)
  Eigen::Vector3d subject_centre = Eigen::Vector3d::Constant(kNaN);  ///< truth, mean of the valid joints
  double angle_to_best_view_deg = kNaN;  ///< Fig. 11 quality; NaN when the true pose has no best view
  double projected_spread = kNaN;        ///< spread of the true pose in the image (see docs/sim.md)
  bool in_frame = false;                 ///< every true joint inside the stated FOV
  double distance_m = kNaN;              ///< camera to subject centre
  double nearest_joint_m = kNaN;         ///< camera to the nearest true joint
  int measured_joints = 0;               ///< valid joints the perception model delivered
  bool replanned = false;                ///< the system handed over a new segment at t
  StatusCode status;                     ///< what the system decided at t and why (to_string for the text)
  int retries = 0;                       ///< time stretches the planner needed (Sec. IV.B)
  Eigen::Vector3d target = Eigen::Vector3d::Constant(kNaN);  ///< the viewpoint aimed at (NaN: none)
  /// Fig. 11 angle the camera would have at `target` (line from the true centre, against the true best-view
  /// axis of this frame): how good the view aimed at is, apart from reaching it. NaN: no target or no axis.
  double target_angle_deg = kNaN;
  /// deg, angle between the optical axis and the line to the true subject centre (framing: 0 = centred)
  double centring_deg = kNaN;
  /// With a partner (simulate's Partner; issue 14): the second subject's truth and the pair's metrics.
  struct Pair {
    Eigen::Vector3d partner_centre = Eigen::Vector3d::Constant(kNaN);  ///< truth, mean of the valid joints
    double partner_distance_m = kNaN;       ///< camera to the partner's centre
    double partner_nearest_joint_m = kNaN;  ///< camera to the partner's nearest true joint
    bool partner_in_frame = false;          ///< every true joint of the partner inside the FOV
    bool both_in_frame = false;             ///< in_frame && partner_in_frame
    double occlusion = kNaN;                ///< mutual occlusion: fraction of both bodies' joints hidden by the other (body_model.hpp)
    double angle_to_group_view_deg = kNaN;  ///< viewing line against the group's best view of the true poses
    /// Identity (a system that tells people apart itself, System::identity(): act_sim's
    /// act-target / act-group with --perception stereo, through refinement::SubjectTracker):
    /// the tracker's id given to the subject's and the partner's detection this frame (-1:
    /// none: not detected, tentative or dropped), and whether an id differed from the one that
    /// person got first (an identity switch, judged against the truth only here).
    int subject_track_id = -1, partner_track_id = -1;
    bool identity_switch = false;
  } pair;
};

/// One sample of the flown path, taken `substeps` times per frame interval.
struct PathSample {
  double t = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw = 0;
  double distance_m = kNaN;  ///< to the subject centre interpolated at t
  double partner_distance_m = kNaN;  ///< to the partner's centre interpolated at t (with a partner)
};

/// The measured skeleton against the truth, per clip (every perception model): the
/// distances |measured - true| of the joints valid in both, pooled over the clip, and of
/// the per-frame mean over those joints; plus the model's own counters.
struct PerceptionSummary {
  long joints_measured = 0;              ///< valid measured joints whose true joint is valid
  double error_mean_m = kNaN, error_median_m = kNaN, error_p95_m = kNaN;
  double frame_error_median_m = kNaN, frame_error_p95_m = kNaN;  ///< of the per-frame mean error
  long frames_without_measurement = 0;   ///< frames with no valid measured joint
  /// Frames where no true joint / not every true joint was in the stereo rig's view
  /// (SimParams::stereo_joints_in_view; -1 without it).
  long frames_out_of_stereo_view = -1;
  long frames_partly_out_of_stereo_view = -1;
  /// Counts per 1 cm bin of the joint errors and of the per-frame mean errors (the last
  /// bin holds everything from kErrorBins - 1 cm on), so that sets of clips can be pooled.
  static constexpr int kErrorBins = 300;
  std::vector<long> error_histogram_cm, frame_error_histogram_cm;
  std::map<std::string, long> counts;    ///< the model's own counters (PerceptionModel::report)
};

/// Per clip, per system.
struct ClipSummary {
  std::string clip;
  std::string system;
  long frames = 0;
  double duration_s = 0;
  AngleHistogram angles;
  double mean_angle_deg = kNaN;
  double median_angle_deg = kNaN;
  double fraction_in_frame = kNaN;
  double mean_projected_spread = kNaN;
  double mean_centring_deg = kNaN;    ///< mean of FrameRecord::centring_deg
  double min_distance_m = kNaN;       ///< over every path sample (continuous-time check)
  double min_nearest_joint_m = kNaN;  ///< over every path sample
  double max_speed = 0, max_acceleration = 0, max_jerk = 0, rms_jerk = 0;
  long speed_violations = 0;         ///< path samples with |v| > vmax
  long acceleration_violations = 0;  ///< path samples with |a| > amax
  long replans = 0;
  double max_continuity_error_position = 0;      ///< |new segment(0) - flown state| at re-plans, m
  double max_continuity_error_velocity = 0;      ///< m/s
  double max_continuity_error_acceleration = 0;  ///< m/s^2
  double max_continuity_error_jerk = 0;          ///< m/s^3
  double max_continuity_error_yaw = 0;           ///< rad (unwrapped: the segment starts at the flown yaw itself)
  double max_continuity_error_yaw_rate = 0;      ///< rad/s
  double max_continuity_error_yaw_acceleration = 0;  ///< rad/s^2
  double max_continuity_error_yaw_jerk = 0;      ///< rad/s^3
  double path_length_m = 0;
  std::map<std::string, long> status_counts;  ///< frames per status text (to_string of FrameRecord::status)
  PerceptionSummary perception;
  double wall_time_s = 0;                      ///< simulation time without video
  /// With a partner (issue 14): the pair's metrics over the clip.
  struct Pair {
    bool present = false;
    double fraction_both_in_frame = kNaN;
    double mean_occlusion = kNaN;            ///< mean over frames of FrameRecord::Pair::occlusion
    double fraction_occluded = kNaN;         ///< frames with any joint of either hidden by the other
    AngleHistogram group_angles;             ///< of angle_to_group_view_deg
    double mean_group_angle_deg = kNaN;
    double min_partner_distance_m = kNaN;    ///< over every path sample
    double min_partner_nearest_joint_m = kNaN;
    long frames_lead_within_radius = 0;      ///< camera frames closer than SimParams::pair_radius_m to the subject's centre
    long frames_partner_within_radius = 0;   ///< ... to the partner's centre
    /// With System::identity() (FrameRecord::Pair's ids): frames with an identity switch, and
    /// whether the system's filmed person (its slot 0: act_sim's target rule) is the subject.
    bool tracked = false;
    long identity_switches = 0;
    bool target_is_subject = false;
  } pair;
};

struct ClipResult {
  ClipSummary summary;
  std::vector<FrameRecord> frames;
  std::vector<PathSample> path;
};

}  // namespace act::sim
