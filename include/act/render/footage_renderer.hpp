// act/render/footage_renderer.hpp: what a drone camera sees, drawn from a 3D skeleton.
//
// The simulator's footage (issue 6, the paper's Fig. 13 comparison done on MoCap):
// act::PinholeCamera (act/core/camera.hpp: a stated horizontal field of view), at an
// act::CameraPose from the drone's position, the drone's yaw (or the gimbal's pan) and the
// gimbal pitch (no roll, the gimbal stabilises it), looking at the world W (ENU, z up, metres).
// It draws the ground grid (the z = 0 plane), the skeleton's limbs (act::kLimbs) and
// joints, the frame centre, and an overlay text. A side-by-side compositor puts
// ACT | Active Track next to each other, and FootageWriter writes the result with
// cv::VideoWriter (MJPG in .avi everywhere; mp4v in .mp4 where the OpenCV build has it).
//
// Set-up paths throw act::InvalidParameter; drawing never throws.
// Needs OpenCV: link act::perception.
#pragma once

#include <act/core/camera.hpp>
#include <act/core/error.hpp>
#include <act/core/frames.hpp>
#include <act/core/skeleton.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace act::render {

/// Projects world points through a posed pinhole camera.
class Projector {
 public:
  Projector(const PinholeCamera<double>& cam, const CameraPose<double>& pose)
      : cam_(cam), c_(pose.position), Rt_(frames::camera_to_world_rotation(pose.yaw, pose.pitch).transpose()),
        f_(cam.focal_px()) {}

  /// The point in the optical frame C (x right, y down, z forward).
  Eigen::Vector3d to_camera(const Eigen::Vector3d& X) const noexcept { return Rt_ * (X - c_); }

  /// Pixel of a point in C; false when it lies behind the near plane.
  bool pixel(const Eigen::Vector3d& Xc, cv::Point2d& uv) const noexcept {
    if (!(Xc.z() > cam_.near_m)) return false;
    uv.x = f_ * Xc.x() / Xc.z() + 0.5 * cam_.width;
    uv.y = f_ * Xc.y() / Xc.z() + 0.5 * cam_.height;
    return true;
  }
  bool project(const Eigen::Vector3d& X, cv::Point2d& uv) const noexcept { return pixel(to_camera(X), uv); }

  /// Clips the world segment a-b to the near plane, then projects it. False when nothing is left.
  bool project_segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, cv::Point2d& ua,
                       cv::Point2d& ub) const noexcept {
    Eigen::Vector3d A = to_camera(a), B = to_camera(b);
    const double n = cam_.near_m * 1.0001;
    if (A.z() < n && B.z() < n) return false;
    if (A.z() < n) A = A + (B - A) * ((n - A.z()) / (B.z() - A.z()));
    if (B.z() < n) B = B + (A - B) * ((n - B.z()) / (A.z() - B.z()));
    return pixel(A, ua) && pixel(B, ub);
  }

  const PinholeCamera<double>& camera() const noexcept { return cam_; }

 private:
  PinholeCamera<double> cam_;
  Eigen::Vector3d c_;
  Eigen::Matrix3d Rt_;
  double f_;
};

/// Colours and sizes of the drawing (BGR, as OpenCV).
struct RenderStyle {
  cv::Scalar sky{235, 206, 170};
  cv::Scalar ground{96, 128, 96};
  cv::Scalar grid{150, 180, 150};
  cv::Scalar limb{40, 40, 230};
  cv::Scalar partner_limb{200, 60, 160};  ///< the second person of render_pair (issue 14)
  cv::Scalar joint{20, 220, 250};
  cv::Scalar centre{255, 255, 255};
  cv::Scalar text{255, 255, 255};
  double grid_half_extent_m = 20;  ///< grid lines cover +-this around the subject
  double grid_step_m = 1;
  int limb_thickness_px = 4;
  int joint_radius_px = 5;
};

/// Overlay text, one line each (empty lines are skipped).
struct Overlay {
  std::string system;  ///< e.g. "ACT" or "Active Track"
  std::string line2;   ///< e.g. "t = 3.24 s   angle to best view 12 deg"
  std::string line3;
};

/// Draws one frame of footage as the drone camera sees it.
class FootageRenderer {
 public:
  explicit FootageRenderer(PinholeCamera<double> cam = {}, RenderStyle style = {}) : cam_(cam), style_(style) {
    cam_.validate();
    if (!(style_.grid_step_m > 0) || !(style_.grid_half_extent_m > 0))
      throw InvalidParameter("RenderStyle::grid_step_m", "grid step and extent must be > 0");
  }

  const PinholeCamera<double>& camera() const noexcept { return cam_; }

