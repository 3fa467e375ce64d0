// act/viewpoint/group_view.hpp: the next best view of a group of people (issue 14 item 2;
// the paper's Sec. IV.A, Eq. 4-6, extended from one skeleton to several).
//
// What a good view of a group is, from first principles (docs/viewpoint.md, "A view for a
// group", has the derivation):
//  (a) every body shows its largest projection: for subject i with joint covariance C_i and
//      an orthographic camera along the unit d, the projected covariance has
//      det = lambda1 lambda2 lambda3 d^T C_i^-1 d (view_descriptor.hpp), so the area of its
//      ellipse is A_i(d) = pi sqrt(det P_d C_i P_d) (P_d the projection onto the image plane);
//  (b) no body hides another: a joint of i whose sight line passes through a capsule of j
//      in front of it (body_model.hpp) is not seen. O_i(d) = hidden fraction of i's joints,
//      seen from a camera at the Eq. 4 radius along d (perspective: at 3-5 m a body hides
//      more of another than an orthographic view says).
//  (c) do not jump between nearly equal views (Eq. 6's idea), and stay within the pitch and
//      height limits (limits.hpp).
// Two descriptors:
//  * GroupViewMethod::pca_union (default: the lower occlusion of the two on the salsa couple,
//    docs/results.md): Eq. 5 on the union of the joints. Its covariance is the
//    mean within-subject covariance plus the between-subject term sum_i w_i (c_i - c)(c_i - c)^T,
//    which adds variance along the line joining the subjects; e3 is therefore perpendicular
//    to that line whenever the separation dominates: the side view of a couple, in which
//    nobody hides anybody. When the two are close (a salsa couple in closed position,
//    0.4 to 0.7 m apart) the within term dominates and e3 may look along the line through both:
//    one hides the other. Eq. 6's gate on the union's lambda2 / lambda3 is kept as is.
//  * GroupViewMethod::visible_spread: maximise J(d) = sum_i A_i(d) (1 - w O_i(d))
//    (the projected area that is actually visible; w = occlusion_weight) over directions
//    sampled on the allowed elevation band (yaw_samples x elevation_samples), with a small
//    cost for flying far around (move_weight: J (1 - move_weight angle / pi) from the
//    camera's current direction), among the directions within max_turn (90 deg) of the
//    camera's (as the single view's nearer_camera sign). The gate (Eq. 6's idea: do not jump between nearly equal
//    views) becomes a ratio of the criterion: the best sample replaces the held direction
//    only when J(best) >= switch_ratio J(held), both evaluated on this frame's poses;
//    epsilon reports that ratio.
// Reachability: the viewpoint turns at most max_step (15 deg) from the camera's direction per
// update, so the drone flies an arc around the group instead of a chord through it.
// Radius: the Eq. 4 radius of the fastest subject, grown so that every joint of the group
// fits the filming camera's field of view with `frame_margin` of the half-width free at each
// border (r >= d.q + |u.q| / tan(hfov/2 (1 - margin)) and the same vertically, q the joint's
// offset from the group centre, u and v the image axes), and so that the viewpoint keeps
// `min_subject_distance` from every subject's centre.
// Per frame: noexcept, no allocation (fixed arrays of MaxSubjects), every output finite.
#pragma once

#include <act/core/camera.hpp>
#include <act/core/error.hpp>
#include <act/core/frames.hpp>
#include <act/core/skeleton.hpp>
#include <act/viewpoint/body_model.hpp>
#include <act/viewpoint/limits.hpp>
#include <act/viewpoint/subject_speed.hpp>
#include <act/viewpoint/viewpoint_selector.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>

