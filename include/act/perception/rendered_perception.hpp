// act/perception/rendered_perception.hpp: perception in the simulator loop from rendered
// stereo (issue 12, item 4): at each camera frame, the stereo pair is rendered from the
// simulated drone's pose and the true (MoCap) body, and the same code as for real
// cameras (SkeletonPipeline: rectify, 2D detector, SGBM depth at the keypoints with the
// fast path, Eq. 1, camera -> body -> world) turns it into the measured skeleton.
//
// The rig is the noise model's (act::sim::StereoPerception): the paper's pair (Sec. V:
// 752 x 480, focal 450 px, baseline 0.12 m, principal point at the image centre) fixed to
// the drone's front, looking along the body yaw, tilted by mount_pitch (-15 deg).
// The 2D detector is the stand-in ProjectedKeypointDetector (true joints projected with
// pixel noise, random misses, self-occlusion) unless another detector is given (the real
// OpenPose decoder with weights); the depth is real SGBM on the rendered images.
// SGBM disparities: enough for a nearest depth of 0.8 m (f b / 0.8 = 68 -> 80
// disparities), which leaves an 82 px band at the left border without a match (128, the
// pipeline's default, would reach 0.42 m and leave 130 px); the safety sphere keeps the
// subject's centre 2 m away, a hand can come to about 1.2 m.
//
// Cost: only the body's box plus the margins the fast path reads is rendered
// (StereoRendererParams::region; bench/perception measures both). Deterministic: the
// renderer's per-frame noise and the detector's draws are seeded (reset() restarts both), nothing
// reads a clock; cv::StereoSGBM splits its work into as many stripes as OpenCV has
// threads, so run with cv::setNumThreads(1) (act_sim does) when results must repeat
// across machines with different core counts.
//
// Not a per-frame library path in the strict sense: SGBM allocates inside OpenCV (26 small
// buffers per crop, docs/perception.md); measure() never throws.
#pragma once

#include <act/core/angles.hpp>
#include <act/core/error.hpp>
#include <act/core/frames.hpp>
#include <act/core/skeleton.hpp>
#include <act/perception/keypoint_detector.hpp>
#include <act/perception/projected_keypoint_detector.hpp>
#include <act/perception/skeleton_pipeline.hpp>
#include <act/perception/stereo_camera.hpp>
#include <act/perception/stereo_renderer.hpp>
#include <act/sim/perception_model.hpp>
#include <act/sim/stereo_noise.hpp>

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <string>

namespace act::perception {

struct RenderedPerceptionParams {
  sim::StereoCameraModel camera;                      ///< the rig (StereoPerception's defaults)
  double mount_pitch = deg(-15.0);  ///< rad, up positive (StereoPerception's)
  double nearest_depth_m = 0.8;    ///< sets SGBM's disparity range (num_disparities_for)
  int supersample = 2;             ///< renderer: SxS rays per pixel
  double sensor_noise = 1.0;       ///< renderer: grey levels
  bool region_only = true;         ///< render only what the fast path reads (false: whole frames)
  ProjectedKeypointParams detector;  ///< the stand-in detector
  SkeletonPipelineParams pipeline;   ///< sgbm.num_disparities is set from nearest_depth_m
  std::uint32_t seed = 1;          ///< renderer noise and texture; detector.seed is its own

