// act/perception/stereo_renderer.hpp: a synthetic rectified stereo pair of a person,
// for tests and for perception in the simulator loop.
//
// The body is a set of capsules along the limbs of a 13-joint pose (plus a torso, a head
// sphere and a pelvis bar), standing on a textured ground plane (z = 0 in W) in front of
// a textured wall. Every surface carries a solid (3D) value-noise texture evaluated at the
// hit point in W, so both cameras see the same texture where they see the same point,
// which is what a stereo matcher relies on; shading is Lambertian (view independent) for
// the same reason. Rendering is ray casting with the nearest hit kept per ray (a z-buffer
// by construction), 2x2 supersampled against aliasing, with Gaussian sensor noise drawn
// afresh for every frame: its seed mixes the params' seed, the frame counter (calls to
// render() since construction or reset()) and the camera, so consecutive frames of a
// static scene get independent noise, and a run (or a reset()) repeats byte for byte. Outputs: left/right BGR images, the ground-truth depth
// of the left camera (Z in the rectified frame R) and the ground-truth 2D keypoints.
//
// Region of interest (for perception in the simulator loop, act/perception/
// rendered_perception.hpp): with `region` set, only the body's box in the left image,
// widened by the given margins, is ray cast in both images; the rest is a flat grey with
// no depth (+inf). A consumer that reads only pixels inside those margins (the keypoint
// depth fast path, whose crops reach max_disparity + a few px left of a keypoint and a few
// px to the other sides) sees the same scene as with the whole frame, at a fraction of
// the cost (bench/perception). The sensor noise is drawn for the region only (from its
// top-left corner, so a pixel's draw depends on the region's size).
#pragma once