namespace act::viewpoint {

enum class GroupViewMethod : std::uint8_t {
  pca_union,       ///< Eq. 5 on the union of the joints, Eq. 6 gate on its eigenvalues (default)
  visible_spread,  ///< sampled: visible projected area of every body, ratio gate
};

constexpr std::string_view to_string(GroupViewMethod m) noexcept {
  return m == GroupViewMethod::pca_union ? "pca_union" : "visible_spread";
}

template <typename Scalar = double>
struct GroupViewParams {
  GroupViewMethod method = GroupViewMethod::pca_union;  ///< measured best on the salsa couple (docs/viewpoint.md)
  /// Eq. 4 (r0, k), Eq. 6 threshold (pca_union), pitch and height limits, hold mode, speed.
  ViewpointParams<Scalar> viewpoint{};
  PinholeCamera<Scalar> camera{};          ///< the filming camera (its field of view sizes the radius)
  Scalar frame_margin = Scalar(0.15);      ///< fraction of the half-width / half-height kept free, [0, 0.9]
  Scalar min_subject_distance = Scalar(2.5);  ///< m, the viewpoint's least distance to any subject centre (>= 0)
  Scalar max_radius = Scalar(15);          ///< m, cap of the grown radius (>= viewpoint.r0)
  int yaw_samples = 36;                    ///< visible_spread: azimuths over 360 deg, [4, 360]
  int elevation_samples = 5;               ///< visible_spread: elevations over the pitch band, [1, 30]
  Scalar occlusion_weight = Scalar(4);     ///< w in J = sum A_i (1 - w O_i), >= 0 (1: only what is seen counts; docs/viewpoint.md)
  Scalar move_weight = Scalar(0.3);        ///< J (1 - m angle/pi) from the camera's direction, [0, 1)
  Scalar max_turn = deg(Scalar(90));       ///< candidates at most this far (rad) from the camera's direction, (0, pi]
  Scalar max_step = deg(Scalar(15));       ///< the viewpoint turns at most this far (rad) from the camera's direction per update, (0, pi]
  Scalar switch_ratio = Scalar(1.15);      ///< visible_spread gate: J(best) / J(held) below this keeps the held view, >= 1

  void validate() const {
    viewpoint.validate();
    camera.validate();
    if (!(frame_margin >= 0 && frame_margin <= Scalar(0.9))) throw InvalidParameter("frame_margin", "must be in [0, 0.9]");
    if (!(min_subject_distance >= 0) || !std::isfinite(min_subject_distance))
      throw InvalidParameter("min_subject_distance", "must be finite and >= 0");
    if (!(max_radius >= viewpoint.r0) || !std::isfinite(max_radius)) throw InvalidParameter("max_radius", "must be finite and >= r0");
    if (yaw_samples < 4 || yaw_samples > 360) throw InvalidParameter("yaw_samples", "must be in [4, 360]");
    if (elevation_samples < 1 || elevation_samples > 30) throw InvalidParameter("elevation_samples", "must be in [1, 30]");
    if (!(occlusion_weight >= 0) || !std::isfinite(occlusion_weight)) throw InvalidParameter("occlusion_weight", "must be finite and >= 0");
    if (!(move_weight >= 0 && move_weight < 1)) throw InvalidParameter("move_weight", "must be in [0, 1)");
    if (!(max_turn > 0 && max_turn <= frames::pi<Scalar>() + Scalar(1e-9))) throw InvalidParameter("max_turn", "must be in (0, pi]");
    if (!(max_step > 0 && max_step <= frames::pi<Scalar>() + Scalar(1e-9))) throw InvalidParameter("max_step", "must be in (0, pi]");
    if (!(switch_ratio >= 1) || !std::isfinite(switch_ratio)) throw InvalidParameter("switch_ratio", "must be finite and >= 1");
  }
};

/// The group's viewpoint: the single-subject Viewpoint (subject_centre = the group centre,
/// best_view = the chosen descriptor's direction, epsilon = its gate value) and what it saw.
template <typename Scalar = double>
struct GroupViewpoint {
  Viewpoint<Scalar> view;
  int subjects = 0;              ///< subjects with a usable pose (>= descriptor.min_valid_joints finite joints)
  Scalar speed_radius = 0;       ///< Eq. 4 radius of the fastest subject (m)
  Scalar fit_radius = 0;         ///< least radius that frames every joint with the margin (m)
  Scalar clear_radius = 0;       ///< least radius that keeps min_subject_distance from every centre (m)
  Scalar occlusion = 0;          ///< predicted mutual occlusion from the viewpoint (body_model.hpp): fraction of the joints hidden
  Scalar score = 0;              ///< J of the chosen direction (m^2); pca_union reports it too
  bool stepped = false;          ///< the direction was limited to max_step from the camera's
};

/// The poses of a group: pointers to the caller's frames (nullptr or an empty pose: absent).
template <typename Scalar = double, int MaxSubjects = 4>
struct GroupPoses {
  std::array<const SkeletonFrame<Scalar>*, MaxSubjects> pose{};
  int count = 0;
};

template <typename Scalar = double, int MaxSubjects = 4>
class GroupViewSelector {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
  using Poses = GroupPoses<Scalar, MaxSubjects>;
  static_assert(MaxSubjects >= 1 && MaxSubjects <= 16, "a group of 1 to 16");

