// The within-30 ceiling (act/sim/view_ceiling.hpp) and the ideal follower of the current view
// (act/sim/view_pursuit.hpp): what they claim is physics, so the tests check them against
// cases solved by hand and against each other on random clips.
//   1. A still subject with a fixed axis, the camera starting on it: every frame counts, in
//      all three.
//   2. The axis turns 90 deg at once on a still subject. The two within-regions (a 30 deg cone
//      about each axis, outside the 2 m sphere, elevation <= 45 deg) are, horizontally, at least
//      2 x 2 m x sin 15 deg = 1.035 m apart (the rays at 30 and 60 deg at 2 m; inside 2 m the
//      sphere forces the elevation up and the regions narrow), so at 1.5 m/s and 25 Hz any camera
//      loses at least floor(1.035 / 0.06) = 17 frames, even knowing the turn in advance: the
//      estimate (a real path, re-scored exactly) loses >= 17, the bound (>= every path) loses
//      at most what the estimate loses, and the follower, which only starts at the turn, loses more.
//   3. Random clips (a wandering centre, an axis that drifts and jumps): the bound is >= the
//      estimate on the same grid and on a finer one (0.05 m, a layer per frame), and the
//      estimate's path keeps the speed limit and the distance band.
//   4. Bad input: frames out of order, a valid frame without an axis, bad parameters.
#include <act/sim/view_ceiling.hpp>
#include <act/sim/view_pursuit.hpp>

#include "../check.hpp"

#include <cmath>
#include <random>
#include <vector>

using act::sim::ViewCeilingFrame;
using act::sim::ViewCeilingMode;
using act::sim::ViewCeilingParams;

namespace {

std::vector<ViewCeilingFrame> still(int n, double turn_at_s, double turn_deg) {
  std::vector<ViewCeilingFrame> c(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    auto& f = c[static_cast<std::size_t>(k)];
    f.t = 0.04 * k;
    f.centre = Eigen::Vector3d(0, 0, 1);
    const double a = f.t >= turn_at_s ? turn_deg * M_PI / 180 : 0.0;
    f.axis = Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    f.valid = true;
  }
  return c;
}

ViewCeilingParams params(ViewCeilingMode m) {
  ViewCeilingParams p;
  p.mode = m;
  p.max_distance = 6;
  return p;
}

}  // namespace

