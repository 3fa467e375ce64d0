// The renderer's sensor noise is drawn afresh for every frame (StereoRenderer's frame
// counter mixed with the seed) and restarts with reset(): two consecutive frames of a
// static scene carry independent noise of the stated sigma, a reset reproduces the first
// frame byte for byte, and a new renderer with the same seed gives the same run. Checked
// on the whole frame, in region mode, and through SimulatedStereoRig / RenderedPerception
// (act_sim --perception rendered and act_onboard --cameras sim render through them).
#include <act/perception/rendered_perception.hpp>
#include <act/perception/stereo_renderer.hpp>

#include "check.hpp"
#include "perception/scene.hpp"

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <vector>

using namespace act;
using namespace act::perception;

namespace {

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// Noise of a frame: its difference to the noise-free render, over the rendered region,
// excluding pixels near 0 or 255 (clipped draws).
struct NoiseStats {
  double sd_a = 0, sd_b = 0, corr = 0;
  long n = 0;
};

NoiseStats compare_noise(const cv::Mat& clean_a, const cv::Mat& a, const cv::Mat& clean_b, const cv::Mat& b,
                         const cv::Rect& region) {
  double saa = 0, sbb = 0, sab = 0, sa = 0, sb = 0;
  long n = 0;
  for (int y = region.y; y < region.br().y; ++y)
    for (int x = region.x; x < region.br().x; ++x)
      for (int c = 0; c < 3; ++c) {
        const int ra = clean_a.at<cv::Vec3b>(y, x)[c], rb = clean_b.at<cv::Vec3b>(y, x)[c];
        if (ra < 8 || ra > 247 || rb < 8 || rb > 247) continue;
        const double da = a.at<cv::Vec3b>(y, x)[c] - ra, db = b.at<cv::Vec3b>(y, x)[c] - rb;
        sa += da, sb += db, saa += da * da, sbb += db * db, sab += da * db;
        ++n;
      }
  NoiseStats s;
  s.n = n;
  if (n < 2) return s;
  const double N = double(n);
  const double va = saa / N - (sa / N) * (sa / N), vb = sbb / N - (sb / N) * (sb / N);
  s.sd_a = std::sqrt(va), s.sd_b = std::sqrt(vb);
  s.corr = (sab / N - (sa / N) * (sb / N)) / std::sqrt(va * vb);
  return s;
}

void check_renderer(bool region, const char* what) {
  const SkeletonFrame<double> pose = test::walking_pose();
  const auto T_WR = test::look_at(pose.position(Joint::hip), 4.0, 0.7, 1.6);
  StereoRendererParams p;
  p.noise_sigma = 1.0;
  if (region) p.region = {60, 10, 10, 10};
  StereoRendererParams q = p;
  q.noise_sigma = 0;
  StereoRenderer ren(p), clean_ren(q);
  RenderedStereoPair f0, f1, f2, clean, again;
  clean_ren.render(pose, T_WR, clean);
  ACT_CHECK(ren.frame_index() == 0);
  ren.render(pose, T_WR, f0);
  ren.render(pose, T_WR, f1);
  ACT_CHECK(ren.frame_index() == 2);
  ACT_CHECK(f0.region == f1.region && f0.region == clean.region);
  ACT_CHECK(!f0.region.empty());
  if (region) ACT_CHECK(f0.region.area() < p.size.area());
  // Consecutive frames: the scene is the same (depth, truth), the noise is not.
  ACT_CHECK(same(f0.depth, f1.depth));
  ACT_CHECK(!same(f0.left, f1.left));
  ACT_CHECK(!same(f0.right, f1.right));
  for (int c = 0; c < 2; ++c) {
    const cv::Mat& cl = c == 0 ? clean.left : clean.right;
    const NoiseStats s = compare_noise(cl, c == 0 ? f0.left : f0.right, cl, c == 0 ? f1.left : f1.right, f0.region);
    std::printf("%s, %s camera: %ld samples, noise sd %.3f / %.3f grey levels, frame-to-frame correlation %.4f\n",
                what, c == 0 ? "left" : "right", s.n, s.sd_a, s.sd_b, s.corr);
    ACT_CHECK(s.n > 20000);
    // N(0, 1) rounded to integer grey levels: sd sqrt(1 + 1/12) = 1.04; > 20000 samples
    // put the sd's standard error under 1 % and the correlation's under 0.01.
    ACT_CHECK_NEAR(s.sd_a, 1.04, 0.05);
    ACT_CHECK_NEAR(s.sd_b, 1.04, 0.05);
    ACT_CHECK(std::abs(s.corr) < 0.04);  // the old fixed pattern: 1
  }
  // Left and right cameras of one frame draw different streams: over the same pixels,
  // their noise is uncorrelated too (the images differ by the parallax, the noise by its seed).
  {
    const NoiseStats s = compare_noise(clean.left, f0.left, clean.right, f0.right, f0.region);
    std::printf("%s, left vs right noise of one frame: correlation %.4f\n", what, s.corr);
    ACT_CHECK(s.n > 20000 && std::abs(s.corr) < 0.04);
  }
  // A third frame differs from both.
  ren.render(pose, T_WR, f2);
  ACT_CHECK(!same(f2.left, f0.left) && !same(f2.left, f1.left));
  // reset(): the first frame again, byte for byte, then the second.
  ren.reset();
  ACT_CHECK(ren.frame_index() == 0);
  ren.render(pose, T_WR, again);
  ACT_CHECK(same(again.left, f0.left) && same(again.right, f0.right) && same(again.depth, f0.depth));
  ren.render(pose, T_WR, again);
  ACT_CHECK(same(again.left, f1.left) && same(again.right, f1.right));
  // A new renderer with the same seed: the same run; another seed: another run.
  StereoRenderer twin(p);
  twin.render(pose, T_WR, again);
  ACT_CHECK(same(again.left, f0.left) && same(again.right, f0.right));
  StereoRendererParams p2 = p;
  p2.seed = 2;
  StereoRenderer other(p2);
  other.render(pose, T_WR, again);
  ACT_CHECK(!same(again.left, f0.left));
}

// The seeds: distinct over frames, cameras and params' seeds (no collisions in a long run).
void check_seeds() {
  ACT_CHECK(StereoRenderer::noise_seed(1, 0, 0) != StereoRenderer::noise_seed(1, 0, 1));
  ACT_CHECK(StereoRenderer::noise_seed(1, 0, 0) != StereoRenderer::noise_seed(1, 1, 0));
  ACT_CHECK(StereoRenderer::noise_seed(1, 0, 0) != StereoRenderer::noise_seed(2, 0, 0));
  ACT_CHECK(StereoRenderer::noise_seed(1, 0, 1) != StereoRenderer::noise_seed(1, 1, 0));
  std::vector<std::uint64_t> v;
  for (std::uint32_t s = 1; s <= 3; ++s)
    for (std::uint64_t f = 0; f < 20000; ++f)
      for (int c = 0; c < 2; ++c) v.push_back(StereoRenderer::noise_seed(s, f, c));
  std::sort(v.begin(), v.end());
  ACT_CHECK(std::adjacent_find(v.begin(), v.end()) == v.end());
  ACT_CHECK(v.front() != 0);
}

// Through the rig and the simulator's perception model: reset() restarts the noise.
void check_rendered_perception() {
  const SkeletonFrame<double> pose = test::walking_pose();
  const Eigen::Vector3d at = pose.position(Joint::hip) + Eigen::Vector3d(3.5, 1.0, 1.2);
  const double yaw = std::atan2(-1.0, -3.5);
  RenderedPerception rp;  // act_sim's defaults: region mode, sensor noise 1
  SkeletonFrame<double> out;
  rp.measure(0, pose, at, yaw, out);
  const cv::Mat first = rp.last_pair().left.clone();
  rp.measure(0.04, pose, at, yaw, out);
  ACT_CHECK(!same(rp.last_pair().left, first));
  rp.reset();
  rp.measure(0, pose, at, yaw, out);
  ACT_CHECK(same(rp.last_pair().left, first));
  SimulatedStereoRig rig;
  RenderedStereoPair a, b;
  const auto T_WB = level_pose<double>(at, yaw);
  ACT_CHECK(rig.render(pose, T_WB, a));
  ACT_CHECK(rig.render(pose, T_WB, b));
  ACT_CHECK(!same(a.left, b.left));
  rig.reset();
  ACT_CHECK(rig.render(pose, T_WB, b));
  ACT_CHECK(same(a.left, b.left) && same(a.right, b.right));
}

}  // namespace

int main() {
  cv::setNumThreads(1);
  check_seeds();
  check_renderer(false, "whole frame");
  check_renderer(true, "region");
  check_rendered_perception();
  return test::finish();
}