#include <act/core/error.hpp>
#include <act/core/skeleton.hpp>
#include <act/perception/keypoint_depth.hpp>
#include <act/perception/stereo_camera.hpp>

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace act::perception {

struct StereoRendererParams {
  cv::Size size{752, 480};
  double fx = 460, fy = 460;    ///< px (about 78 degrees horizontal field of view)
  double cx = 375.5, cy = 239.5;
  double baseline_m = 0.25;
  int supersample = 2;          ///< SxS rays per pixel
  double noise_sigma = 1.0;     ///< grey levels, per pixel and camera
  std::uint32_t seed = 1;
  double wall_distance_m = 14;  ///< horizontal distance of the back wall from the camera
  double light_elevation_deg = 50;
  double light_azimuth_deg = 30;  ///< relative to the camera's horizontal forward axis
  /// Render only the body's box (left camera) widened by these margins (px); the default
  /// (all -1) renders the whole frame. Left: towards smaller x (the disparity band).
  struct Region {
    int left = -1, right = -1, top = -1, bottom = -1;
    bool enabled() const noexcept { return left >= 0; }
  } region;

  void validate() const {
    if (size.width < 16 || size.height < 16) throw InvalidParameter("StereoRendererParams.size", "at least 16x16");
    if (!(fx > 0) || !(fy > 0)) throw InvalidParameter("StereoRendererParams.fx", "must be positive");
    if (!(baseline_m > 0)) throw InvalidParameter("StereoRendererParams.baseline_m", "must be positive");
    if (supersample < 1 || supersample > 4) throw InvalidParameter("StereoRendererParams.supersample", "1..4");
    if (!(noise_sigma >= 0)) throw InvalidParameter("StereoRendererParams.noise_sigma", "must be >= 0");
    if (!(wall_distance_m > 1)) throw InvalidParameter("StereoRendererParams.wall_distance_m", "must be > 1 m");
    const bool any = region.left >= 0 || region.right >= 0 || region.top >= 0 || region.bottom >= 0;
    if (any && (region.left < 0 || region.right < 0 || region.top < 0 || region.bottom < 0))
      throw InvalidParameter("StereoRendererParams.region", "all four margins >= 0 (or all -1: the whole frame)");
  }
  StereoCamera camera() const { return StereoCamera::rectified(fx, fy, cx, cy, baseline_m, size); }
};

/// One rendered pair and its ground truth.
struct RenderedStereoPair {
  cv::Mat left, right;     ///< CV_8UC3, rectified
  cv::Mat depth;           ///< CV_32F, Z in R of the left camera at pixel centres (+inf: sky)
  KeypointPixels keypoints{};  ///< projection of the joints into the left camera
  JointMask in_view;       ///< projected inside the image, in front of the camera
  JointMask visible;       ///< in view and not hidden behind another body part
  std::array<double, kJointCount> joint_depth{};  ///< Z of each joint centre in R
  cv::Rect region;         ///< the part of both images that was rendered (the whole frame by default)
};

namespace detail {

struct Capsule {
  Eigen::Vector3d a, b;
  double r;
  int part;  ///< tint index
};

inline double hash01(std::int64_t x, std::int64_t y, std::int64_t z, std::uint32_t seed) noexcept {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull ^ seed;
  h ^= h >> 31;
  h *= 0xD6E8FEB86659FD93ull;
  h ^= h >> 32;
  return static_cast<double>(h & 0xFFFFFF) / double(0xFFFFFF);
}

/// Trilinear value noise of one octave with cell size `cell` (m).
inline double value_noise(const Eigen::Vector3d& p, double cell, std::uint32_t seed) noexcept {
  const Eigen::Vector3d q = p / cell;
  const double fx = std::floor(q.x()), fy = std::floor(q.y()), fz = std::floor(q.z());
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy), iz = static_cast<std::int64_t>(fz);
  auto s = [](double t) { return t * t * (3 - 2 * t); };
  const double tx = s(q.x() - fx), ty = s(q.y() - fy), tz = s(q.z() - fz);
  double v = 0;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
    v += (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * (dz ? tz : 1 - tz) * hash01(ix + dx, iy + dy, iz + dz, seed);
  }
  return v;
}

/// Solid texture in [0, 1]: three octaves (2, 5, 13 cm), contrast like printed cloth.
inline double texture(const Eigen::Vector3d& p, std::uint32_t seed) noexcept {
  const double v = 0.5 * value_noise(p, 0.02, seed) + 0.3 * value_noise(p, 0.05, seed + 1) +
                   0.2 * value_noise(p, 0.13, seed + 2);
  return std::clamp(0.5 + 1.6 * (v - 0.5), 0.0, 1.0);
}

/// Nearest intersection t > 0 of the ray o + t d (|d| = 1) with a capsule; normal out.
inline bool intersect_capsule(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Capsule& c, double& t,
                              Eigen::Vector3d& n) noexcept {
  const Eigen::Vector3d ba = c.b - c.a, oa = o - c.a;
  const double baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa), rdoa = d.dot(oa), oaoa = oa.dot(oa);
  double a = baba - bard * bard, b = baba * rdoa - baoa * bard, cc = baba * oaoa - baoa * baoa - c.r * c.r * baba;
  double h = b * b - a * cc;
  if (baba > 1e-12 && h >= 0 && a > 1e-12) {
    const double tt = (-b - std::sqrt(h)) / a;
    const double y = baoa + tt * bard;
    if (y > 0 && y < baba && tt > 0) {
      t = tt;
      n = (oa + tt * d - ba * y / baba).normalized();
      return true;
    }
  }
  // caps: spheres at a or b
  bool hit = false;
  for (const Eigen::Vector3d* e : {&c.a, &c.b}) {
    const Eigen::Vector3d oc = o - *e;
    const double bb = oc.dot(d), c2 = oc.dot(oc) - c.r * c.r, hh = bb * bb - c2;
    if (hh < 0) continue;
    const double tt = -bb - std::sqrt(hh);
    if (tt > 0 && (!hit || tt < t)) {
      t = tt;
      n = (oc + tt * d) / c.r;
      hit = true;
    }
  }
  return hit;
}

}  // namespace detail

/// Renders rectified stereo pairs of a 13-joint pose. Reuses its output buffers.
class StereoRenderer {
 public:
  explicit StereoRenderer(const StereoRendererParams& p = {}) : p_(p) { p.validate(); }
  const StereoRendererParams& params() const noexcept { return p_; }

