// act/perception/skeleton_pipeline.hpp: stereo pair + 2D detector -> 3D skeleton
// (paper Sec. III.A, Fig. 2): rectify, detect the 2D keypoints on the rectified left
// image, read their depth from SGBM (fast path by default), back-project with Eq. 1 in the
// rectified left camera R, and move them to W with the drone pose (Sec. V: "given the pose
// of the camera, we can obtain the subject's pose in the world coordinates").
//
// Per frame: never throws, returns a FrameStatus, and gives every joint a DepthStatus
// reason. Buffers (rectified and grey images, disparity, crops, the detector's people) are
// members reused from frame to frame, so nothing is allocated once the first frames have
// sized them (the detector's network is the detector's business: cv::dnn keeps its blobs).
#pragma once

#include <act/core/skeleton.hpp>
#include <act/perception/keypoint_depth.hpp>
#include <act/perception/keypoint_detector.hpp>
#include <act/perception/stereo_camera.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

namespace act::perception {

struct SkeletonPipelineParams {
  SgbmParams sgbm;
  KeypointSamplingParams sampling;
  FastPathParams fast;
  bool full_frame = false;       ///< true: full-frame SGBM (keeps disparity() for display)
  float min_confidence = 0.1f;   ///< joints the detector is less sure of count as not detected
  /// The head keypoint of MPI (and of MoCap ground truth) is the top of the head, on the
  /// silhouette, where the stereo window sees the background as much as the head: its
  /// depth is read this fraction of the way towards the neck (mid-shoulders) instead.
  double head_probe_fraction = 0.3;
  /// A body is less than about a metre deep along the line of sight: a joint whose depth
  /// is farther than this from the median depth of the person's joints (needs 3 or more)
  /// is rejected as FarFromBody. What it catches is SGBM giving a thin limb at the
  /// silhouette the background's disparity. 0 disables the check.
  double body_depth_m = 1.0;

  void validate() const {
    sgbm.validate();
    sampling.validate();
    fast.validate();
    if (!(min_confidence >= 0 && min_confidence < 1))
      throw InvalidParameter("SkeletonPipelineParams.min_confidence", "in [0, 1)");
    if (!(head_probe_fraction >= 0 && head_probe_fraction < 1))
      throw InvalidParameter("SkeletonPipelineParams.head_probe_fraction", "in [0, 1)");
    if (!(body_depth_m >= 0)) throw InvalidParameter("SkeletonPipelineParams.body_depth_m", "must be >= 0");
  }
};

/// One frame's result. Allocate once and pass it to every process() call.
struct SkeletonResult {
  FrameStatus status = FrameStatus::empty_image;
  DetectStatus detector_status = DetectStatus::ok;
  SkeletonFrame<double> camera;  ///< in the rectified left camera R (Eq. 1), metres
  SkeletonFrame<double> world;   ///< in W (ENU), metres
  Person2D keypoints;            ///< the subject's 2D keypoints (rectified left image)
  KeypointDepths depth{};        ///< per joint: disparity, depth and the reason
  int people = 0;                ///< how many people the detector found
  /// Wall time of the last process() call's stages, s (steady clock; 0 for a stage not reached):
  /// rectification (and grey conversion), the 2D detector, the depth at the keypoints plus
  /// Eq. 1 and the move to W. For the latency logs (act_onboard's perception.csv); the results
  /// never depend on them.
  double rectify_s = 0, detect_s = 0, depth_s = 0;
};

class SkeletonPipeline {
 public:
  /// `detector` must outlive the pipeline. T_BC: the left camera's mount on the body.
  SkeletonPipeline(const StereoCamera& camera, KeypointDetector& detector, const SkeletonPipelineParams& p = {},
                   const Transform<double, frame::B, frame::C>& T_BC = forward_camera_mount<double>())
      : cam_(camera), det_(&detector), p_(p), T_BC_(T_BC), est_((p.validate(), p.sgbm), p.sampling, p.fast) {
    people_.reserve(8);
  }

