// Stereo camera model (calibration files, rectification, Eq. 1, frames C/B/W), SGBM depth
// at the keypoints (full frame and fast path) and the skeleton pipeline, end to end on
// rendered stereo pairs at 3 to 8 m.
#include <act/mocap/load.hpp>
#include <act/perception/skeleton_pipeline.hpp>
#include <act/perception/stereo_renderer.hpp>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <new>
#include <tuple>
#include <vector>

// Counts operator new calls, to check that a warm pipeline frame allocates nothing.
#include "alloc_counter.hpp"
#include "check.hpp"
#include "scene.hpp"

using namespace act;
using namespace act::perception;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string tmp(const char* name) { return (std::filesystem::temp_directory_path() / name).string(); }

// A calibrated rig like the paper's: 752x480, 0.25 m baseline, lens distortion and a
// slightly rotated right camera (what stereo calibration of a real rig gives).
StereoCalibration paper_like_calibration() {
  StereoCalibration c;
  c.K1 = cv::Matx33d(462, 0, 371, 0, 461, 243, 0, 0, 1);
  c.K2 = cv::Matx33d(458, 0, 380, 0, 459, 236, 0, 0, 1);
  c.D1 = (cv::Mat_<double>(1, 5) << -0.28, 0.09, 0.0004, -0.0003, 0);
  c.D2 = (cv::Mat_<double>(1, 5) << -0.27, 0.08, -0.0002, 0.0005, 0);
  cv::Rodrigues(cv::Vec3d(0.004, -0.012, 0.003), c.R);
  c.T = cv::Vec3d(-0.2497, 0.0021, -0.0013);
  c.image_size = {752, 480};
  return c;
}

void test_eq1() {
  const StereoCamera cam = StereoCamera::rectified(460, 455, 375.5, 239.5, 0.25, {752, 480});
  // Eq. 1 and its inverse
  const Eigen::Vector3d p = cam.back_project(500.0, 100.0, 4.0);
  ACT_CHECK_NEAR(p.z(), 4.0, 1e-12);
  ACT_CHECK_NEAR(p.x(), (500 - 375.5) * 4.0 / 460, 1e-12);
  ACT_CHECK_NEAR(p.y(), (100 - 239.5) * 4.0 / 455, 1e-12);
  double x, y;
  ACT_CHECK(cam.project(p, x, y));
  ACT_CHECK_NEAR(x, 500, 1e-9);
  ACT_CHECK_NEAR(y, 100, 1e-9);
  ACT_CHECK(!cam.project(Eigen::Vector3d(0, 0, -1), x, y));
  // Z = f B / d
  ACT_CHECK_NEAR(cam.depth_from_disparity(23.0), 460 * 0.25 / 23.0, 1e-12);
  ACT_CHECK_NEAR(cam.disparity_from_depth(cam.depth_from_disparity(17.3)), 17.3, 1e-12);
  ACT_CHECK(std::isnan(cam.depth_from_disparity(0)) && std::isnan(cam.depth_from_disparity(-1)));
  ACT_CHECK(num_disparities_for(3.0, 460, 0.25) == 48 && num_disparities_for(0.9, 460, 0.25) == 128);
  ACT_CHECK_THROWS(StereoCamera::rectified(460, 460, 1, 1, -0.2, {752, 480}), InvalidParameter, "baseline_m");
}

void test_frames() {
  const StereoCamera cam = StereoCamera::rectified(460, 460, 375.5, 239.5, 0.25, {752, 480});
  for (double yaw : {0.0, 0.7, -2.5, 3.0})
    for (double pitch : {0.0, -0.4, 0.2}) {
      // A level drone at `yaw` with the camera pitched by `pitch`: the optical frame in W
      // is frames.hpp's camera_to_world_rotation(yaw, pitch).
      const Eigen::Vector3d pos(3, -2, 5), offset(0.12, 0.0, -0.05);
      const auto T_WB = level_pose(pos, yaw);
      const auto T_BC = forward_camera_mount(pitch, offset);
      const auto T_WR = cam.rectified_to_world(T_WB, T_BC);
      ACT_CHECK((T_WR.rotation - frames::camera_to_world_rotation(yaw, pitch)).norm() < 1e-12);
      ACT_CHECK((T_WR.translation - (pos + frames::body_to_world_rotation(yaw) * offset)).norm() < 1e-12);
      // A point Z metres down the optical axis is Z along direction_from_yaw_pitch.
      const Eigen::Vector3d p = T_WR.apply(cam.back_project(cam.cx(), cam.cy(), 6.0));
      ACT_CHECK((p - T_WR.translation - 6.0 * frames::direction_from_yaw_pitch(yaw, pitch)).norm() < 1e-9);
      // An image point right of centre is to the camera's right, one below is lower.
      const Eigen::Vector3d right = T_WR.apply_direction(Eigen::Vector3d::UnitX());
      ACT_CHECK_NEAR(right.dot(frames::direction_from_yaw_pitch(yaw - frames::pi<double>() / 2, 0.0)), 1.0, 1e-9);
      ACT_CHECK(T_WR.apply_direction(Eigen::Vector3d::UnitY()).z() < 0);
      // Inverse and the quaternion pose agree.
      ACT_CHECK((T_WR.inverse().apply(p) - cam.back_project(cam.cx(), cam.cy(), 6.0)).norm() < 1e-9);
      const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
      ACT_CHECK((drone_pose(pos, q).rotation - T_WB.rotation).norm() < 1e-12);
      // Body FLU: the camera looks along body x; its right is body -y.
      ACT_CHECK((forward_camera_mount(0.0).rotation * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm() < 1e-12);
      ACT_CHECK((forward_camera_mount(0.0).rotation * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitY()).norm() < 1e-12);
    }
  // A pitched airframe (quaternion attitude): pitch of the body adds to the mount's.
  const Eigen::Quaterniond q = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY());
  const auto T = cam.rectified_to_world(drone_pose(Eigen::Vector3d(0, 0, 0), q), forward_camera_mount(-0.2));
  ACT_CHECK((T.rotation - frames::camera_to_world_rotation(0.3, -0.3)).norm() < 1e-12);
}