  explicit GroupViewSelector(const GroupViewParams<Scalar>& p = {}) : p_((p.validate(), p)) {
    for (auto& s : speed_) s = SubjectSpeedEstimator<Scalar>(p.viewpoint.speed);
  }
  const GroupViewParams<Scalar>& params() const noexcept { return p_; }

  void reset() noexcept {
    for (auto& s : speed_) s.reset();
    have_previous_ = false;
    last_ = GroupViewpoint<Scalar>{};
  }
  bool has_previous() const noexcept { return have_previous_; }
  const GroupViewpoint<Scalar>& previous() const noexcept { return last_; }

  /// One frame: the (predicted) poses at `time`, the current camera. Subject i's speed
  /// history is kept by index: the caller keeps identities (one index per person).
  GroupViewpoint<Scalar> update(const Poses& poses, Scalar time, const CameraPose<Scalar>& camera) noexcept {
    GroupViewpoint<Scalar> g;
    Viewpoint<Scalar>& vp = g.view;
    const int n = std::min(std::max(poses.count, 0), MaxSubjects);
    // Usable subjects and their speeds (Eq. 4: the fastest one sets the radius).
    std::array<bool, MaxSubjects> use{};
    Scalar speed = 0;
    bool non_finite = false;
    for (int i = 0; i < n; ++i) {
      const SkeletonFrame<Scalar>* f = poses.pose[static_cast<std::size_t>(i)];
      if (f == nullptr) continue;
      int valid = 0;
      for (int j = 0; j < kJointCount; ++j)
        if (f->valid.test(static_cast<std::size_t>(j))) {
          if (!f->positions.col(j).allFinite()) non_finite = true;
          ++valid;
        }
      if (non_finite) break;
      if (valid < p_.viewpoint.descriptor.min_valid_joints) continue;
      use[static_cast<std::size_t>(i)] = true;
      ++g.subjects;
      speed_[static_cast<std::size_t>(i)].update(*f, time);
      const Scalar v = speed_[static_cast<std::size_t>(i)].speed();
      if (std::isfinite(v) && v > speed) speed = v;
    }
    for (int i = 0; i < n && !non_finite; ++i)
      if (use[static_cast<std::size_t>(i)]) bodies_[static_cast<std::size_t>(i)].set(*poses.pose[static_cast<std::size_t>(i)]);
    const bool camera_ok = camera.position.allFinite() && std::isfinite(camera.yaw);
    vp.speed = speed;
    g.speed_radius = radius_from_speed(speed, p_.viewpoint.r0, p_.viewpoint.k);
    if (!std::isfinite(g.speed_radius)) g.speed_radius = p_.viewpoint.r0;

    // Union of the joints: centre and covariance (centred first, as view_descriptor.hpp).
    Vec3 sum = Vec3::Zero();
    int m = 0;
    for (int i = 0; i < n && !non_finite; ++i)
      if (use[static_cast<std::size_t>(i)])
        for (int j = 0; j < kJointCount; ++j)
          if (poses.pose[static_cast<std::size_t>(i)]->valid.test(static_cast<std::size_t>(j))) {
            sum += poses.pose[static_cast<std::size_t>(i)]->positions.col(j);
            ++m;
          }
    const Vec3 centre = m > 0 ? Vec3(sum / Scalar(m)) : have_previous_ ? last_.view.subject_centre
                                                       : camera_ok     ? camera.position
                                                                       : Vec3::Zero();
    vp.subject_centre = centre;
    centre_ = centre;
    const Vec3 from_camera = camera_ok ? Vec3(camera.position - centre) : Vec3::Zero();
    const Scalar fc = from_camera.norm();
    const Vec3 camera_dir = fc > Scalar(1e-9) ? Vec3(from_camera / fc) : Vec3::Zero();
    const Vec3 previous_dir = have_previous_ ? last_.view.direction : camera_dir.squaredNorm() > 0 ? camera_dir : Vec3::UnitX();
    const Scalar fallback_azimuth = camera_dir.head(2).norm() > Scalar(1e-9) ? std::atan2(camera_dir.y(), camera_dir.x())
                                                                             : std::atan2(previous_dir.y(), previous_dir.x());
    vp.descriptor_status = non_finite ? DescriptorStatus::non_finite
                           : g.subjects == 0 ? DescriptorStatus::too_few_joints
                                             : DescriptorStatus::ok;
    ViewpointStatus skip = ViewpointStatus::ok;
    Vec3 dir = previous_dir;
    if (!camera_ok || non_finite) {
      skip = ViewpointStatus::invalid_input;
    } else if (g.subjects == 0) {
      skip = ViewpointStatus::degenerate_pose;
    } else {
      const Vec3 side_ref = camera_dir.squaredNorm() > 0 ? camera_dir : previous_dir;
      if (p_.method == GroupViewMethod::pca_union) {
        Mat3 C = Mat3::Zero();
        for (int i = 0; i < n; ++i)
          if (use[static_cast<std::size_t>(i)])
            for (int j = 0; j < kJointCount; ++j)
              if (poses.pose[static_cast<std::size_t>(i)]->valid.test(static_cast<std::size_t>(j))) {
                const Vec3 q = poses.pose[static_cast<std::size_t>(i)]->positions.col(j) - centre;
                C.noalias() += q * q.transpose();
              }
        C /= Scalar(m);
        Eigen::SelfAdjointEigenSolver<Mat3> es;
        es.computeDirect(C);
        const Mat3& V = es.eigenvectors();
        Vec3 e1 = V.col(2).normalized(), e2 = V.col(1).normalized();
        Vec3 e3 = e1.cross(e2).normalized();
        const Scalar l1 = e1.dot(C * e1), l2 = e2.dot(C * e2), l3 = std::max(Scalar(0), e3.dot(C * e3));
        if (!(l1 >= p_.viewpoint.descriptor.min_extent_m * p_.viewpoint.descriptor.min_extent_m) ||
            !(l2 >= p_.viewpoint.descriptor.collinear_ratio * l1) || !e3.allFinite()) {
          skip = ViewpointStatus::degenerate_pose;
          vp.descriptor_status = DescriptorStatus::collinear;
        } else {
          if (e3.dot(side_ref) < 0) e3 = -e3;
          vp.eigenvalues = Vec3(l1, l2, std::min(l3, l2));
          vp.epsilon = l2 >= p_.viewpoint.descriptor.epsilon_cap * l3 ? p_.viewpoint.descriptor.epsilon_cap : l2 / l3;
          vp.best_view = e3;
          if (vp.epsilon < p_.viewpoint.epsilon_threshold) skip = ViewpointStatus::gated_ambiguous;
          else dir = e3;
        }
      } else {
        // Sampled: the allowed elevation band of the pitch limits (the height is applied below).
        const Scalar e_lo = -p_.viewpoint.max_pitch, e_hi = -p_.viewpoint.min_pitch;
        // Candidates within max_turn of the camera's direction (the nearer_camera rule of the
        // single view: a viewpoint across the group is reached only by a straight segment
        // through the people, which the safety sphere rejects), the cost of moving counted
        // from the camera too; the gate keeps the held side when the two side views of a
        // couple seen along the line through both are nearly equal.
        const Vec3 move_ref = side_ref;
        const Scalar cos_turn = std::cos(p_.max_turn);
        // Occlusion is judged from a camera at the Eq. 4 radius (perspective: at 3-5 m a
        // body hides more of the other than in an orthographic view).
        const Scalar eye_radius = g.speed_radius;
        Scalar best = -1;
        Vec3 best_d = side_ref;
        for (int a = 0; a < p_.yaw_samples; ++a) {
          const Scalar yaw = Scalar(2) * frames::pi<Scalar>() * Scalar(a) / Scalar(p_.yaw_samples);
          for (int e = 0; e < p_.elevation_samples; ++e) {
            const Scalar el = p_.elevation_samples == 1 ? Scalar(0.5) * (e_lo + e_hi)
                                                        : e_lo + (e_hi - e_lo) * Scalar(e) / Scalar(p_.elevation_samples - 1);
            const Vec3 d = frames::direction_from_yaw_pitch(yaw, el);
            if (d.dot(move_ref) < cos_turn - Scalar(1e-9)) continue;
            Scalar occ = 0;
            const Scalar J = score(poses, use, n, d, occ, eye_radius) * move_factor(d, move_ref);
            if (J > best) {
              best = J;
              best_d = d;
            }
          }
        }
        Scalar occ_held = 0;
        const Scalar held = score(poses, use, n, previous_dir, occ_held, eye_radius) * move_factor(previous_dir, move_ref);
        vp.best_view = best_d;
        vp.epsilon = held > 0 ? std::min(best / held, p_.viewpoint.descriptor.epsilon_cap) : p_.viewpoint.descriptor.epsilon_cap;
        if (have_previous_ && vp.epsilon < p_.switch_ratio) skip = ViewpointStatus::gated_ambiguous;
        else dir = best_d;
      }
    }
    if (skip != ViewpointStatus::ok && p_.viewpoint.hold == HoldMode::position && have_previous_) {
      const Vec3 off = last_.view.position - centre;
      if (off.norm() > Scalar(1e-6)) dir = off.normalized();
    }
    if (skip == ViewpointStatus::degenerate_pose || skip == ViewpointStatus::invalid_input) vp.best_view = dir;
    // Turn toward the chosen direction at most max_step from the camera's direction: the
    // viewpoint is then a point the drone reaches along an arc around the group, never one
    // across it (whose straight segment would cross the people's spheres), and a segment
    // of a few metres stays feasible from a flown state that is still accelerating.
    if (camera_dir.squaredNorm() > 0 && p_.max_step < frames::pi<Scalar>()) {
      const Scalar ang = std::atan2(camera_dir.cross(dir).norm(), camera_dir.dot(dir));
      if (ang > p_.max_step) {
        Vec3 axis = camera_dir.cross(dir);
        if (axis.norm() < Scalar(1e-9)) axis = Vec3::UnitZ();  // opposite: turn about the vertical
        dir = Eigen::AngleAxis<Scalar>(p_.max_step, axis.normalized()) * camera_dir;
        g.stepped = true;
      }
    }

    // Radius and limits: the limits depend on the radius (height), the fit on the direction.
    bool pc = false, hc = false;
    Scalar r = g.speed_radius;
    Vec3 d = detail::limit_direction<Scalar>(dir, centre, r, fallback_azimuth, p_.viewpoint, pc, hc);
    for (int it = 0; it < 3; ++it) {
      g.fit_radius = g.subjects > 0 ? fit_radius(poses, use, n, centre, d) : Scalar(0);
      g.clear_radius = g.subjects > 0 ? clear_radius(poses, use, n, centre, d) : Scalar(0);
      r = std::min(p_.max_radius, std::max(g.speed_radius, std::max(g.fit_radius, g.clear_radius)));
      d = detail::limit_direction<Scalar>(dir, centre, r, fallback_azimuth, p_.viewpoint, pc, hc);
    }
    vp.radius = r;
    vp.direction = d;
    vp.pitch_clamped = pc;
    vp.height_clamped = hc;
    vp.position = centre + r * d;
    frames::yaw_pitch_from_direction<Scalar>(-vp.direction, vp.yaw, vp.gimbal_pitch);
    vp.held = skip != ViewpointStatus::ok;
    vp.status = skip != ViewpointStatus::ok ? skip
                : hc                        ? ViewpointStatus::clamped_height
                : pc                        ? ViewpointStatus::clamped_pitch
                                            : ViewpointStatus::ok;
    if (g.subjects > 0 && !non_finite) g.score = score(poses, use, n, d, g.occlusion, r);
    if (!vp.position.allFinite() || !std::isfinite(g.score)) {
      g = last_;
      g.view.status = ViewpointStatus::invalid_input;
      g.view.held = true;
      return g;
    }
    last_ = g;
    have_previous_ = true;
    return g;
  }