  /// left/right: the frames as captured (8-bit, 1 or 3 channels, the calibration's size).
  FrameStatus process(const cv::Mat& left, const cv::Mat& right, const Transform<double, frame::W, frame::B>& T_WB,
                      SkeletonResult& out) noexcept {
    out.camera.valid.reset();
    out.world.valid.reset();
    out.people = 0;
    out.keypoints = Person2D{};
    for (auto& d : out.depth) d = KeypointDepthSample{};
    out.rectify_s = out.detect_s = out.depth_s = 0;
    detected_ = false;
    out.status = check(left, right);
    if (out.status != FrameStatus::ok) return out.status;
    const double t0 = steady_s();
    try {
      cam_.rectify(left, right, left_rect_, right_rect_);
      to_grey(left_rect_, left_grey_);
      to_grey(right_rect_, right_grey_);
    } catch (const cv::Exception&) {
      return out.status = FrameStatus::wrong_type;
    }
    const double t1 = steady_s();
    out.rectify_s = t1 - t0;
    out.detector_status = det_->detect(left_rect_, people_);
    const double t2 = steady_s();
    out.detect_s = t2 - t1;
    if (out.detector_status != DetectStatus::ok) return out.status = FrameStatus::detector_failed;
    out.people = static_cast<int>(people_.size());
    const int who = main_subject(people_);
    if (who < 0) return out.status = FrameStatus::no_person;
    out.keypoints = people_[static_cast<std::size_t>(who)];
    detected_ = true;
    T_WB_ = T_WB;
    if (!reconstruct(out.keypoints, T_WB, out.depth, out.camera, out.world)) return out.status = FrameStatus::wrong_type;
    out.depth_s = steady_s() - t2;
    return out.status = FrameStatus::ok;
  }

  /// The 3D skeleton (W) of person `i` of people() of the last process() call, from the same
  /// rectified pair and drone pose, by the same steps as the main subject (depth at the
  /// keypoints, Eq. 1, R -> W): the input of a multi-person tracker
  /// (act/refinement/subject_tracker.hpp). False (world all-invalid) when the last process()
  /// did not get as far as a detected person, or i is out of range. For the main subject it
  /// gives exactly SkeletonResult::world. probes() then describes this person. Never throws.
  bool reconstruct_person(std::size_t i, SkeletonFrame<double>& world, KeypointDepths* depth = nullptr) noexcept {
    world.valid.reset();
    world.positions.setConstant(std::numeric_limits<double>::quiet_NaN());
    if (!detected_ || i >= people_.size()) return false;
    KeypointDepths& d = depth != nullptr ? *depth : person_depth_;
    for (auto& x : d) x = KeypointDepthSample{};
    return reconstruct(people_[i], T_WB_, d, person_camera_, world);
  }

  const StereoCamera& camera() const noexcept { return cam_; }
  /// Where the last frame's depths were read: the keypoints, but for the head (see
  /// SkeletonPipelineParams::head_probe_fraction).
  const KeypointPixels& probes() const noexcept { return probe_; }
  const cv::Mat& rectified_left() const noexcept { return left_rect_; }
  const cv::Mat& rectified_right() const noexcept { return right_rect_; }
  const cv::Mat& grey_left() const noexcept { return left_grey_; }
  /// The full-frame disparity (CV_16S, 16 x px) when params.full_frame, else empty.
  const cv::Mat& disparity() const noexcept { return disp_; }
  const KeypointDepthEstimator& estimator() const noexcept { return est_; }
  const std::vector<Person2D>& people() const noexcept { return people_; }