void test_calibration() {
  const StereoCalibration c = paper_like_calibration();
  for (const char* name : {"act_calib.yml", "act_calib.xml", "act_calib.json"}) {
    save_stereo_calibration(tmp(name), c);
    const StereoCalibration r = load_stereo_calibration(tmp(name));
    ACT_CHECK(cv::norm(cv::Mat(r.K1), cv::Mat(c.K1)) < 1e-12 && cv::norm(r.D2, c.D2) < 1e-12);
    ACT_CHECK(cv::norm(cv::Mat(r.R), cv::Mat(c.R)) < 1e-12 && cv::norm(r.T - c.T) < 1e-12 && r.image_size == c.image_size);
  }
  // The two-file form OpenCV's stereo_calib sample writes (M1 ... in one, R T in the other),
  // T in millimetres, no image size.
  {
    cv::FileStorage a(tmp("act_intrinsics.yml"), cv::FileStorage::WRITE);
    a << "M1" << cv::Mat(c.K1) << "D1" << c.D1 << "M2" << cv::Mat(c.K2) << "D2" << c.D2;
    a.release();
    cv::FileStorage b(tmp("act_extrinsics.yml"), cv::FileStorage::WRITE);
    b << "R" << cv::Mat(c.R) << "T" << cv::Mat(c.T * 1000.0);
    b.release();
    CalibrationLoadParams o;
    o.translation_to_m = 1e-3;
    o.default_image_size = {752, 480};
    const StereoCalibration r = load_stereo_calibration(tmp("act_intrinsics.yml"), tmp("act_extrinsics.yml"), o);
    ACT_CHECK(cv::norm(r.T - c.T) < 1e-9 && r.image_size == c.image_size);
    o.translation_to_m = 1.0;
    ACT_CHECK_THROWS(load_stereo_calibration(tmp("act_intrinsics.yml"), tmp("act_extrinsics.yml"), o), ParseError,
                     "translation_to_m");
  }
  // Rectification: a 3D point seen through the distorted cameras lands on the same
  // rectified row in both images, and Eq. 1 with Z = f B / d gives it back.
  const StereoCamera cam = StereoCamera::from_calibration(c);
  ACT_CHECK_NEAR(cam.baseline(), cv::norm(c.T), 1e-6);
  ACT_CHECK(cam.needs_rectification());
  double worst_row = 0, worst_3d = 0;
  for (const cv::Point3d P : {cv::Point3d(0.3, -0.4, 3.0), cv::Point3d(-1.2, 0.6, 6.0), cv::Point3d(2.0, 1.0, 8.0),
                              cv::Point3d(0.0, 0.0, 4.5)}) {
    std::vector<cv::Point2d> pl, pr;
    cv::projectPoints(std::vector<cv::Point3d>{P}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), c.K1, c.D1, pl);
    cv::Vec3d rv;
    cv::Rodrigues(c.R, rv);
    cv::projectPoints(std::vector<cv::Point3d>{P}, rv, c.T, c.K2, c.D2, pr);
    std::vector<cv::Point2f> rl, rr;
    cam.rectify_points(0, {cv::Point2f(pl[0])}, rl);
    cam.rectify_points(1, {cv::Point2f(pr[0])}, rr);
    worst_row = std::max(worst_row, double(std::abs(rl[0].y - rr[0].y)));
    const double Z = cam.depth_from_disparity(rl[0].x - rr[0].x);
    const Eigen::Vector3d p_C = cam.rectified_to_camera().apply(cam.back_project<double>(rl[0].x, rl[0].y, Z));
    worst_3d = std::max(worst_3d, (p_C - Eigen::Vector3d(P.x, P.y, P.z)).norm());
  }
  std::cout << "calibrated rig: worst rectified row difference " << worst_row << " px, worst 3D error " << worst_3d << " m\n";
  ACT_CHECK(worst_row < 0.01);
  ACT_CHECK(worst_3d < 1e-3);
  // The maps: a rectified pair is remapped without error, at the calibration's size.
  cv::Mat L(480, 752, CV_8UC3, cv::Scalar(10, 20, 30)), Lr, Rr;
  cam.rectify(L, L, Lr, Rr);
  ACT_CHECK(Lr.size() == cv::Size(752, 480) && Lr.type() == CV_8UC3);
}