  /// J(d) = sum_i A_i(d) (1 - w O_i(d)) (m^2; A_i orthographic along d, O_i seen from the
  /// camera at centre + eye_radius d) and the joint-weighted occlusion O of the whole group,
  /// for the poses of the last update().
  Scalar score(const Poses& poses, const std::array<bool, MaxSubjects>& use, int n, const Vec3& d, Scalar& occlusion,
               Scalar eye_radius) const noexcept {
    const Vec3 eye = centre_ + eye_radius * d;
    // Image axes of an orthographic camera looking along -d: u horizontal, v = d x u.
    Vec3 u = Vec3::UnitZ().cross(d);
    if (u.norm() < Scalar(1e-6)) u = Vec3::UnitX();
    u.normalize();
    const Vec3 v = d.cross(u);
    Scalar J = 0;
    int hidden_all = 0, valid_all = 0;
    for (int i = 0; i < n; ++i) {
      if (!use[static_cast<std::size_t>(i)]) continue;
      const SkeletonFrame<Scalar>& f = *poses.pose[static_cast<std::size_t>(i)];
      Scalar su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
      int k = 0, hidden = 0;
      for (int j = 0; j < kJointCount; ++j) {
        if (!f.valid.test(static_cast<std::size_t>(j))) continue;
        const Vec3& p = f.positions.col(j);
        const Scalar a = u.dot(p), b = v.dot(p);
        su += a;
        sv += b;
        suu += a * a;
        svv += b * b;
        suv += a * b;
        ++k;
        for (int o = 0; o < n; ++o)
          if (o != i && use[static_cast<std::size_t>(o)] && hidden_by<Scalar>(eye, p, bodies_[static_cast<std::size_t>(o)])) {
            ++hidden;
            break;
          }
      }
      if (k == 0) continue;
      const Scalar mu = su / Scalar(k), mv = sv / Scalar(k);
      const Scalar cuu = suu / Scalar(k) - mu * mu, cvv = svv / Scalar(k) - mv * mv, cuv = suv / Scalar(k) - mu * mv;
      const Scalar area = frames::pi<Scalar>() * std::sqrt(std::max(Scalar(0), cuu * cvv - cuv * cuv));
      const Scalar O = Scalar(hidden) / Scalar(k);
      J += area * std::max(Scalar(0), Scalar(1) - p_.occlusion_weight * O);
      hidden_all += hidden;
      valid_all += k;
    }
    occlusion = valid_all > 0 ? Scalar(hidden_all) / Scalar(valid_all) : Scalar(0);
    return J;
  }