  void validate() const {
    camera.validate();
    if (!(std::abs(mount_pitch) < frames::pi<double>() / 2))
      throw InvalidParameter("RenderedPerceptionParams.mount_pitch", "in (-90, 90) deg");
    if (!(nearest_depth_m > 0.1 && nearest_depth_m < 100))
      throw InvalidParameter("RenderedPerceptionParams.nearest_depth_m", "in (0.1, 100) m");
    detector.validate();
    pipeline.validate();
    renderer().validate();
  }
  StereoRendererParams renderer() const {
    StereoRendererParams r;
    r.size = {camera.width_px, camera.height_px};
    r.fx = r.fy = camera.focal_px;
    r.cx = 0.5 * camera.width_px;  // StereoNoise's principal point
    r.cy = 0.5 * camera.height_px;
    r.baseline_m = camera.baseline_m;
    r.supersample = supersample;
    r.noise_sigma = sensor_noise;
    r.seed = seed;
    if (region_only) {
      // what compute_at_keypoints reads around a keypoint, plus the detector's noise (4 sigma)
      const SkeletonPipelineParams pp = pipeline_params();
      const int h = pp.sgbm.block_size / 2 + 1, r0 = pp.sampling.window_radius;
      const int noise = static_cast<int>(std::ceil(4 * detector.pixel_sigma)) + 1;
      r.region.left = pp.sgbm.max_disparity() + r0 + h + pp.fast.margin_left + noise;
      r.region.right = r0 + h + pp.fast.margin_right + noise;
      r.region.top = r0 + h + pp.fast.margin_top + noise;
      r.region.bottom = r0 + h + pp.fast.margin_bottom + noise;
    }
    return r;
  }
  SkeletonPipelineParams pipeline_params() const {
    SkeletonPipelineParams pp = pipeline;
    pp.sgbm.num_disparities = num_disparities_for(nearest_depth_m, camera.focal_px, camera.baseline_m);
    pp.full_frame = false;
    return pp;
  }
};

/// Per clip (since reset()), what the rendered perception did.
struct RenderedPerceptionStats {
  long frames = 0;
  long frames_out_of_view = 0;        ///< no true joint inside the left image
  long frames_partly_out_of_view = 0; ///< some valid true joints outside it
  long frames_no_skeleton = 0;        ///< no joint came out with a depth (NoPerson, or every depth failed)
  long joints_in_view = 0;            ///< valid true joints inside the left image
  long detector_occluded = 0;         ///< in view, hidden by the body (stand-in: missed or low confidence)
  long detector_missed = 0;           ///< in view and visible, not reported (random miss; OpenPose: not found)
  long detected = 0;                  ///< keypoints used (confidence >= min_confidence)
  long measured = 0;                  ///< joints with a 3D position
  std::array<long, 8> depth_status{}; ///< of the detected keypoints, per DepthStatus (index = enum value)
};

/// Report keys of the DepthStatus values, in the enum's order.
/// The simulated stereo rig on the drone: renders the pair (rectified, with the truth the
/// stand-in detector needs: projected joints, in view, visible) that the rig at the drone
/// pose T_WB sees of a body. RenderedPerception (act_sim --perception rendered) and
/// act_onboard's simulated camera (--cameras sim) both render through this.
class SimulatedStereoRig {
 public:
  explicit SimulatedStereoRig(const RenderedPerceptionParams& p = {})
      : p_((p.validate(), p)),
        renderer_(p.renderer()),
        camera_(renderer_.camera()),
        T_BC_(forward_camera_mount<double>(p.mount_pitch)) {}

  const RenderedPerceptionParams& params() const noexcept { return p_; }
  /// The rig's camera: already rectified (no remapping), Eq. 1's intrinsics and baseline.
  const StereoCamera& camera() const noexcept { return camera_; }
  /// The left camera's mount on the body (forward, tilted by mount_pitch).
  const Transform<double, frame::B, frame::C>& camera_mount() const noexcept { return T_BC_; }

  /// Restarts the renderer's frame counter (its per-frame sensor noise repeats from the first frame).
  void reset() noexcept { renderer_.reset(); }

  /// Renders `body` (W) seen from the drone at T_WB into `out`. False when the renderer
  /// could not allocate (the frame is lost); never throws.
  bool render(const SkeletonFrame<double>& body, const Transform<double, frame::W, frame::B>& T_WB,
              RenderedStereoPair& out) noexcept {
    try {
      renderer_.render(body, camera_.rectified_to_world(T_WB, T_BC_), out);
      return true;
    } catch (...) {
      return false;
    }
  }

  /// The rig as a calibration file would give it (ideal pinhole pair, no distortion, the
  /// right camera `baseline` to the right, the mount): what a recording of it keeps.
  StereoCalibration calibration() const {
    StereoCalibration c;
    const cv::Size size = camera_.image_size();
    c.image_size = size;
    c.K1 = c.K2 = cv::Matx33d(camera_.fx(), 0, camera_.cx(), 0, camera_.fy(), camera_.cy(), 0, 0, 1);
    c.T = cv::Vec3d(-camera_.baseline(), 0, 0);
    c.T_BC = T_BC_;
    return c;
  }