void test_bad_calibration() {
  ACT_CHECK_THROWS(load_stereo_calibration("/nonexistent/rig.yml"), ParseError, "/nonexistent/rig.yml");
  { std::ofstream(tmp("act_garbage.yml")) << "%YAML:1.0\nK1: [1, 2\n  : :: ]]\n"; }
  ACT_CHECK_THROWS(load_stereo_calibration(tmp("act_garbage.yml")), ParseError, "act_garbage.yml");
  StereoCalibration c = paper_like_calibration();
  {
    cv::FileStorage f(tmp("act_noT.yml"), cv::FileStorage::WRITE);
    f << "image_size" << c.image_size << "K1" << cv::Mat(c.K1) << "D1" << c.D1 << "K2" << cv::Mat(c.K2) << "D2" << c.D2
      << "R" << cv::Mat(c.R);
  }
  ACT_CHECK_THROWS(load_stereo_calibration(tmp("act_noT.yml")), ParseError, "missing field T");
  {
    cv::FileStorage f(tmp("act_badK.yml"), cv::FileStorage::WRITE);
    f << "image_size" << c.image_size << "K1" << cv::Mat::eye(2, 2, CV_64F) << "D1" << c.D1 << "K2" << cv::Mat(c.K2)
      << "D2" << c.D2 << "R" << cv::Mat(c.R) << "T" << cv::Mat(c.T);
  }
  ACT_CHECK_THROWS(load_stereo_calibration(tmp("act_badK.yml")), ParseError, "K1 has the wrong size");
  {
    cv::FileStorage f(tmp("act_strK.yml"), cv::FileStorage::WRITE);
    f << "image_size" << c.image_size << "K1" << "three" << "D1" << c.D1 << "K2" << cv::Mat(c.K2) << "D2" << c.D2 << "R"
      << cv::Mat(c.R) << "T" << cv::Mat(c.T);
  }
  ACT_CHECK_THROWS(load_stereo_calibration(tmp("act_strK.yml")), ParseError, "K1");
  c.image_size = {0, 0};
  save_stereo_calibration(tmp("act_nosize.yml"), c);
  ACT_CHECK_THROWS(load_stereo_calibration(tmp("act_nosize.yml")), ParseError, "image_size");
  c = paper_like_calibration();
  c.T = cv::Vec3d(0.25, 0, 0);  // right camera on the left
  ACT_CHECK_THROWS(StereoCamera::from_calibration(c), InvalidParameter, "T");

  // Hostile text (issue 13), parsed in memory as the fuzz harness does: each ends in a
  // ParseError naming the source and the line of the field, never a crash or a huge allocation.
  save_stereo_calibration(tmp("act_good.yml"), paper_like_calibration());
  std::string good;
  {
    std::ifstream in(tmp("act_good.yml"));
    good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ACT_CHECK(parse_stereo_calibration(good, "mem.yml").image_size == cv::Size(752, 480));
  auto with = [&](const std::string& key, const std::string& block) {  // replaces the value block of `key`
    std::string t = good;
    const std::size_t k = t.find("\n" + key + ":") + 1;
    std::size_t e = t.find("\n", k);
    while (e + 1 < t.size() && (t[e + 1] == ' ')) e = t.find("\n", e + 1);
    return t.replace(k, e - k, key + ": " + block);
  };
  auto line_of = [](const std::string& t, const std::string& key) {
    return std::to_string(std::count(t.begin(), t.begin() + static_cast<long>(t.find("\n" + key + ":") + 1), '\n') + 1);
  };
  const std::string mat = "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ ";
  const std::vector<std::tuple<std::string, std::string, std::string>> bad = {
      {"K1", mat + "460., 0., 375.5, 0., .inf, 239.5, 0., 0., 1. ]", "K1 holds NaN or infinity"},
      {"K1", mat + "460., 0., 375.5, 0., 460., 239.5, 0.5, 0., 1. ]", "must be [fx s cx; 0 fy cy; 0 0 1]"},
      {"K2", mat + "2e6, 0., 375.5, 0., 460., 239.5, 0., 0., 1. ]", "focal length over 1e6 px"},
      {"R", mat + "1., 0., 0., 0., 2., 0., 0., 0., 1. ]", "R is not a rotation"},
      {"T", "!!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ -0.25, .nan, 0. ]", "T holds NaN or infinity"},
      {"D1", "!!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 1e300, 0., 0., 0. ]", "distortion coefficient"},
      {"K1", "!!opencv-matrix\n   rows: 100000\n   cols: 100000\n   dt: d\n   data: [ 1. ]", "K1 has the wrong size (100000x100000)"},
      {"K1", "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 2. ]", "field K1 is not"},
      {"image_size", "[ 1e300, 480 ]", "image_size is out of bounds"},
      {"image_size", "[ 752, -480 ]", "image_size is out of bounds"},
      {"image_size", "[ 100000, 100000 ]", "image_size is out of bounds"},
  };
  for (const auto& [key, block, text] : bad) {
    const std::string t = with(key, block);
    ACT_CHECK_THROWS(parse_stereo_calibration(t, "mem.yml"), ParseError, "mem.yml:" + line_of(t, key) + ": ");
    ACT_CHECK_THROWS(parse_stereo_calibration(t, "mem.yml"), ParseError, text);
  }
  ACT_CHECK_THROWS(parse_stereo_calibration("%YAML:1.0\nK1: [ [ [ [\n", "mem.yml"), ParseError, "mem.yml");
  // What else OpenCV writes beside the fields (strings, counts, maps, block sequences) and
  // hand-edits (comments, quoted keys) are read past; the size may be a block sequence.
  {
    cv::FileStorage f(tmp("act_extra.yml"), cv::FileStorage::WRITE);
    const StereoCalibration g = paper_like_calibration();
    f << "calibration_time" << "Mon Dec 14 2026" << "nframes" << 12 << "board" << "{" << "w" << 9 << "h" << 6 << "}"
      << "image_size" << "[" << 752 << 480 << "]" << "K1" << cv::Mat(g.K1) << "D1" << g.D1 << "K2" << cv::Mat(g.K2) << "D2" << g.D2
      << "R" << cv::Mat(g.R) << "T" << cv::Mat(g.T);
  }
  ACT_CHECK(load_stereo_calibration(tmp("act_extra.yml")).image_size == cv::Size(752, 480));
  {
    std::string t = good;
    t.insert(t.find("\nK1:") + 1, "# the left camera\n\"K0\": 3   # not read\n");
    ACT_CHECK(parse_stereo_calibration(t, "mem.yml").K1(0, 0) == paper_like_calibration().K1(0, 0));
  }
  // Fuzz findings (fuzz/regressions/calibration/): OpenCV's own parser hung for ever on the
  // first and threw std::length_error on the second; both are ParseErrors at once now.
  ACT_CHECK_THROWS(parse_stereo_calibration("%YAML:1.0*--0.25 3\n   co!s: 1\n.0*--0.25 3\n   co!s: 1\n   :-5.   :-5.001]\n",
                                            "hang.yml"),
                   ParseError, "hang.yml:1: expected '%YAML:1.0'");
  ACT_CHECK_THROWS(parse_stereo_calibration("%YAML:1.0*--0.25age_size: [ 752, 480 ]\n", "len.yml"), ParseError, "len.yml:1:");
  ACT_CHECK_THROWS(parse_stereo_calibration("{ \"K1\": { \"type_id\": \"opencv-matrix\", \"rows\": 3, \"cols\": 3, \"data\": [ 1, 2 ",
                                            "t.json"),
                   ParseError, "t.json:1:");
  ACT_CHECK_THROWS(parse_stereo_calibration("<?xml version=\"1.0\"?>\n<opencv_storage>\n<K1 type_id=\"opencv-matrix\">\n<rows>3",
                                            "t.xml"),
                   ParseError, "t.xml:4:");
  ACT_CHECK_THROWS(parse_stereo_calibration(std::string(100000, '['), "deep.json"), ParseError, "deep.json");
  ACT_CHECK_THROWS(parse_stereo_calibration("", "mem.yml"), ParseError, "mem.yml");
  CalibrationLoadParams small;
  small.max_file_bytes = 100;
  ACT_CHECK_THROWS(load_stereo_calibration(tmp("act_good.yml"), "", small), ParseError, "over the limit of 100 bytes");
  // A corrupt number inside a YAML block names its own line (the reader named line 1 once).
  {
    const std::string t = with("K1", mat + "460., 0., 375.5, 0., 460., 239.5, 0., 0., one ]");
    ACT_CHECK_THROWS(parse_stereo_calibration(t, "mem.yml"), ParseError,
                     "mem.yml:" + std::to_string(std::stoi(line_of(t, "K1")) + 4) + ": expected a number, got 'one'");
    const std::string u = with("image_size", "\n  - 752\n  - abc");
    ACT_CHECK_THROWS(parse_stereo_calibration(u, "mem.yml"), ParseError,
                     "mem.yml:" + std::to_string(std::stoi(line_of(u, "image_size")) + 2) + ": expected a number, got 'abc'");
  }
}

// The camera mount: camera_mount's angles, and R_BC / t_BC in a calibration file.
void test_camera_mount() {
  const Eigen::Vector3d o(0.1, 0.02, -0.05);
  const double h = frames::pi<double>() / 2;
  ACT_CHECK((camera_mount(0.0, -0.3, 0.0, o).rotation - forward_camera_mount(-0.3, o).rotation).norm() < 1e-12);
  ACT_CHECK((camera_mount(0.0, -0.3, 0.0, o).translation - o).norm() < 1e-12);
  // Yaw turns the optical axis to body left, pitch up tilts it up (frames' yaw/pitch of a
  // direction), roll lowers the image's right side (camera x to body -z).
  ACT_CHECK((camera_mount(0.0, 0.0, h).rotation * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitY()).norm() < 1e-12);
  ACT_CHECK((camera_mount(h, 0.0, 0.0).rotation * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitZ()).norm() < 1e-12);
  ACT_CHECK(((camera_mount(0.1, 0.2, 0.3).rotation * Eigen::Vector3d::UnitZ()) - frames::direction_from_yaw_pitch(0.3, 0.2)).norm() <
            1e-12);
  // Through the file, in the three syntaxes; t_BC stays metres whatever translation_to_m says.
  StereoCalibration c = paper_like_calibration();
  c.T_BC = camera_mount(0.01, -0.2, 0.03, o);
  for (const char* name : {"act_mount.yml", "act_mount.xml", "act_mount.json"}) {
    StereoCalibration in_mm = c;  // T in millimetres, the mount in metres
    in_mm.T = c.T * 1000.0;
    save_stereo_calibration(tmp(name), in_mm);
    CalibrationLoadParams mm;
    mm.translation_to_m = 1e-3;
    const StereoCalibration r = load_stereo_calibration(tmp(name), "", mm);
    ACT_CHECK(r.T_BC.has_value() && cv::norm(r.T - c.T) < 1e-12);  // T scaled, t_BC not
    if (r.T_BC) {
      ACT_CHECK((r.T_BC->rotation - c.T_BC->rotation).norm() < 1e-12);
      ACT_CHECK((r.T_BC->translation - o).norm() < 1e-12);
    }
    const auto m = load_camera_mount(tmp(name));
    ACT_CHECK((m.rotation - c.T_BC->rotation).norm() < 1e-12 && (m.translation - o).norm() < 1e-12);
  }
  ACT_CHECK(!load_stereo_calibration(tmp("act_good.yml")).T_BC.has_value());
  ACT_CHECK_THROWS(load_camera_mount(tmp("act_good.yml")), ParseError, "act_good.yml: no camera mount");
  // Corrupt mounts: named field, named line.
  std::string good;
  {
    save_stereo_calibration(tmp("act_mount.yml"), c);
    std::ifstream in(tmp("act_mount.yml"));
    good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto line_of = [](const std::string& t, const std::string& key) {
    return std::to_string(std::count(t.begin(), t.begin() + static_cast<long>(t.find("\n" + key + ":") + 1), '\n') + 1);
  };
  auto cut = [&](const std::string& key) {  // removes the block of `key`
    std::string t = good;
    const std::size_t k = t.find("\n" + key + ":") + 1;
    std::size_t e = t.find("\n", k);
    while (e + 1 < t.size() && t[e + 1] == ' ') e = t.find("\n", e + 1);
    return t.erase(k, e + 1 - k);
  };
  const std::string rbc = "R_BC: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ ";
  const std::string tbc = "t_BC: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ ";
  const std::string base = cut("t_BC");
  const std::string no_mount = cut("R_BC").substr(0, cut("R_BC").find("\nt_BC:") + 1);
  const std::vector<std::tuple<std::string, std::string, std::string>> bad = {
      {no_mount + rbc + "1., 0., 0., 0., 2., 0., 0., 0., 1. ]\n" + tbc + "0., 0., 0. ]\n", "R_BC", "field R_BC is not a rotation"},
      {no_mount + rbc + "-1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n" + tbc + "0., 0., 0. ]\n", "R_BC", "field R_BC is not a rotation"},
      {base, "R_BC", "field R_BC without t_BC"},
      {cut("R_BC"), "t_BC", "field t_BC without R_BC"},
      {no_mount + rbc + "1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n" + tbc + "0., 100., 0. ]\n", "t_BC", "field t_BC: the camera is 100.000000 m from the body origin (at most 10 m"},
      {no_mount + rbc + "1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n" + tbc + "0., .nan, 0. ]\n", "t_BC", "field t_BC holds NaN"},
      {no_mount + rbc + "1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n" + "t_BC: [ 0, 0, 0 ]\n", "t_BC", "field t_BC is not an OpenCV matrix"},
  };
  for (const auto& [t, key, text] : bad) {
    ACT_CHECK_THROWS(parse_stereo_calibration(t, "mem.yml"), ParseError, "mem.yml:" + line_of(t, key) + ": " + text);
  }
}

// Rendered pairs at 3 to 8 m through the pipeline (ground-truth 2D keypoints, so that
// what is measured is the depth): disparity at the keypoints against the ground truth,
// fast path against full frame, and per-joint 3D error of Eq. 1.
struct DepthStats {
  std::vector<double> disp_err, fast_vs_full, err3d_surface, err3d_centre;
  std::array<std::vector<double>, kJointCount> per_joint;
  int joints = 0, ok = 0;
};

void depth_at_distance(double D, double azimuth, const SkeletonFrame<double>& pose, DepthStats& st) {
  StereoRenderer ren;
  RenderedStereoPair pr;
  const auto T_WR = test::look_at(pose.position(Joint::hip), D, azimuth, 1.6);
  ren.render(pose, T_WR, pr);
  const StereoCamera cam = ren.camera();
  Transform<double, frame::W, frame::B> T_WB;  // body = camera here: T_BC = identity
  T_WB.rotation = T_WR.rotation, T_WB.translation = T_WR.translation;
  const Transform<double, frame::B, frame::C> T_BC;
  FixedKeypointDetector det;
  Person2D gt;
  gt.pixel = pr.keypoints;
  gt.valid = pr.visible;
  gt.confidence.fill(1.f);
  det.set(gt);
  SkeletonPipelineParams full_p;
  full_p.full_frame = true;
  SkeletonPipeline fast(cam, det, {}, T_BC), full(cam, det, full_p, T_BC);
  SkeletonResult rf, rs;
  ACT_CHECK(fast.process(pr.left, pr.right, T_WB, rs) == FrameStatus::ok);
  ACT_CHECK(full.process(pr.left, pr.right, T_WB, rf) == FrameStatus::ok);
  std::cout << "  D = " << D << " m, azimuth " << azimuth << ": " << fast.estimator().crops_used() << " crops;";
  const KeypointPixels& probe = fast.probes();  // where the depths were read
  for (int j = 0; j < kJointCount; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    if (!pr.visible.test(ju)) continue;
    ++st.joints;
    const auto& f = rs.depth[ju];
    if (f.status == DepthStatus::ok && rf.depth[ju].status == DepthStatus::ok)
      st.fast_vs_full.push_back(std::abs(f.disparity - rf.depth[ju].disparity));
    if (f.status != DepthStatus::ok) {
      const cv::Point2f q = probe[ju];
      const float gz = pr.depth.at<float>(static_cast<int>(std::lround(q.y)), static_cast<int>(std::lround(q.x)));
      std::cout << " " << kJointNames[ju] << ": " << to_string(f.status) << " (disparity " << f.disparity << ", truth "
                << cam.disparity_from_depth(gz) << ");";
      continue;
    }
    ++st.ok;
    const cv::Point2f q = probe[ju];
    const float gz = pr.depth.at<float>(static_cast<int>(std::lround(q.y)), static_cast<int>(std::lround(q.x)));
    st.disp_err.push_back(std::abs(f.disparity - cam.disparity_from_depth(gz)));
    const Eigen::Vector3d surface = cam.back_project<double>(pr.keypoints[ju].x, pr.keypoints[ju].y, gz);
    st.err3d_surface.push_back((rs.camera.positions.col(j) - surface).norm());
    const double ec = (rs.world.positions.col(j) - pose.positions.col(j)).norm();
    st.err3d_centre.push_back(ec);
    st.per_joint[ju].push_back(ec);
  }
  std::cout << "\n";
}

void test_synthetic_depth(const std::vector<SkeletonFrame<double>>& poses, const char* what) {
  DepthStats st;
  for (std::size_t i = 0; i < poses.size(); ++i)
    for (double D : {3.0, 5.0, 8.0}) depth_at_distance(D, 0.4 + 2.1 * double(i) + 0.3 * D, poses[i], st);
  const double share_ok = double(st.ok) / std::max(1, st.joints);
  std::vector<double> c = st.err3d_centre;
  std::sort(c.begin(), c.end());
  const double p90 = c.empty() ? std::nan("") : c[c.size() * 9 / 10];
  std::cout << std::setprecision(3) << what << ": " << st.ok << "/" << st.joints << " visible joints with depth ("
            << 100 * share_ok << " %); median |disparity error| " << median(st.disp_err)
            << " px; median |fast - full| " << median(st.fast_vs_full) << " px over " << st.fast_vs_full.size()
            << " joints; 3D error median " << median(st.err3d_surface) << " m to the surface, " << median(st.err3d_centre)
            << " m to the joint centre (90th percentile " << p90 << " m)\n  per joint, median 3D error to the centre (m):";
  for (int j = 0; j < kJointCount; ++j) {
    const auto& v = st.per_joint[static_cast<std::size_t>(j)];
    std::cout << " " << kJointNames[static_cast<std::size_t>(j)] << " " << median(v);
    // The visible surface lies up to the limb radius in front of the joint centre; on
    // top of that, SGBM's error at 3 to 8 m.
    if (!v.empty()) ACT_CHECK(median(v) <= StereoRenderer::joint_radius(static_cast<Joint>(j)) + 0.12);
  }
  std::cout << "\n";
  ACT_CHECK(share_ok >= 0.85);
  ACT_CHECK(median(st.disp_err) <= 0.25);
  ACT_CHECK(median(st.fast_vs_full) <= 0.1);
  ACT_CHECK(median(st.err3d_surface) <= 0.05);
  ACT_CHECK(median(st.err3d_centre) <= 0.12);
  ACT_CHECK(p90 <= 0.3);
}

void test_depth_reasons() {
  StereoRenderer ren;
  RenderedStereoPair pr;
  ren.render(test::walking_pose(), test::look_at({0, 0, 1}, 5, 0.4, 1.6), pr);
  cv::Mat gl, gr;
  cv::cvtColor(pr.left, gl, cv::COLOR_BGR2GRAY);
  cv::cvtColor(pr.right, gr, cv::COLOR_BGR2GRAY);
  KeypointDepthEstimator est;
  const StereoCamera cam = ren.camera();
  KeypointPixels kp = pr.keypoints;
  JointMask use = pr.visible;
  use.reset(index(Joint::nose));                              // not detected
  kp[index(Joint::left_hand)] = {60, 200};                     // in the unmatched left band
  kp[index(Joint::right_hand)] = {800, 200};                   // outside
  KeypointDepths out;
  ACT_CHECK(est.compute_at_keypoints(gl, gr, kp, use, cam, out) == FrameStatus::ok);
  ACT_CHECK(out[index(Joint::nose)].status == DepthStatus::not_detected);
  ACT_CHECK(out[index(Joint::left_hand)].status == DepthStatus::outside_matchable_area);
  ACT_CHECK(out[index(Joint::right_hand)].status == DepthStatus::outside_image);
  ACT_CHECK(out[index(Joint::hip)].status == DepthStatus::ok);
  // No texture at all: no valid disparity anywhere.
  const cv::Mat flat(480, 752, CV_8UC1, cv::Scalar(128));
  ACT_CHECK(est.compute_at_keypoints(flat, flat, kp, use, cam, out) == FrameStatus::ok);
  // (SGBM gives a featureless pair disparity min_disparity = 0, i.e. infinitely far)
  ACT_CHECK(out[index(Joint::hip)].status == DepthStatus::no_valid_disparity ||
            out[index(Joint::hip)].status == DepthStatus::out_of_range);
  for (DepthStatus s : {DepthStatus::ok, DepthStatus::depth_edge, DepthStatus::out_of_range}) ACT_CHECK(!to_string(s).empty());
  // sample_keypoint on a made-up disparity map: sub-pixel median, a depth edge, too few valid.
  {
    cv::Mat d(480, 752, CV_16S, cv::Scalar(16 * 20 + 8));  // 20.5 px
    for (int y = 0; y < 480; ++y)
      for (int x = 400; x < 752; ++x) d.at<short>(y, x) = 16 * 40;  // a nearer surface right of x = 400
    d.at<short>(300, 200) = 16 * 90;                                   // one outlier in a window
    const SgbmParams sg;
    const KeypointSamplingParams sp;
    ACT_CHECK_NEAR(sample_keypoint(d, {0, 0}, {200.3f, 299.6f}, sg, sp, cam, d.size()).disparity, 20.5, 1e-6);
    ACT_CHECK(sample_keypoint(d, {0, 0}, {200.3f, 299.6f}, sg, sp, cam, d.size()).status == DepthStatus::ok);
    ACT_CHECK_NEAR(sample_keypoint(d, {0, 0}, {200.f, 300.f}, sg, sp, cam, d.size()).depth, cam.depth_from_disparity(20.5), 1e-4);
    // two surfaces in the window: the median is that of the one covering most of it
    ACT_CHECK_NEAR(sample_keypoint(d, {0, 0}, {399.6f, 100.f}, sg, sp, cam, d.size()).disparity, 40.0, 1e-6);
    ACT_CHECK_NEAR(sample_keypoint(d, {0, 0}, {398.4f, 100.f}, sg, sp, cam, d.size()).disparity, 20.5, 1e-6);
    // no surface dominates (values spread over 25 px): rejected
    for (int y = 90; y < 110; ++y)
      for (int x = 250; x < 270; ++x) d.at<short>(y, x) = static_cast<short>(16 * (10 + 5 * (x % 5) + (y % 5)));
    ACT_CHECK(sample_keypoint(d, {0, 0}, {260.f, 100.f}, sg, sp, cam, d.size()).status == DepthStatus::depth_edge);
    d(cv::Rect(150, 50, 20, 20)).setTo(-16);  // unmatched
    ACT_CHECK(sample_keypoint(d, {0, 0}, {160.f, 60.f}, sg, sp, cam, d.size()).status == DepthStatus::no_valid_disparity);
  }
  // A tight range rejects a valid depth as out of range.
  KeypointSamplingParams near;
  near.max_depth_m = 2.0;
  KeypointDepthEstimator est2({}, near);
  ACT_CHECK(est2.compute_at_keypoints(gl, gr, kp, use, cam, out) == FrameStatus::ok);
  ACT_CHECK(out[index(Joint::hip)].status == DepthStatus::out_of_range);
  // Bad frames: a status, no throw.
  cv::Mat d;
  ACT_CHECK(est.compute_full(cv::Mat(), gr, d) == FrameStatus::empty_image);
  ACT_CHECK(est.compute_full(gl, gr(cv::Rect(0, 0, 700, 480)), d) == FrameStatus::size_mismatch);
  ACT_CHECK(est.compute_at_keypoints(pr.left, pr.right, kp, use, cam, out) == FrameStatus::wrong_type);
  // Bad parameters: set-up throws naming the field.
  SgbmParams bad;
  bad.num_disparities = 100;
  ACT_CHECK_THROWS(KeypointDepthEstimator{bad}, InvalidParameter, "num_disparities");
  bad = {};
  bad.block_size = 4;
  ACT_CHECK_THROWS(KeypointDepthEstimator{bad}, InvalidParameter, "block_size");
  KeypointSamplingParams bs;
  bs.min_valid = 0;
  ACT_CHECK_THROWS(KeypointDepthEstimator({}, bs), InvalidParameter, "min_valid");
}

void test_pipeline() {
  StereoRenderer ren;
  RenderedStereoPair pr;
  const SkeletonFrame<double> pose = test::walking_pose(Eigen::Vector3d(4, 2, 0));
  // The drone: level, 6 m from the subject, camera pitched 10 degrees down.
  const double yaw = 2.4, pitch = -0.17;
  const Eigen::Vector3d drone = pose.position(Joint::hip) - 6.0 * frames::direction_from_yaw_pitch(yaw, 0.0) +
                                Eigen::Vector3d(0, 0, 1.0);
  const auto T_WB = level_pose(drone, yaw);
  const auto T_BC = forward_camera_mount(pitch, Eigen::Vector3d(0.1, 0.125, 0));
  const StereoCamera cam = ren.camera();
  ren.render(pose, cam.rectified_to_world(T_WB, T_BC), pr);
  FixedKeypointDetector det;
  Person2D gt;
  gt.pixel = pr.keypoints;
  gt.valid = pr.in_view;
  gt.confidence.fill(0.9f);
  det.set(gt);
  SkeletonPipeline pipe(cam, det, {}, T_BC);
  SkeletonResult res;
  ACT_CHECK(pipe.process(pr.left, pr.right, T_WB, res) == FrameStatus::ok);
  int ok = 0;
  for (int j = 0; j < kJointCount; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    if (!res.world.valid.test(ju)) {
      std::cout << "  pipeline: " << kJointNames[ju] << ": " << to_string(res.depth[ju].status) << "\n";
      continue;
    }
    ++ok;
    const double e = (res.world.positions.col(j) - pose.positions.col(j)).norm();
    ACT_CHECK(e <= StereoRenderer::joint_radius(static_cast<Joint>(j)) + 0.03 + 36.0 / 115.0 * 0.5);
    // camera and world frames agree through the pose
    ACT_CHECK((cam.rectified_to_world(T_WB, T_BC).apply(res.camera.positions.col(j)) - res.world.positions.col(j)).norm() < 1e-9);
  }
  std::cout << "pipeline at 6 m: " << ok << "/13 joints, mean joint distance to ground truth "
            << mean_joint_distance(res.world, pose) << " m\n";
  ACT_CHECK(ok >= 12);
  ACT_CHECK(mean_joint_distance(res.world, pose) < 0.12);

  // Every detected person to 3D (the multi-person tracker's input, act/refinement/subject_tracker.hpp):
  // for the main subject, reconstruct_person() is exactly the pipeline's own result.
  {
    SkeletonFrame<double> w;
    KeypointDepths d{};
    ACT_CHECK(pipe.reconstruct_person(0, w, &d));
    ACT_CHECK(w.valid == res.world.valid);
    bool same = true;
    for (int j = 0; j < kJointCount; ++j)
      if (w.valid.test(static_cast<std::size_t>(j))) same = same && w.positions.col(j) == res.world.positions.col(j);
    ACT_CHECK(same);
    ACT_CHECK(!pipe.reconstruct_person(1, w));  // one person detected
    ACT_CHECK(w.valid.none());
    // Two people reported (the second: the same keypoints, less sure): the main subject is the
    // first and both reconstruct; a failed frame leaves nothing to reconstruct.
    Person2D second = gt;
    second.confidence.fill(0.5f);
    FixedKeypointDetector two;
    two.set(std::vector<Person2D>{second, gt});
    SkeletonPipeline pipe2(cam, two, {}, T_BC);
    SkeletonResult r2;
    ACT_CHECK(pipe2.process(pr.left, pr.right, T_WB, r2) == FrameStatus::ok && r2.people == 2);
    SkeletonFrame<double> w0, w1;
    ACT_CHECK(pipe2.reconstruct_person(0, w0) && pipe2.reconstruct_person(1, w1));
    ACT_CHECK(w1.valid == r2.world.valid && w0.valid.count() >= 12);
    ACT_CHECK(mean_joint_distance(w0, pose) < 0.12);
    ACT_CHECK(pipe2.process(cv::Mat(), pr.right, T_WB, r2) == FrameStatus::empty_image);
    ACT_CHECK(!pipe2.reconstruct_person(0, w0));
  }

  // Warm frames allocate nothing (operator new) and keep their buffers.
  ACT_CHECK(pipe.process(pr.left, pr.right, T_WB, res) == FrameStatus::ok);
  const void* grey = pipe.grey_left().data;
  const long before = act::test::allocations();
  bool all_ok = true;  // (checked after counting: a check builds a std::string)
  for (int i = 0; i < 3; ++i) all_ok = all_ok && pipe.process(pr.left, pr.right, T_WB, res) == FrameStatus::ok;
  const long frame_news = act::test::allocations() - before;
  // cv::StereoSGBM::compute itself allocates small work objects on every call (OpenCV's
  // internals); count those on crops of the same sizes: the rest must be zero.
  long sgbm_news = 0;
  {
    cv::Ptr<cv::StereoSGBM> sg = make_sgbm({});
    sg->setSpeckleWindowSize(0);
    std::vector<cv::Mat> L, R, D;
    for (int i = 0; i < pipe.estimator().crops_used(); ++i) {
      const cv::Rect rc = pipe.estimator().crop(i);
      L.push_back(pipe.grey_left()(rc).clone());
      R.push_back(cv::Mat(rc.size(), CV_8UC1, cv::Scalar(0)));
      D.push_back(cv::Mat(rc.size(), CV_16S));
      sg->compute(L.back(), R.back(), D.back());  // warm
    }
    const long b0 = act::test::allocations();
    for (std::size_t i = 0; i < L.size(); ++i) sg->compute(L[i], R[i], D[i]);
    sgbm_news = 3 * (act::test::allocations() - b0);
  }
  std::cout << "operator new calls in 3 warm frames: " << frame_news << ", of which inside cv::StereoSGBM::compute "
            << sgbm_news << " (" << pipe.estimator().crops_used() << " crops per frame)\n";
  ACT_CHECK(all_ok);
  ACT_CHECK(frame_news == sgbm_news);
  ACT_CHECK(pipe.grey_left().data == grey);

  // Full-frame mode agrees with the fast path.
  SkeletonPipelineParams fp;
  fp.full_frame = true;
  SkeletonPipeline full(cam, det, fp, T_BC);
  SkeletonResult rf;
  ACT_CHECK(full.process(pr.left, pr.right, T_WB, rf) == FrameStatus::ok && !full.disparity().empty());
  std::vector<double> dd;
  for (int j = 0; j < kJointCount; ++j)
    if (rf.depth[static_cast<std::size_t>(j)].status == DepthStatus::ok && res.depth[static_cast<std::size_t>(j)].status == DepthStatus::ok)
      dd.push_back(std::abs(rf.depth[static_cast<std::size_t>(j)].disparity - res.depth[static_cast<std::size_t>(j)].disparity));
  ACT_CHECK(median(dd) <= 0.1);

  // Bad frames: statuses, no throw, no valid joint.
  ACT_CHECK(pipe.process(cv::Mat(), pr.right, T_WB, res) == FrameStatus::empty_image && res.world.valid.none());
  ACT_CHECK(pipe.process(pr.left, pr.right(cv::Rect(0, 0, 700, 480)), T_WB, res) == FrameStatus::size_mismatch);
  cv::Mat small;
  cv::resize(pr.left, small, {376, 240});
  ACT_CHECK(pipe.process(small, small, T_WB, res) == FrameStatus::size_mismatch);
  cv::Mat l16;
  pr.left.convertTo(l16, CV_16U);
  ACT_CHECK(pipe.process(l16, l16, T_WB, res) == FrameStatus::wrong_type);
  cv::Mat grey_r;
  cv::cvtColor(pr.right, grey_r, cv::COLOR_BGR2GRAY);
  ACT_CHECK(pipe.process(pr.left, grey_r, T_WB, res) == FrameStatus::wrong_type);
  det.clear();
  ACT_CHECK(pipe.process(pr.left, pr.right, T_WB, res) == FrameStatus::no_person && res.world.valid.none());
  ACT_CHECK(to_string(FrameStatus::no_person) == "no_person");
}

// The calibrated path: render the rectified views of a distorted, slightly rotated rig,
// warp them back to raw (distorted) images, and run the pipeline with the calibration.
void test_calibrated_pipeline() {
  const StereoCalibration c = paper_like_calibration();
  const StereoCamera cam = StereoCamera::from_calibration(c);
  StereoRendererParams rp;
  rp.fx = cam.fx(), rp.fy = cam.fy(), rp.cx = cam.cx(), rp.cy = cam.cy(), rp.baseline_m = cam.baseline();
  StereoRenderer ren(rp);
  RenderedStereoPair pr;
  const SkeletonFrame<double> pose = test::walking_pose();
  const double yaw = -0.6;
  const Eigen::Vector3d drone = pose.position(Joint::hip) - 5.0 * frames::direction_from_yaw_pitch(yaw, 0.0) +
                                Eigen::Vector3d(0, 0, 0.6);
  const auto T_WB = level_pose(drone, yaw);
  const auto T_BC = forward_camera_mount(-0.1);
  ren.render(pose, cam.rectified_to_world(T_WB, T_BC), pr);
  cv::Mat raw[2];
  for (int k = 0; k < 2; ++k) {
    std::vector<cv::Point2f> px, rect;
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 752; ++x) px.emplace_back(float(x), float(y));
    cam.rectify_points(k, px, rect);
    cv::Mat mx(480, 752, CV_32F), my(480, 752, CV_32F);
    for (int i = 0; i < 480 * 752; ++i) mx.at<float>(i) = rect[std::size_t(i)].x, my.at<float>(i) = rect[std::size_t(i)].y;
    cv::remap(k == 0 ? pr.left : pr.right, raw[k], mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  }
  FixedKeypointDetector det;
  Person2D gt;
  gt.pixel = pr.keypoints;  // keypoints in the rectified left image, as the detector sees it
  gt.valid = pr.in_view;
  gt.confidence.fill(0.9f);
  det.set(gt);
  SkeletonPipeline pipe(cam, det, {}, T_BC);
  SkeletonResult res;
  ACT_CHECK(pipe.process(raw[0], raw[1], T_WB, res) == FrameStatus::ok);
  std::cout << "calibrated pipeline at 5 m: " << res.world.valid.count() << "/13 joints, mean joint distance "
            << mean_joint_distance(res.world, pose) << " m\n";
  ACT_CHECK(res.world.valid.count() >= 11);
  ACT_CHECK(mean_joint_distance(res.world, pose) < 0.15);
}

}  // namespace

int main() {
  cv::setNumThreads(1);
  test_eq1();
  test_frames();
  test_calibration();
  test_bad_calibration();
  test_camera_mount();
  test_depth_reasons();
  // Poses: a constructed walking pose, and real CMU poses when ACT_MOCAP_DIR is set.
  test_synthetic_depth({test::walking_pose()}, "constructed walking pose");
  const char* mocap = std::getenv("ACT_MOCAP_DIR");
  if (mocap != nullptr && *mocap != '\0' && std::filesystem::is_directory(mocap)) {
    std::vector<SkeletonFrame<double>> poses;
    for (const char* clip : {"02_01.amc", "05_02.amc", "09_01.amc", "135_06.amc"}) {
      const SkeletonSequence<double> seq = mocap::load_clip(std::filesystem::path(mocap) / clip);
      ACT_CHECK(!seq.empty());
      if (seq.empty()) continue;
      SkeletonFrame<double> f = seq.frames[seq.size() / 2];
      Eigen::Vector3d shift = -f.position(Joint::hip);
      shift.z() = 0;  // stand where the camera looks, keep the height above the floor
      for (int j = 0; j < kJointCount; ++j) f.positions.col(j) += shift;
      poses.push_back(f);
    }
    test_synthetic_depth(poses, "CMU poses (02_01 walk, 05_02 dance, 09_01 run, 135_06 martial-arts walk)");
  } else {
    std::cout << "note: ACT_MOCAP_DIR not set: CMU poses skipped\n";
  }
  test_pipeline();
  test_calibrated_pipeline();
  return test::finish();
}