  /// Renders `pose` (world frame, invalid joints skipped) seen from `camera` into `out`
  /// (resized to the camera's image size, CV_8UC3).
  void render(const SkeletonFrame<double>& pose, const CameraPose<double>& camera, const Overlay& overlay,
              cv::Mat& out) const {
    out.create(cam_.height, cam_.width, CV_8UC3);
    out.setTo(style_.sky);
    const Projector P(cam_, camera);
    draw_ground(P, pose, camera, out);
    draw_skeleton(P, pose, style_.limb, out);
    // Frame centre: a small cross, where Active Track keeps the subject.
    const cv::Point c(cam_.width / 2, cam_.height / 2);
    const int s = std::max(6, cam_.width / 80);
    cv::line(out, c - cv::Point(s, 0), c + cv::Point(s, 0), style_.centre, 2, cv::LINE_AA);
    cv::line(out, c - cv::Point(0, s), c + cv::Point(0, s), style_.centre, 2, cv::LINE_AA);
    draw_text(overlay, out);
  }

  /// Two people (a couple): the one farther from the camera first, so the nearer one is drawn
  /// over it (painter's order: who hides whom reads in the footage); `b` in partner_limb.
  void render_pair(const SkeletonFrame<double>& a, const SkeletonFrame<double>& b, const CameraPose<double>& camera,
                   const Overlay& overlay, cv::Mat& out) const {
    out.create(cam_.height, cam_.width, CV_8UC3);
    out.setTo(style_.sky);
    const Projector P(cam_, camera);
    SkeletonFrame<double> both = a;  // the ground grid is centred on the pair
    Eigen::Vector3d ca, cb;
    const bool ha = centroid(a, ca), hb = centroid(b, cb);
    if (ha && hb)
      for (int j = 0; j < kJointCount; ++j) both.positions.col(j) = a.positions.col(j) + 0.5 * (cb - ca);
    draw_ground(P, both, camera, out);
    const bool a_first = !(ha && hb) || (ca - camera.position).norm() >= (cb - camera.position).norm();
    if (a_first) {
      draw_skeleton(P, a, style_.limb, out);
      draw_skeleton(P, b, style_.partner_limb, out);
    } else {
      draw_skeleton(P, b, style_.partner_limb, out);
      draw_skeleton(P, a, style_.limb, out);
    }
    const cv::Point c(cam_.width / 2, cam_.height / 2);
    const int s = std::max(6, cam_.width / 80);
    cv::line(out, c - cv::Point(s, 0), c + cv::Point(s, 0), style_.centre, 2, cv::LINE_AA);
    cv::line(out, c - cv::Point(0, s), c + cv::Point(0, s), style_.centre, 2, cv::LINE_AA);
    draw_text(overlay, out);
  }

 private:
  /// Limbs, then joints on top.
  void draw_skeleton(const Projector& P, const SkeletonFrame<double>& pose, const cv::Scalar& limb, cv::Mat& out) const {
    for (const Limb& l : kLimbs) {
      if (!pose.is_valid(l.a) || !pose.is_valid(l.b)) continue;
      cv::Point2d a, b;
      if (P.project_segment(pose.position(l.a), pose.position(l.b), a, b))
        cv::line(out, a, b, limb, style_.limb_thickness_px, cv::LINE_AA);
    }
    for (int j = 0; j < kJointCount; ++j) {
      if (!pose.valid.test(static_cast<std::size_t>(j))) continue;
      cv::Point2d u;
      if (P.project(pose.positions.col(j), u)) cv::circle(out, u, style_.joint_radius_px, style_.joint, -1, cv::LINE_AA);
    }
  }

  void draw_ground(const Projector& P, const SkeletonFrame<double>& pose, const CameraPose<double>& camera,
                   cv::Mat& out) const {
    // The horizon: the image row of a horizontal direction straight ahead; the ground
    // below it is filled, so the sky/ground split reads even where no grid line falls.
    const double f = cam_.focal_px();
    const double horizon_v = 0.5 * cam_.height + f * std::tan(camera.pitch);  // looking down: above the centre
    if (camera.position.z() > 0) {
      const int row = static_cast<int>(std::clamp(horizon_v, -1.0, double(cam_.height)));
      if (row < cam_.height)
        cv::rectangle(out, cv::Point(0, std::max(0, row)), cv::Point(cam_.width - 1, cam_.height - 1), style_.ground,
                      cv::FILLED);
    }
    Eigen::Vector3d centre = camera.position;
    Eigen::Vector3d sc;
    if (centroid(pose, sc)) centre = sc;
    const double step = style_.grid_step_m, half = style_.grid_half_extent_m;
    const double x0 = std::floor((centre.x() - half) / step) * step, y0 = std::floor((centre.y() - half) / step) * step;
    const int n = static_cast<int>(std::ceil(2 * half / step)) + 1;
    for (int i = 0; i <= n; ++i) {
      const double x = x0 + i * step, y = y0 + i * step;
      cv::Point2d a, b;
      if (P.project_segment({x, y0, 0}, {x, y0 + n * step, 0}, a, b)) clipped_line(out, a, b);
      if (P.project_segment({x0, y, 0}, {x0 + n * step, y, 0}, a, b)) clipped_line(out, a, b);
    }
  }