 private:
  RenderedPerceptionParams p_;
  StereoRenderer renderer_;
  StereoCamera camera_;
  Transform<double, frame::B, frame::C> T_BC_;
};

class RenderedPerception final : public sim::PerceptionModel {
 public:
  /// With `detector` == nullptr the stand-in ProjectedKeypointDetector is used; else it
  /// must outlive this object (e.g. OpenPoseDetector with weights).
  explicit RenderedPerception(const RenderedPerceptionParams& p = {}, KeypointDetector* detector = nullptr)
      : p_((p.validate(), p)),
        rig_(p),
        stand_in_(p.detector),
        detector_(detector ? detector : &stand_in_),
        pipeline_(rig_.camera(), *detector_, p.pipeline_params(), rig_.camera_mount()) {}

  const RenderedPerceptionParams& params() const noexcept { return p_; }
  const RenderedPerceptionStats& stats() const noexcept { return stats_; }
  bool uses_stand_in() const noexcept { return detector_ == &stand_in_; }
  /// The last frame: the rendered pair (with its truth) and the pipeline's result.
  const RenderedStereoPair& last_pair() const noexcept { return pair_; }
  const SkeletonResult& last_result() const noexcept { return result_; }

  void reset() override {
    rig_.reset();
    stand_in_.reseed();
    stats_ = {};
  }

  void measure(double, const SkeletonFrame<double>& truth, const Eigen::Vector3d& pos, double yaw,
               SkeletonFrame<double>& out) noexcept override {
    out.positions.setConstant(std::numeric_limits<double>::quiet_NaN());
    out.valid.reset();
    ++stats_.frames;
    const Transform<double, frame::W, frame::B> T_WB = level_pose<double>(pos, yaw);
    if (!rig_.render(truth, T_WB, pair_)) {  // cv::Mat allocation: report the frame as lost
      ++stats_.frames_no_skeleton;
      return;
    }
    const auto in_view = static_cast<long>(pair_.in_view.count());
    const auto valid = static_cast<long>(truth.valid.count());
    stats_.joints_in_view += in_view;
    if (in_view == 0) ++stats_.frames_out_of_view;
    else if (in_view < valid) ++stats_.frames_partly_out_of_view;
    stand_in_.set_truth(pair_);
    pipeline_.process(pair_.left, pair_.right, T_WB, result_);
    count_detections();
    int n = 0;
    for (int j = 0; j < kJointCount; ++j)
      if (result_.world.valid.test(static_cast<std::size_t>(j))) {
        out.positions.col(j) = result_.world.positions.col(j);
        out.valid.set(static_cast<std::size_t>(j));
        ++n;
      }
    stats_.measured += n;
    if (n == 0) ++stats_.frames_no_skeleton;
  }

  void report(std::map<std::string, long>& c) const override {
    c["frames_out_of_view"] += stats_.frames_out_of_view;
    c["frames_partly_out_of_view"] += stats_.frames_partly_out_of_view;
    c["frames_no_skeleton"] += stats_.frames_no_skeleton;
    c["joints_in_view"] += stats_.joints_in_view;
    c["detector_occluded"] += stats_.detector_occluded;
    c["detector_missed"] += stats_.detector_missed;
    c["detected"] += stats_.detected;
    c["measured"] += stats_.measured;
    for (std::size_t i = 1; i < stats_.depth_status.size(); ++i)
      if (stats_.depth_status[i] > 0)
        c[std::string("depth_") + std::string(to_string(static_cast<DepthStatus>(i)))] += stats_.depth_status[i];
  }

 private:
  void count_detections() noexcept {
    const float min_c = p_.pipeline.min_confidence;
    for (int j = 0; j < kJointCount; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      const bool used = result_.keypoints.valid.test(ju) && result_.keypoints.confidence[ju] >= min_c;
      if (pair_.in_view.test(ju) && !used) {
        if (!pair_.visible.test(ju)) ++stats_.detector_occluded;
        else ++stats_.detector_missed;
      }
      if (!used) continue;
      ++stats_.detected;
      const auto s = static_cast<std::size_t>(result_.depth[ju].status);
      if (s < stats_.depth_status.size()) ++stats_.depth_status[s];
    }
  }

  RenderedPerceptionParams p_;
  SimulatedStereoRig rig_;
  ProjectedKeypointDetector stand_in_;
  KeypointDetector* detector_;
  SkeletonPipeline pipeline_;
  RenderedStereoPair pair_;
  SkeletonResult result_;
  RenderedPerceptionStats stats_;
};

}  // namespace act::perception
