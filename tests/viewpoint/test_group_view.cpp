// The view of a group (act/viewpoint/group_view.hpp) and the body model behind its occlusion
// (act/viewpoint/body_model.hpp), on constructed people with known geometry: who hides whom
// from where, the side view of a couple, the radius that frames both, the distance kept from
// each, the limits, the gate, a group of one = the paper's view, bad input, no allocation.
#include "alloc_counter.hpp"

#include <act/viewpoint/body_model.hpp>
#include <act/viewpoint/group_view.hpp>

#include "check.hpp"
#include "poses.hpp"

#include <cmath>
#include <limits>

namespace vp = act::viewpoint;
using act::test::V3;

namespace {

/// A person standing, arms down, facing +y, feet at `base` (every joint in the plane y = base.y).
act::SkeletonFrame<double> standing(const V3& base) {
  act::SkeletonFrame<double> f;
  auto set = [&](act::Joint j, double x, double z) { f.set(j, base + V3(x, 0, z)); };
  set(act::Joint::head, 0, 1.75);
  set(act::Joint::nose, 0, 1.62);
  set(act::Joint::hip, 0, 1.0);
  set(act::Joint::left_shoulder, -0.2, 1.45);
  set(act::Joint::right_shoulder, 0.2, 1.45);
  set(act::Joint::left_elbow, -0.25, 1.15);
  set(act::Joint::right_elbow, 0.25, 1.15);
  set(act::Joint::left_hand, -0.27, 0.85);
  set(act::Joint::right_hand, 0.27, 0.85);
  set(act::Joint::left_knee, -0.1, 0.55);
  set(act::Joint::right_knee, 0.1, 0.55);
  set(act::Joint::left_foot, -0.12, 0.08);
  set(act::Joint::right_foot, 0.12, 0.08);
  return f;
}

double angle_deg(const V3& a, const V3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / 3.14159265358979; }

template <int N>
vp::GroupPoses<double, N> poses_of(const act::SkeletonFrame<double>& a, const act::SkeletonFrame<double>& b) {
  vp::GroupPoses<double, N> p;
  p.pose[0] = &a;
  p.pose[1] = &b;
  p.count = 2;
  return p;
}

}  // namespace

