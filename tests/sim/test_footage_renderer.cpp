// The footage renderer: the skeleton lands where the pinhole model puts it, the horizon
// where the pitch puts it, nothing is drawn behind the camera, side-by-side composition,
// and a video that OpenCV can read back.
#include <act/render/footage_renderer.hpp>

#include "check.hpp"

#include <opencv2/videoio.hpp>

using act::Joint;
using Eigen::Vector3d;
namespace r = act::render;

namespace {
act::SkeletonFrame<double> person() {
  act::SkeletonFrame<double> f;
  const double yz[13][2] = {{0, 1.75}, {0, 1.65}, {0, 0.95}, {0.2, 1.45}, {-0.2, 1.45}, {0.45, 1.3}, {-0.45, 1.3},
                            {0.6, 1.1}, {-0.6, 1.1}, {0.12, 0.5}, {-0.12, 0.5}, {0.15, 0.05}, {-0.15, 0.05}};
  for (int j = 0; j < 13; ++j) f.set(static_cast<Joint>(j), Vector3d(0, yz[j][0], yz[j][1]));
  return f;
}
// Pixels of the limb colour (BGR 40,40,230 drawn anti-aliased: accept near values).
cv::Mat limb_mask(const cv::Mat& img) {
  cv::Mat m;
  cv::inRange(img, cv::Scalar(0, 0, 180), cv::Scalar(90, 90, 255), m);
  return m;
}
}  // namespace