 private:
  Scalar move_factor(const Vec3& d, const Vec3& ref) const noexcept {
    if (!(ref.squaredNorm() > 0)) return 1;
    const Scalar ang = std::atan2(d.cross(ref).norm(), d.dot(ref));  // [0, pi]
    return Scalar(1) - p_.move_weight * ang / frames::pi<Scalar>();
  }

  /// Least r with every used joint inside the field of view (margin) from centre + r d.
  Scalar fit_radius(const Poses& poses, const std::array<bool, MaxSubjects>& use, int n, const Vec3& c, const Vec3& d) const noexcept {
    Vec3 u = Vec3::UnitZ().cross(d);
    if (u.norm() < Scalar(1e-6)) u = Vec3::UnitX();
    u.normalize();
    const Vec3 v = d.cross(u);
    const Scalar th = std::tan(Scalar(0.5) * p_.camera.horizontal_fov) * (Scalar(1) - p_.frame_margin);
    const Scalar tv = th / p_.camera.aspect();
    Scalar r = 0;
    for (int i = 0; i < n; ++i) {
      if (!use[static_cast<std::size_t>(i)]) continue;
      const SkeletonFrame<Scalar>& f = *poses.pose[static_cast<std::size_t>(i)];
      for (int j = 0; j < kJointCount; ++j) {
        if (!f.valid.test(static_cast<std::size_t>(j))) continue;
        const Vec3 q = f.positions.col(j) - c;
        r = std::max(r, d.dot(q) + std::max(std::abs(u.dot(q)) / th, std::abs(v.dot(q)) / tv));
      }
    }
    return r;
  }

  /// Least r with |c + r d - c_i| >= min_subject_distance for every used subject centre c_i.
  Scalar clear_radius(const Poses& poses, const std::array<bool, MaxSubjects>& use, int n, const Vec3& c, const Vec3& d) const noexcept {
    Scalar r = 0;
    const Scalar D = p_.min_subject_distance;
    for (int i = 0; i < n; ++i) {
      if (!use[static_cast<std::size_t>(i)]) continue;
      Vec3 ci;
      if (!centroid(*poses.pose[static_cast<std::size_t>(i)], ci)) continue;
      const Vec3 q = c - ci;
      const Scalar b = d.dot(q), disc = b * b - (q.squaredNorm() - D * D);
      if (disc > 0) r = std::max(r, -b + std::sqrt(disc));
    }
    return r;
  }

  GroupViewParams<Scalar> p_;
  std::array<SubjectSpeedEstimator<Scalar>, MaxSubjects> speed_;
  std::array<BodyCapsules<Scalar>, MaxSubjects> bodies_{};  ///< of the current update's poses
  Vec3 centre_ = Vec3::Zero();                               ///< the current update's group centre
  GroupViewpoint<Scalar> last_{};
  bool have_previous_ = false;
};

}  // namespace act::viewpoint