  void clipped_line(cv::Mat& out, cv::Point2d a, cv::Point2d b) const {
    // cv::line works in int coordinates: clip in double first, far-away endpoints would overflow.
    const double W = cam_.width, H = cam_.height;
    double t0 = 0, t1 = 1;
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double p[4] = {-dx, dx, -dy, dy}, q[4] = {a.x + 1, W - a.x, a.y + 1, H - a.y};
    for (int i = 0; i < 4; ++i) {  // Liang-Barsky
      if (p[i] == 0) {
        if (q[i] < 0) return;
        continue;
      }
      const double r = q[i] / p[i];
      if (p[i] < 0) t0 = std::max(t0, r);
      else t1 = std::min(t1, r);
      if (t0 > t1) return;
    }
    const cv::Point2d A(a.x + t0 * dx, a.y + t0 * dy), B(a.x + t1 * dx, a.y + t1 * dy);
    cv::line(out, A, B, style_.grid, 1, cv::LINE_AA);
  }

  void draw_text(const Overlay& o, cv::Mat& out) const {
    const double scale = std::max(0.5, cam_.width / 1280.0 * 0.9);
    const int thick = std::max(1, static_cast<int>(std::lround(2 * scale)));
    int y = static_cast<int>(32 * scale);
    for (const std::string* s : {&o.system, &o.line2, &o.line3}) {
      if (s->empty()) continue;
      cv::putText(out, *s, cv::Point(static_cast<int>(14 * scale), y), cv::FONT_HERSHEY_SIMPLEX, scale,
                  cv::Scalar(0, 0, 0), thick + 2, cv::LINE_AA);
      cv::putText(out, *s, cv::Point(static_cast<int>(14 * scale), y), cv::FONT_HERSHEY_SIMPLEX, scale, style_.text,
                  thick, cv::LINE_AA);
      y += static_cast<int>(34 * scale);
    }
  }

  PinholeCamera<double> cam_;
  RenderStyle style_;
};

/// Puts images next to each other (left to right) with a thin separator; all must share
/// height and type. `out` is reallocated only when its size changes.
inline void compose_side_by_side(const std::vector<cv::Mat>& views, cv::Mat& out, int separator_px = 4) {
  if (views.empty()) {
    out.release();
    return;
  }
  int w = 0;
  for (const auto& v : views) w += v.cols;
  w += separator_px * static_cast<int>(views.size() - 1);
  out.create(views.front().rows, w, views.front().type());
  out.setTo(cv::Scalar(0, 0, 0));
  int x = 0;
  for (const auto& v : views) {
    if (v.rows != out.rows || v.type() != out.type()) continue;  // caller's bug; skip rather than crash
    v.copyTo(out(cv::Rect(x, 0, v.cols, v.rows)));
    x += v.cols + separator_px;
  }
}

/// Writes frames to a video file. The codec follows the extension: .avi -> MJPG (works with
/// every OpenCV build we know of), .mp4 -> mp4v. Throws act::InvalidParameter when the
/// file cannot be opened for writing, naming the codec tried.
class FootageWriter {
 public:
  FootageWriter(const std::filesystem::path& file, double fps, cv::Size size) : size_(size) {
    const std::string ext = file.extension().string();
    int fourcc = 0;
    if (ext == ".avi") fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    else if (ext == ".mp4") fourcc = cv::VideoWriter::fourcc('m', 'p', '4', 'v');
    else throw InvalidParameter("video file", "extension must be .avi (MJPG) or .mp4 (mp4v): " + file.string());
    if (!(fps > 0)) throw InvalidParameter("video fps", "must be > 0");
    if (!writer_.open(file.string(), fourcc, fps, size, true))
      throw InvalidParameter("video file", "cv::VideoWriter cannot open " + file.string() + " with codec " +
                                               (ext == ".avi" ? "MJPG" : "mp4v"));
  }
  /// Appends a frame (resized if its size differs from the video's).
  void write(const cv::Mat& frame) {
    if (frame.size() == size_) {
      writer_.write(frame);
      return;
    }
    cv::resize(frame, buf_, size_, 0, 0, cv::INTER_AREA);
    writer_.write(buf_);
  }
  ~FootageWriter() { writer_.release(); }

 private:
  cv::VideoWriter writer_;
  cv::Size size_;
  cv::Mat buf_;
};

}  // namespace act::render