int main() {
  const double pi = act::frames::pi<double>();
  act::PinholeCamera<double> cam;
  cam.width = 640;
  cam.height = 360;
  cam.horizontal_fov = pi / 2;
  ACT_CHECK_NEAR(cam.focal_px(), 320.0, 1e-9);
  ACT_CHECK_NEAR(cam.vertical_fov(), 2 * std::atan(180.0 / 320.0), 1e-12);
  r::FootageRenderer R(cam);
  const auto P = person();

  // Camera 4 m in front (+x), level, at hip height, looking back (-x): the hip projects to
  // the image centre, the head 0.8 m up to 320 * 0.8 / 4 = 64 px above it.
  act::CameraPose<double> pose{Vector3d(4, 0, 0.95), pi, 0.0};
  r::Projector proj(cam, pose);
  cv::Point2d u;
  ACT_CHECK(proj.project(P.position(Joint::hip), u));
  ACT_CHECK_NEAR(u.x, 320, 1e-9);
  ACT_CHECK_NEAR(u.y, 180, 1e-9);
  ACT_CHECK(proj.project(P.position(Joint::head), u));
  ACT_CHECK_NEAR(u.y, 180 - 64, 1e-9);
  // The subject's left hand (+y) appears on the image's right for a camera facing it: x right = -y.
  ACT_CHECK(proj.project(P.position(Joint::left_hand), u));
  ACT_CHECK_NEAR(u.x, 320 + 320 * 0.6 / 4, 1e-9);

  cv::Mat img;
  R.render(P, pose, {"ACT", "t = 0.00 s", ""}, img);
  ACT_CHECK(img.rows == 360 && img.cols == 640 && img.type() == CV_8UC3);
  cv::Mat m = limb_mask(img), jm;
  ACT_CHECK(cv::countNonZero(m) > 500);
  cv::inRange(img, cv::Scalar(0, 180, 200), cv::Scalar(90, 255, 255), jm);  // joint dots (20, 220, 250)
  ACT_CHECK(cv::countNonZero(jm) > 13 * 40);
  const cv::Rect box = cv::boundingRect(m | jm);
  // Limbs and joint dots (radius 5) span head (y 116) to ankles (0.9 m below the hip: y 252), hands at +-48 px.
  ACT_CHECK(std::abs(box.y - 116) < 10 && std::abs(box.y + box.height - 252) < 10);
  ACT_CHECK(std::abs(box.x - 272) < 10 && std::abs(box.x + box.width - 368) < 10);
  // Level camera: the horizon is the centre row: sky above, ground (fill 96,128,96) below.
  const cv::Vec3b sky = img.at<cv::Vec3b>(100, 20), ground = img.at<cv::Vec3b>(300, 20);
  ACT_CHECK(sky[0] > 200 && ground[1] < 200 && ground[1] >= 120);

  // Looking away: no limb pixel at all (points behind the camera are never drawn).
  act::CameraPose<double> away{Vector3d(4, 0, 0.95), 0.0, 0.0};
  R.render(P, away, {}, img);
  ACT_CHECK(cv::countNonZero(limb_mask(img)) == 0);

  // Pitched down by 30 degrees, camera 2.5 m up: the horizon moves up by f tan(30) = 184.75 px
  // (above the image top): the top row is ground, not sky.
  act::CameraPose<double> down{Vector3d(4, 0, 2.5), pi, -30 * pi / 180};
  R.render(P, down, {}, img);
  ACT_CHECK(img.at<cv::Vec3b>(2, 320)[0] < 200);

  // Two people (render_pair, issue 14): the partner in its own colour beside the subject; the
  // nearer one drawn last (over the farther one where they overlap); render() unchanged.
  {
    act::SkeletonFrame<double> partner = person();
    for (int j = 0; j < 13; ++j) partner.positions(1, j) += 1.0;  // 1 m to +y: the image's right (camera looks -x)
    R.render_pair(person(), partner, pose, {"ACT group", "", ""}, img);
    auto partner_mask = [](const cv::Mat& im) {
      cv::Mat pm;
      cv::inRange(im, cv::Scalar(160, 20, 120), cv::Scalar(240, 100, 200), pm);  // partner limbs (200, 60, 160)
      return pm;
    };
    const cv::Mat pm = partner_mask(img), sm = limb_mask(img);
    ACT_CHECK(cv::countNonZero(pm) > 500 && cv::countNonZero(sm) > 500);
    const cv::Rect pb = cv::boundingRect(pm), sb = cv::boundingRect(sm);
    // The partner's centre 1 m right of the subject's at 4 m: 320 * 1 / 4 = 80 px, both whole.
    ACT_CHECK(std::abs((pb.x + 0.5 * pb.width) - (sb.x + 0.5 * sb.width) - 80) < 5);
    ACT_CHECK(pb.width == sb.width);
    // One behind the other on the optical axis: where their limbs overlap the nearer one shows.
    act::SkeletonFrame<double> behind = person();
    for (int j = 0; j < 13; ++j) behind.positions(0, j) -= 1.5;  // 1.5 m farther from the camera
    cv::Mat near_alone, far_alone;
    R.render(person(), pose, {}, near_alone);
    R.render(behind, pose, {}, far_alone);
    const cv::Mat overlap = limb_mask(near_alone) & limb_mask(far_alone);
    ACT_CHECK(cv::countNonZero(overlap) > 20);
    R.render_pair(behind, person(), pose, {}, img);  // the partner is the nearer one: its colour on the overlap
    const int partner_on_top = cv::countNonZero(partner_mask(img) & overlap), subject_on_top = cv::countNonZero(limb_mask(img) & overlap);
    R.render_pair(person(), behind, pose, {}, img);  // the subject is the nearer one: red on the overlap
    const int partner_on_top2 = cv::countNonZero(partner_mask(img) & overlap), subject_on_top2 = cv::countNonZero(limb_mask(img) & overlap);
    std::printf("overlap %d px: partner nearer %d partner / %d subject; subject nearer %d / %d\n", cv::countNonZero(overlap),
                partner_on_top, subject_on_top, partner_on_top2, subject_on_top2);
    ACT_CHECK(partner_on_top > 4 * subject_on_top);
    ACT_CHECK(subject_on_top2 > 4 * partner_on_top2);
  }

  // Side by side and video.
  cv::Mat a(360, 640, CV_8UC3, cv::Scalar(0, 0, 255)), b(360, 640, CV_8UC3, cv::Scalar(255, 0, 0)), both;
  r::compose_side_by_side({a, b}, both, 4);
  ACT_CHECK(both.cols == 1284 && both.rows == 360);
  ACT_CHECK(both.at<cv::Vec3b>(10, 10)[2] == 255 && both.at<cv::Vec3b>(10, 1283)[0] == 255);
  const auto file = std::filesystem::temp_directory_path() / "act_test_footage.avi";
  {
    r::FootageWriter w(file, 25, both.size());
    for (int i = 0; i < 10; ++i) w.write(both);
  }
  cv::VideoCapture cap(file.string());
  ACT_CHECK(cap.isOpened());
  int n = 0;
  cv::Mat f;
  while (cap.read(f)) ++n;
  ACT_CHECK(n == 10);
  ACT_CHECK(f.empty() || (f.cols == 1284 && f.rows == 360));
  std::filesystem::remove(file);
  ACT_CHECK_THROWS(r::FootageWriter("x.mkv", 25, cv::Size(64, 64)), act::InvalidParameter, ".avi");
  act::PinholeCamera<double> wide;
  wide.horizontal_fov = pi;
  ACT_CHECK_THROWS(wide.validate(), act::InvalidParameter, "horizontal_fov");
  return act::test::finish();
}