int main() {
  const Eigen::Vector3d start(4, 0, 2.5);  // 4 m out on the first axis, 1.5 m above the centre
  {  // 1. Nothing to follow.
    const auto clip = still(100, 1e9, 0);
    const auto B = act::sim::view_ceiling(clip, start, params(ViewCeilingMode::bound));
    const auto E = act::sim::view_ceiling(clip, start, params(ViewCeilingMode::estimate));
    const auto F = act::sim::view_pursuit(clip, start, {});
    ACT_CHECK(B.frames == 100 && B.within == 100);
    ACT_CHECK(E.frames == 100 && E.within == 100);
    ACT_CHECK(F.frames == 100 && F.within == 100);
    ACT_CHECK(E.path.size() == clip.size());
  }
  {  // 2. A 90 deg turn at 4 s of 10 s.
    const auto clip = still(250, 4.0, 90);
    const auto B = act::sim::view_ceiling(clip, start, params(ViewCeilingMode::bound));
    const auto E = act::sim::view_ceiling(clip, start, params(ViewCeilingMode::estimate));
    const auto F = act::sim::view_pursuit(clip, start, {});
    const long lostB = B.frames - B.within, lostE = E.frames - E.within, lostF = F.frames - F.within;
    std::printf("90 deg turn: frames lost: bound %ld, estimate %ld, follower %ld (physics: >= 17)\n", lostB, lostE, lostF);
    ACT_CHECK(lostE >= 17);        // no real path does better
    ACT_CHECK(lostE <= 17 + 8);    // and the grid's path is near the best (0.1 m cells, 0.2 s layers)
    ACT_CHECK(lostB <= lostE);     // the bound is above every path, the estimate's included
    ACT_CHECK(lostB >= 0 && lostB <= 17);
    ACT_CHECK(lostF > lostE);      // the follower learns of the turn when it happens
    // The estimate's path keeps the speed limit (and so is a path a camera can fly).
    double vmax = 0;
    for (std::size_t k = 1; k < E.path.size(); ++k) vmax = std::max(vmax, (E.path[k] - E.path[k - 1]).norm() / 0.04);
    ACT_CHECK(vmax <= 1.5 + 1e-9);
    // Without the acceleration limit the follower does better, never worse.
    act::sim::ViewPursuitParams fu;
    fu.max_acceleration = std::numeric_limits<double>::infinity();
    ACT_CHECK(act::sim::view_pursuit(clip, start, fu).within >= F.within);
  }
  {  // 3. Random clips: the bound is never below the estimate.
    std::mt19937 rng(7);
    std::normal_distribution<double> n01;
    std::uniform_real_distribution<double> u01;
    int bad = 0;
    for (int trial = 0; trial < 12; ++trial) {
      std::vector<ViewCeilingFrame> clip(150);
      Eigen::Vector3d c(0, 0, 1), v = Eigen::Vector3d::Zero();
      double az = 0, el = 0;
      for (std::size_t k = 0; k < clip.size(); ++k) {
        v += 0.04 * Eigen::Vector3d(n01(rng), n01(rng), 0);
        v *= std::min(1.0, 1.2 / std::max(1e-9, v.norm()));
        c += 0.04 * v;
        az += 0.04 * 1.5 * n01(rng) + (u01(rng) < 0.02 ? M_PI / 2 * (u01(rng) < 0.5 ? 1 : -1) : 0.0);
        el = std::clamp(el + 0.04 * 0.5 * n01(rng), -0.6, 0.6);
        clip[k].t = 0.04 * double(k);
        clip[k].centre = c;
        clip[k].axis = Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
        clip[k].valid = u01(rng) > 0.03;
      }
      const auto B = act::sim::view_ceiling(clip, start, params(ViewCeilingMode::bound));
      const auto E = act::sim::view_ceiling(clip, start, params(ViewCeilingMode::estimate));
      if (!(B.within >= E.within) || B.frames != E.frames) ++bad;
      double vpath = 0;
      for (std::size_t k = 1; k < E.path.size(); ++k)
        vpath = std::max(vpath, (E.path[k] - E.path[k - 1]).norm() / (clip[k].t - clip[k - 1].t));
      if (!(vpath <= 1.5 + 1e-9)) ++bad;
      if (trial % 4 == 0) {  // a finer estimate is a camera path too: still under the bound
        ViewCeilingParams fine = params(ViewCeilingMode::estimate);
        fine.cell = 0.05;
        fine.step_frames = 1;
        const auto Ef = act::sim::view_ceiling(clip, start, fine);
        std::printf("random clip %d: bound %ld, estimate %ld, fine estimate %ld of %ld\n", trial, B.within, E.within, Ef.within, B.frames);
        if (!(B.within >= Ef.within)) ++bad;
      }
    }
    ACT_CHECK(bad == 0);
  }
  {  // 4. Bad input.
    auto clip = still(10, 1e9, 0);
    clip[5].t = clip[4].t;
    ACT_CHECK_THROWS(act::sim::view_ceiling(clip, start, {}), act::InvalidParameter, "frame 5");
    ACT_CHECK_THROWS(act::sim::view_pursuit(clip, start, {}), act::InvalidParameter, "frame 5");
    clip = still(10, 1e9, 0);
    clip[3].axis.setZero();
    ACT_CHECK_THROWS(act::sim::view_ceiling(clip, start, {}), act::InvalidParameter, "frame 3");
    ViewCeilingParams p;
    p.cell = 0;
    ACT_CHECK_THROWS(act::sim::view_ceiling(still(10, 1e9, 0), start, p), act::InvalidParameter, "cell");
    p = {};
    p.max_distance = 1;
    ACT_CHECK_THROWS(act::sim::view_ceiling(still(10, 1e9, 0), start, p), act::InvalidParameter, "max_distance");
    act::sim::ViewPursuitParams f;
    f.radius = 1;
    ACT_CHECK_THROWS(act::sim::view_pursuit(still(10, 1e9, 0), start, f), act::InvalidParameter, "radius");
  }
  return act::test::finish();
}