 private:
  /// Depth at the keypoints of kp, Eq. 1 and R -> W (process() for the main subject,
  /// reconstruct_person() for any other). False when OpenCV threw.
  bool reconstruct(const Person2D& kp, const Transform<double, frame::W, frame::B>& T_WB, KeypointDepths& depth,
                   SkeletonFrame<double>& camera, SkeletonFrame<double>& world) noexcept {
    JointMask use;
    for (int j = 0; j < kJointCount; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      use.set(ju, kp.valid.test(ju) && kp.confidence[ju] >= p_.min_confidence);
      probe_[ju] = kp.pixel[ju];
    }
    const auto h = static_cast<std::size_t>(index(Joint::head)), n = static_cast<std::size_t>(index(Joint::nose));
    const auto ls = static_cast<std::size_t>(index(Joint::left_shoulder)), rs = static_cast<std::size_t>(index(Joint::right_shoulder));
    if (use.test(h)) {
      // towards the neck (mid-shoulders; one shoulder in a side view), else the nose
      const float f = static_cast<float>(p_.head_probe_fraction);
      if (use.test(ls) && use.test(rs)) probe_[h] += f * (0.5f * (kp.pixel[ls] + kp.pixel[rs]) - kp.pixel[h]);
      else if (use.test(ls) || use.test(rs)) probe_[h] += f * (kp.pixel[use.test(ls) ? ls : rs] - kp.pixel[h]);
      else if (use.test(n)) probe_[h] += std::min(1.f, 2 * f) * (kp.pixel[n] - kp.pixel[h]);
    }
    try {
      if (p_.full_frame) {
        est_.compute_full(left_grey_, right_grey_, disp_);
        est_.sample(disp_, probe_, use, cam_, depth);
      } else {
        est_.compute_at_keypoints(left_grey_, right_grey_, probe_, use, cam_, depth);
      }
    } catch (const cv::Exception&) {
      return false;
    }
    reject_far_from_body(depth);
    const Transform<double, frame::W, frame::R> T_WR = cam_.rectified_to_world(T_WB, T_BC_);
    for (int j = 0; j < kJointCount; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      const Joint joint = static_cast<Joint>(j);
      if (depth[ju].status != DepthStatus::ok) {
        camera.invalidate(joint);
        world.invalidate(joint);
        continue;
      }
      // Eq. 1 at the keypoint itself, with the depth read at its probe.
      const Eigen::Vector3d p_R = cam_.back_project<double>(kp.pixel[ju].x, kp.pixel[ju].y, depth[ju].depth);
      camera.set(joint, p_R);
      world.set(joint, T_WR.apply(p_R));
    }
    return true;
  }

  FrameStatus check(const cv::Mat& l, const cv::Mat& r) const noexcept {
    if (l.empty() || r.empty()) return FrameStatus::empty_image;
    if (l.size() != r.size() || l.size() != cam_.image_size()) return FrameStatus::size_mismatch;
    if (l.depth() != CV_8U || r.depth() != CV_8U || l.type() != r.type() || (l.channels() != 1 && l.channels() != 3))
      return FrameStatus::wrong_type;
    return FrameStatus::ok;
  }
  void reject_far_from_body(KeypointDepths& d) const noexcept {
    if (!(p_.body_depth_m > 0)) return;
    std::array<float, kJointCount> z{};
    int n = 0;
    for (const auto& s : d)
      if (s.status == DepthStatus::ok) z[static_cast<std::size_t>(n++)] = s.depth;
    if (n < 3) return;
    std::nth_element(z.begin(), z.begin() + n / 2, z.begin() + n);
    const double med = z[static_cast<std::size_t>(n / 2)];
    for (auto& s : d)
      if (s.status == DepthStatus::ok && std::abs(s.depth - med) > p_.body_depth_m) s.status = DepthStatus::far_from_body;
  }
  static double steady_s() noexcept {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  static void to_grey(const cv::Mat& in, cv::Mat& out) {
    if (in.channels() == 1) out = in;
    else cv::cvtColor(in, out, cv::COLOR_BGR2GRAY);
  }

  StereoCamera cam_;
  KeypointDetector* det_;
  SkeletonPipelineParams p_;
  Transform<double, frame::B, frame::C> T_BC_;
  KeypointDepthEstimator est_;
  std::vector<Person2D> people_;
  KeypointPixels probe_{};
  bool detected_ = false;  // the last process() got as far as a detected person
  Transform<double, frame::W, frame::B> T_WB_{};
  KeypointDepths person_depth_{};
  SkeletonFrame<double> person_camera_;
  cv::Mat left_rect_, right_rect_, left_grey_, right_grey_, disp_;
};

}  // namespace act::perception