int main() {
  // ---- body model: a person directly behind another is hidden; side by side nobody is.
  {
    const auto a = standing({0, 0, 0}), b = standing({0, 0.8, 0});
    int valid = 0;
    const act::viewpoint::BodyCapsules<double> ca(a), cb(b);
    ACT_CHECK(ca.count == act::viewpoint::kCapsuleCount);
    const V3 front(0, -4, 1.2);  // looking along +y: a in front of b
    const int hidden_b = vp::joints_hidden_by(b, ca, front, valid);
    ACT_CHECK(valid == 13);
    ACT_CHECK(hidden_b >= 10);                                   // b is behind a's body
    ACT_CHECK(vp::joints_hidden_by(a, cb, front, valid) == 0);   // a is in front: nothing hides it
    const double occ_front = vp::mutual_occlusion(a, b, front);
    ACT_CHECK(occ_front >= 10.0 / 26 && occ_front <= 13.0 / 26);
    ACT_CHECK(vp::mutual_occlusion(a, b, V3(4, 0.4, 1.2)) == 0.0);   // from the side: side by side
    ACT_CHECK(vp::mutual_occlusion(a, b, V3(-4, 0.4, 1.2)) == 0.0);
    // Two people 3 m apart: nobody hides anybody from the front either.
    ACT_CHECK(vp::mutual_occlusion(a, standing({3, 0, 0}), front) == 0.0);
    // Nothing valid: NaN.
    ACT_CHECK(std::isnan(vp::mutual_occlusion(act::SkeletonFrame<double>{}, act::SkeletonFrame<double>{}, front)));
  }

  // ---- a couple facing each other (0.8 m apart along y), from a camera 45 deg off the side
  // view: the PCA of the union looks along x (the side view: nobody hides anybody); the
  // visible spread finds a view with nobody hidden too, turned toward the bodies' fronts
  // (these flat people show almost no area edge-on).
  for (vp::GroupViewMethod m : {vp::GroupViewMethod::pca_union, vp::GroupViewMethod::visible_spread}) {
    const auto a = standing({0, 0, 0}), b = standing({0, 0.8, 0});
    vp::GroupViewParams<double> gp;
    gp.method = m;
    gp.max_step = 3.14159265358979;  // no step limit: the view itself
    vp::GroupViewSelector<double, 4> sel(gp);
    const act::CameraPose<double> cam{V3(3, -2.6, 2.0), 0, 0};
    const auto g = sel.update(poses_of<4>(a, b), 0.0, cam);
    std::printf("%-15s direction (%.3f %.3f %.3f) radius %.2f (speed %.2f fit %.2f clear %.2f) occlusion %.3f status %s\n",
                std::string(vp::to_string(m)).c_str(), g.view.direction.x(), g.view.direction.y(), g.view.direction.z(),
                g.view.radius, g.speed_radius, g.fit_radius, g.clear_radius, g.occlusion,
                std::string(vp::to_string(g.view.status)).c_str());
    ACT_CHECK(g.subjects == 2);
    ACT_CHECK(!g.view.held);
    const V3 horizontal(g.view.direction.x(), g.view.direction.y(), 0);
    if (m == vp::GroupViewMethod::pca_union) ACT_CHECK(angle_deg(horizontal, V3(1, 0, 0)) < 1);  // the side on the camera's side (+x)
    else ACT_CHECK(angle_deg(horizontal, V3(0, -1, 0)) > 30);  // well off the line through both
    ACT_CHECK(vp::mutual_occlusion(a, b, g.view.position) == 0.0);
    ACT_CHECK_NEAR(g.view.subject_centre.y(), 0.4, 1e-9);
    // Within the limits: look pitch in [-45, 15] deg, height >= 0.3 m.
    ACT_CHECK(g.view.gimbal_pitch >= gp.viewpoint.min_pitch - 1e-9 && g.view.gimbal_pitch <= gp.viewpoint.max_pitch + 1e-9);
    ACT_CHECK(g.view.position.z() >= 0.3 - 1e-9);
    // Along the couple's line the same selectors leave it (the occluded view is not chosen).
    vp::GroupViewSelector<double, 4> sel2(gp);
    const auto g2 = sel2.update(poses_of<4>(a, b), 0.0, act::CameraPose<double>{V3(0.3, -4, 1.5), 0, 0});
    ACT_CHECK(vp::mutual_occlusion(a, b, V3(0.3, -4, 1.5)) > 0.3);  // the camera's own view: b behind a
    ACT_CHECK(vp::mutual_occlusion(a, b, g2.view.position) < 0.05);
  }

  // ---- the step limit: the viewpoint turns at most max_step from the camera's direction.
  {
    const auto a = standing({0, 0, 0}), b = standing({0, 0.8, 0});
    vp::GroupViewSelector<double> sel;  // defaults: PCA of the union, 15 deg
    const V3 cam(0.3, -4, 1.5);
    const auto g = sel.update(poses_of<4>(a, b), 0.0, act::CameraPose<double>{cam, 0, 0});
    const V3 from_camera = (cam - g.view.subject_centre).normalized();
    ACT_CHECK(g.stepped);
    ACT_CHECK(angle_deg(g.view.direction, from_camera) <= 15 + 1e-6);
    ACT_CHECK(g.view.best_view.x() > 0.9);  // the view it turns toward: the side, +x (nearer the camera)
  }

  // ---- the radius frames both with the margin, and keeps 2.5 m from each centre.
  {
    const auto a = standing({-4, 0, 0}), b = standing({4, 0.3, 0});
    vp::GroupViewParams<double> gp;
    gp.max_step = 3.14159265358979;
    vp::GroupViewSelector<double> sel(gp);
    const auto g = sel.update(poses_of<4>(a, b), 0.0, act::CameraPose<double>{V3(0.5, -5, 1.5), 0, 0});
    ACT_CHECK(g.fit_radius > gp.viewpoint.r0);  // 8.5 m wide: r0 = 3 m would not frame both
    ACT_CHECK_NEAR(g.view.radius, std::max(g.speed_radius, std::max(g.fit_radius, g.clear_radius)), 1e-12);
    const act::CameraPose<double> pose{g.view.position, g.view.yaw, g.view.gimbal_pitch};
    int inside = 0, tight = 0;
    for (const auto* f : {&a, &b})
      for (int j = 0; j < act::kJointCount; ++j) {
        inside += gp.camera.contains(pose.to_camera(f->positions.col(j)), gp.frame_margin - 1e-9) ? 1 : 0;
        tight += gp.camera.contains(pose.to_camera(f->positions.col(j)), gp.frame_margin + 0.02) ? 0 : 1;
      }
    ACT_CHECK(inside == 26);  // every joint of both inside the image, 15 % of the half-width free
    ACT_CHECK(tight >= 1);    // and the radius is the least that does it (one joint on the margin)
    V3 ca, cb;
    act::centroid(a, ca);
    act::centroid(b, cb);
    ACT_CHECK((g.view.position - ca).norm() >= gp.min_subject_distance - 1e-9);
    ACT_CHECK((g.view.position - cb).norm() >= gp.min_subject_distance - 1e-9);
    // Close together the clearance radius binds: 2.5 m from the nearer one.
    vp::GroupViewParams<double> near = gp;
    near.viewpoint.r0 = 2.1;
    near.min_subject_distance = 3.0;
    vp::GroupViewSelector<double> sel2(near);
    const auto c2 = standing({0, 0, 0}), d2 = standing({0.6, 0, 0});
    const auto g2 = sel2.update(poses_of<4>(c2, d2), 0.0, act::CameraPose<double>{V3(0.3, -4, 1.5), 0, 0});
    V3 cc, cd;
    act::centroid(c2, cc);
    act::centroid(d2, cd);
    ACT_CHECK_NEAR(std::min((g2.view.position - cc).norm(), (g2.view.position - cd).norm()), 3.0, 1e-9);
  }

  // ---- a group of one is the paper's view (PCA of the union = the subject's PCA, same sign rule).
  {
    const auto f = act::test::transformed(act::test::reaching_pose(), act::test::rot(0.4, V3(0.2, 0.1, 1)), V3(1, 2, 0));
    vp::GroupViewParams<double> gp;
    gp.max_step = 3.14159265358979;
    vp::GroupViewSelector<double> group(gp);
    vp::ViewpointSelector<double> single(gp.viewpoint);
    const act::CameraPose<double> cam{V3(5, 1, 2), 0, 0};
    vp::GroupPoses<double, 4> one;
    one.pose[0] = &f;
    one.count = 1;
    const auto g = group.update(one, 0.0, cam);
    const auto s = single.update(f, 0.0, cam);
    ACT_CHECK(g.subjects == 1);
    ACT_CHECK(g.view.status == s.status);
    ACT_CHECK(angle_deg(g.view.direction, s.direction) < 1e-6);
    ACT_CHECK_NEAR(g.view.radius, s.radius, 1e-12);
    ACT_CHECK((g.view.position - s.position).norm() < 1e-9);
    ACT_CHECK_NEAR(g.view.epsilon, s.epsilon, 1e-6 * s.epsilon);
  }

  // ---- the gate (Eq. 6 on the union): an ambiguous group keeps the held direction.
  {
    // Two identical upright "axes" people: the union's lambda2 ~ lambda3 (a cylinder-like cloud).
    const auto a = act::test::axes_pose(0.3, 0.3, 0.9, Eigen::Matrix3d::Identity(), V3(0, 0, 1));
    const auto b = act::test::axes_pose(0.3, 0.3, 0.9, Eigen::Matrix3d::Identity(), V3(0, 0.05, 1));
    vp::GroupViewSelector<double> sel;
    const auto g = sel.update(poses_of<4>(a, b), 0.0, act::CameraPose<double>{V3(4, 0, 1.5), 0, 0});
    ACT_CHECK(g.view.epsilon < 1.5);
    ACT_CHECK(g.view.status == vp::ViewpointStatus::gated_ambiguous);
    ACT_CHECK(g.view.held);
  }

  // ---- bad input: NaN joints, NaN camera, nobody: a reason and finite outputs.
  {
    auto a = standing({0, 0, 0});
    const auto b = standing({0, 0.8, 0});
    vp::GroupViewSelector<double> sel;
    auto ok = sel.update(poses_of<4>(a, b), 0.0, act::CameraPose<double>{V3(3, -3, 1.5), 0, 0});
    ACT_CHECK(!ok.view.held);
    a.positions(0, 3) = std::numeric_limits<double>::quiet_NaN();
    const auto g = sel.update(poses_of<4>(a, b), 0.04, act::CameraPose<double>{V3(3, -3, 1.5), 0, 0});
    ACT_CHECK(g.view.status == vp::ViewpointStatus::invalid_input);
    ACT_CHECK(g.view.position.allFinite() && std::isfinite(g.view.yaw) && std::isfinite(g.view.radius));
    const auto h = sel.update(poses_of<4>(b, b), 0.08,
                              act::CameraPose<double>{V3::Constant(std::numeric_limits<double>::quiet_NaN()), 0, 0});
    ACT_CHECK(h.view.status == vp::ViewpointStatus::invalid_input);
    ACT_CHECK(h.view.position.allFinite());
    vp::GroupPoses<double, 4> none;
    none.count = 3;  // three slots, nobody in them
    const auto n = sel.update(none, 0.12, act::CameraPose<double>{V3(3, -3, 1.5), 0, 0});
    ACT_CHECK(n.view.status == vp::ViewpointStatus::degenerate_pose);
    ACT_CHECK(n.subjects == 0 && n.view.position.allFinite());
    ACT_CHECK_THROWS(vp::GroupViewSelector<double>([] {
                       vp::GroupViewParams<double> p;
                       p.frame_margin = 1.5;
                       return p;
                     }()),
                     act::InvalidParameter, "frame_margin");
  }

  // ---- no allocation per update (both methods, a moving couple).
  for (vp::GroupViewMethod m : {vp::GroupViewMethod::pca_union, vp::GroupViewMethod::visible_spread}) {
    vp::GroupViewParams<double> gp;
    gp.method = m;
    vp::GroupViewSelector<double> sel(gp);
    act::SkeletonFrame<double> a, b;
    double sum = 0;
    const long before = act::test::allocations();
    for (int k = 0; k < 100; ++k) {
      const double t = k / 25.0;
      a = standing(V3(std::cos(t), std::sin(t), 0));
      b = standing(V3(-std::cos(t), -std::sin(t), 0));
      const auto g = sel.update(poses_of<4>(a, b), t, act::CameraPose<double>{V3(4, 0, 1.5), 0, 0});
      sum += g.view.radius;
    }
    const long during = act::test::allocations() - before;
    ACT_CHECK(during == 0);
    ACT_CHECK(std::isfinite(sum));
  }
  return act::test::finish();
}