  /// Restarts the frame counter: the next render() draws the first frame's sensor noise again.
  void reset() noexcept { frame_ = 0; }
  /// Frames rendered since construction or reset() (the noise's frame index of the next one).
  std::uint64_t frame_index() const noexcept { return frame_; }

  /// The sensor-noise seed of camera `c` (0 left, 1 right) at frame `frame`: splitmix64 of
  /// the three, so neighbouring frames and the two cameras draw unrelated streams.
  static std::uint64_t noise_seed(std::uint32_t seed, std::uint64_t frame, int c) noexcept {
    std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) ^ (frame * 2 + static_cast<std::uint64_t>(c & 1));
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return z ? z : 1;  // cv::RNG replaces a zero state by its own default
  }
  StereoCamera camera() const { return p_.camera(); }

  /// Limb radius used for a joint's own body part (m): how far the visible surface at
  /// a keypoint lies in front of the joint centre, at most.
  static double joint_radius(Joint j) noexcept {
    switch (j) {
      case Joint::head: return 0.11;
      case Joint::nose: return 0.03;
      case Joint::hip: return 0.14;
      case Joint::left_shoulder: case Joint::right_shoulder: return 0.07;
      case Joint::left_elbow: case Joint::right_elbow: return 0.05;
      case Joint::left_hand: case Joint::right_hand: return 0.04;
      case Joint::left_knee: case Joint::right_knee: return 0.065;
      case Joint::left_foot: case Joint::right_foot: return 0.055;
    }
    return 0.1;
  }

  /// Renders `pose` (W, valid joints only are drawn) seen from a rectified left camera at
  /// T_WR, the right camera baseline_m along R's x axis. Advances the frame counter (the
  /// sensor noise's), also when an allocation throws.
  void render(const SkeletonFrame<double>& pose, const Transform<double, frame::W, frame::R>& T_WR,
              RenderedStereoPair& out) {
    const std::uint64_t fi = frame_++;
    build_body(pose);
    const StereoCamera cam = camera();
    const auto T_RW = T_WR.inverse();
    out.left.create(p_.size, CV_8UC3);
    out.right.create(p_.size, CV_8UC3);
    out.depth.create(p_.size, CV_32F);
    // Ground truth keypoints.
    out.in_view.reset();
    out.visible.reset();
    for (int j = 0; j < kJointCount; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      out.keypoints[ju] = {-1.f, -1.f};
      out.joint_depth[ju] = std::numeric_limits<double>::quiet_NaN();
      if (!pose.valid.test(ju)) continue;
      const Eigen::Vector3d pr = T_RW.apply(pose.positions.col(j));
      double x, y;
      if (!cam.project(pr, x, y)) continue;
      out.keypoints[ju] = {static_cast<float>(x), static_cast<float>(y)};
      out.joint_depth[ju] = pr.z();
      out.in_view.set(ju, x >= 0 && y >= 0 && x <= p_.size.width - 1 && y <= p_.size.height - 1);
    }
    const cv::Rect full(0, 0, p_.size.width, p_.size.height);
    out.region = full;
    if (p_.region.enabled()) {
      const cv::Rect b = body_box(T_WR);
      out.region = b.empty() ? cv::Rect()
                             : cv::Rect(cv::Point(b.x - p_.region.left, b.y - p_.region.top),
                                        cv::Point(b.br().x + p_.region.right, b.br().y + p_.region.bottom)) & full;
    }
    for (int c = 0; c < 2; ++c) {
      Transform<double, frame::W, frame::R> T = T_WR;
      T.translation = T_WR.apply(Eigen::Vector3d(c == 0 ? 0.0 : p_.baseline_m, 0, 0));
      render_view(T, out.region, c == 0 ? out.left : out.right, c == 0 ? &out.depth : nullptr,
                  noise_seed(p_.seed, fi, c));
    }
    // Visible: the rendered depth at the joint's pixel is that of its own body part. The
    // head joint is the top of the head, on the silhouette: its sphere's centre is tested.
    for (int j = 0; j < kJointCount; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (!out.in_view.test(ju)) continue;
      cv::Point2f k = out.keypoints[ju];
      if (static_cast<Joint>(j) == Joint::head && head_centre_valid_) {
        double x, y;
        if (cam.project(Eigen::Vector3d(T_RW.apply(head_centre_)), x, y) && x >= 0 && y >= 0 && x <= p_.size.width - 1 &&
            y <= p_.size.height - 1)
          k = {static_cast<float>(x), static_cast<float>(y)};
      }
      if (!out.region.contains(cv::Point(static_cast<int>(std::lround(k.x)), static_cast<int>(std::lround(k.y))))) continue;
      const float z = out.depth.at<float>(static_cast<int>(std::lround(k.y)), static_cast<int>(std::lround(k.x)));
      out.visible.set(ju, std::abs(z - out.joint_depth[ju]) <= joint_radius(static_cast<Joint>(j)) + 0.03);
    }
  }

 private:
  void build_body(const SkeletonFrame<double>& f) {
    n_caps_ = 0;
    head_centre_valid_ = false;
    auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, int part) {
      if (n_caps_ < caps_.size()) caps_[n_caps_++] = {a, b, r, part};
    };
    auto ok = [&](Joint j) { return f.is_valid(j); };
    auto P = [&](Joint j) { return Eigen::Vector3d(f.position(j)); };
    const double limb_r[12] = {0, 0.06, 0.05, 0.04, 0.05, 0.04, 0, 0, 0, 0.055, 0, 0.055};
    // limbs of kLimbs: arms and shins directly; the thighs from the hip joints below.
    for (int i = 0; i < kLimbCount; ++i) {
      const Limb& l = kLimbs[static_cast<std::size_t>(i)];
      if (limb_r[i] > 0 && ok(l.a) && ok(l.b)) add(P(l.a), P(l.b), limb_r[i], i < 6 ? 1 : 2);
    }
    if (ok(Joint::left_shoulder) && ok(Joint::right_shoulder) && ok(Joint::hip)) {
      const Eigen::Vector3d neck = 0.5 * (P(Joint::left_shoulder) + P(Joint::right_shoulder));
      const Eigen::Vector3d lat = (P(Joint::left_shoulder) - P(Joint::right_shoulder)).normalized();
      const Eigen::Vector3d up = (neck - P(Joint::hip)).normalized();
      add(neck - 0.08 * up, P(Joint::hip) + 0.04 * up, 0.14, 1);  // torso
      const Eigen::Vector3d lh = P(Joint::hip) + 0.09 * lat - 0.03 * up, rh = P(Joint::hip) - 0.09 * lat - 0.03 * up;
      add(lh, rh, 0.1, 2);  // pelvis
      if (ok(Joint::left_knee)) add(lh, P(Joint::left_knee), 0.075, 2);
      if (ok(Joint::right_knee)) add(rh, P(Joint::right_knee), 0.075, 2);
      if (ok(Joint::head)) {
        const Eigen::Vector3d hu = (P(Joint::head) - neck).normalized();
        const Eigen::Vector3d hc = P(Joint::head) - 0.11 * hu;
        add(hc, hc, 0.11, 3);           // head
        head_centre_ = hc;
        head_centre_valid_ = true;
        add(neck, hc, 0.055, 3);        // neck
      }
    }
    // feet: a short capsule forward of the ankle (towards the toes, along the horizontal
    // direction the body faces)
    if (ok(Joint::left_shoulder) && ok(Joint::right_shoulder)) {
      const Eigen::Vector3d lat = P(Joint::left_shoulder) - P(Joint::right_shoulder);
      const Eigen::Vector3d fwd = Eigen::Vector3d(lat.y(), -lat.x(), 0).normalized();  // left x up
      for (Joint j : {Joint::left_foot, Joint::right_foot})
        if (ok(j)) add(P(j) - Eigen::Vector3d(0, 0, 0.03), P(j) + 0.14 * fwd - Eigen::Vector3d(0, 0, 0.05), 0.04, 2);
    }
  }

  /// The image box (px) one capsule can cover in a camera at T_RW (world -> camera),
  /// conservative: over the box [X - r, X + r] x [Z - r, Z + r] around each end, x / Z is
  /// extreme at a corner, and the capsule lies in the convex hull of its end spheres; one
  /// pixel more on each side for the supersampling offsets. The whole frame when an end
  /// sphere reaches within 5 cm of the camera plane.
  cv::Rect capsule_box(const Transform<double, frame::R, frame::W>& T_RW, const detail::Capsule& c) const {
    const cv::Rect full(0, 0, p_.size.width, p_.size.height);
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const Eigen::Vector3d* e : {&c.a, &c.b}) {
      const Eigen::Vector3d pr = T_RW.apply(*e);
      if (pr.z() - c.r < 0.05) return full;
      for (double dz : {-c.r, c.r})
        for (double dxy : {-c.r, c.r}) {
          const double z = pr.z() + dz;
          const double x = p_.fx * (pr.x() + dxy) / z + p_.cx, y = p_.fy * (pr.y() + dxy) / z + p_.cy;
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
    }
    auto clampi = [](double v) { return static_cast<int>(std::clamp(v, -1e5, 1e5)); };
    return cv::Rect(cv::Point(clampi(std::floor(x0)) - 1, clampi(std::floor(y0)) - 1),
                    cv::Point(clampi(std::ceil(x1)) + 2, clampi(std::ceil(y1)) + 2)) & full;
  }

  /// The image box (px) the body can cover in a camera at T_WR (union of capsule_box);
  /// empty without a body.
  cv::Rect body_box(const Transform<double, frame::W, frame::R>& T_WR) const {
    const auto T_RW = T_WR.inverse();
    cv::Rect box;
    for (std::size_t i = 0; i < n_caps_; ++i) {
      const cv::Rect b = capsule_box(T_RW, caps_[i]);
      box = box.empty() ? b : (b.empty() ? box : (box | b));
    }
    return box;
  }

  void render_view(const Transform<double, frame::W, frame::R>& T_WR, const cv::Rect& region, cv::Mat& img,
                   cv::Mat* depth, std::uint64_t noise_state) {
    if (region.width != p_.size.width || region.height != p_.size.height) {
      img.setTo(cv::Scalar::all(128));
      if (depth) depth->setTo(std::numeric_limits<float>::infinity());
    }
    const int S = p_.supersample;
    const Eigen::Vector3d o = T_WR.translation;
    const Eigen::Matrix3d& Rm = T_WR.rotation;
    // Horizontal forward of the camera and the wall plane n . p = w.
    Eigen::Vector3d fwd = Rm.col(2);
    fwd.z() = 0;
    if (fwd.norm() < 1e-6) fwd = Eigen::Vector3d::UnitX();
    fwd.normalize();
    const double wall = fwd.dot(o) + p_.wall_distance_m;
    const double el = p_.light_elevation_deg * frames::pi<double>() / 180,
                 az = p_.light_azimuth_deg * frames::pi<double>() / 180;
    const Eigen::Vector3d left_h(-fwd.y(), fwd.x(), 0);
    const Eigen::Vector3d light =
        (std::cos(el) * (std::cos(az) * -fwd + std::sin(az) * left_h) + std::sin(el) * Eigen::Vector3d::UnitZ()).normalized();
    // Image box of each capsule: a ray tests only the capsules whose box holds its pixel.
    const auto T_RW = T_WR.inverse();
    for (std::size_t i = 0; i < n_caps_; ++i) cap_box_[i] = capsule_box(T_RW, caps_[i]);
    std::array<std::uint8_t, 24> row_caps{};
    static const double tint[4][3] = {{0.75, 0.8, 0.85}, {0.35, 0.55, 0.95}, {0.7, 0.45, 0.3}, {0.55, 0.7, 0.9}};
    for (int y = region.y; y < region.y + region.height; ++y) {
      cv::Vec3b* row = img.ptr<cv::Vec3b>(y);
      float* drow = depth ? depth->ptr<float>(y) : nullptr;
      std::size_t n_row = 0;  // capsules whose box spans this row
      for (std::size_t i = 0; i < n_caps_; ++i)
        if (y >= cap_box_[i].y && y < cap_box_[i].y + cap_box_[i].height) row_caps[n_row++] = static_cast<std::uint8_t>(i);
      for (int x = region.x; x < region.x + region.width; ++x) {
        std::array<std::uint8_t, 24> here{};
        std::size_t n_here = 0;
        for (std::size_t k = 0; k < n_row; ++k) {
          const cv::Rect& b = cap_box_[row_caps[k]];
          if (x >= b.x && x < b.x + b.width) here[n_here++] = row_caps[k];
        }
        Eigen::Vector3d acc = Eigen::Vector3d::Zero();
        for (int s = -1; s < S * S; ++s) {  // s = -1: the centre ray, for the depth only
          if (s < 0 && !drow) continue;
          const double u = s < 0 ? x : x + (s % S + 0.5) / S - 0.5, v = s < 0 ? y : y + (s / S + 0.5) / S - 0.5;
          const Eigen::Vector3d dr((u - p_.cx) / p_.fx, (v - p_.cy) / p_.fy, 1.0);
          const Eigen::Vector3d d = (Rm * dr).normalized();
          double t = std::numeric_limits<double>::infinity();
          Eigen::Vector3d n(0, 0, 1);
          int part = -1;
          for (std::size_t k = 0; k < n_here; ++k) {
            const detail::Capsule& c = caps_[here[k]];
            double tc;
            Eigen::Vector3d nc;
            if (detail::intersect_capsule(o, d, c, tc, nc) && tc < t) t = tc, n = nc, part = c.part;
          }
          if (d.z() < -1e-9) {  // ground z = 0
            const double tg = -o.z() / d.z();
            if (tg > 0 && tg < t) t = tg, n = Eigen::Vector3d::UnitZ(), part = 0;
          }
          const double dn = d.dot(fwd);
          if (dn > 1e-9) {
            const double tw = (wall - fwd.dot(o)) / dn;
            if (tw > 0 && tw < t) t = tw, n = -fwd, part = 0;
          }
          if (s < 0) {
            drow[x] = std::isfinite(t) ? static_cast<float>(t * d.dot(Rm.col(2))) : std::numeric_limits<float>::infinity();
            continue;
          }
          if (part < 0) {
            acc += Eigen::Vector3d(0.95, 0.85, 0.8) * 0.9;  // sky
            continue;
          }
          const Eigen::Vector3d hit = o + t * d;
          const double tex = detail::texture(hit, p_.seed + static_cast<std::uint32_t>(part) * 101u);
          const double shade = 0.35 + 0.65 * std::max(0.0, n.dot(light));
          const double a = (0.15 + 0.85 * tex) * shade;
          acc += a * Eigen::Vector3d(tint[part][0], tint[part][1], tint[part][2]);
        }
        acc /= double(S * S);
        row[x] = cv::Vec3b(static_cast<uchar>(std::clamp(acc.x() * 255, 0.0, 255.0)),
                           static_cast<uchar>(std::clamp(acc.y() * 255, 0.0, 255.0)),
                           static_cast<uchar>(std::clamp(acc.z() * 255, 0.0, 255.0)));
      }
    }
    if (p_.noise_sigma > 0 && !region.empty()) {
      noise_.create(p_.size, CV_16SC3);
      cv::Mat n = noise_(region), dst = img(region);
      cv::RNG rng(noise_state);
      rng.fill(n, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(p_.noise_sigma));
      cv::add(dst, n, dst, cv::noArray(), CV_8UC3);
    }
  }

  StereoRendererParams p_;
  std::array<detail::Capsule, 24> caps_{};
  std::array<cv::Rect, 24> cap_box_{};
  std::size_t n_caps_ = 0;
  Eigen::Vector3d head_centre_ = Eigen::Vector3d::Zero();
  bool head_centre_valid_ = false;
  cv::Mat noise_;
  std::uint64_t frame_ = 0;  ///< sensor-noise frame index (render() calls since reset())
};

}  // namespace act::perception
