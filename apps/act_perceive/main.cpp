// act_perceive: offline 3D skeletons from a stereo pair (paper Sec. III.A).
//
//   act_perceive --left L --right R --calib rig.yml --model pose.onnx [--config x.prototxt]
//                [--layout coco|mpi] [--poses drone.csv] [--csv out.csv] [--video out.avi]
//     L, R: two videos, or two image sequences as printf patterns (left_%04d.png).
//     rig.yml: OpenCV stereo calibration (K1 D1 K2 D2 R T image_size; --calib2 for a split
//     intrinsics/extrinsics pair), as act_calibrate writes it; its camera mount (R_BC, t_BC)
//     when it has one, else --mount-pitch-deg. drone.csv: frame,x,y,z,qw,qx,qy,qz (W, body FLU), one
//     line per frame; without it W is the body frame at the first frame.
//     Writes one CSV row per frame and joint and an annotated video of the rectified left view.
//     --subjects FILE: every person the detector found goes to 3D and through the multi-person
//     tracker (act/refinement/subject_tracker.hpp, up to 4 people): one row per frame and
//     followed subject (id, status, hip, joints). Times: the recording's capture times; videos
//     and image sequences: the video's frame rate, 25 fps when it has none.
//   act_perceive --recording DIR --model pose.onnx [--calib rig.yml] [...]
//     Replays a stereo recording (StereoRecorder's layout, docs/perception.md "Stereo sources")
//     through the same pipeline: the calibration defaults to DIR/calibration.yml and the drone
//     pose of each pair is DIR/poses.csv interpolated at the pair's capture time (--poses, by
//     pair number, overrides it). Without --model, a recording of act_onboard's simulated camera
//     replays the stand-in detector's keypoints (DIR/keypoints.csv) and its SGBM range
//     (DIR/pipeline.yml): the same skeletons as the flight's skeletons.csv.
//   act_perceive demo --out DIR [--frames N]
//     Renders a synthetic stereo sequence of a walking person (CMU 02_01 when ACT_MOCAP_DIR
//     is set, else act's synthetic walker), its calibration, runs the pipeline with the
//     ground-truth 2D keypoints, and writes the figures of docs/perception.md (and the Aloe
//     disparity with --aloe DIR), the sequence as a recording (DIR/recording, synthetic
//     capture times at 25 fps, the drone's pose log) and drone_poses.csv (the same poses by frame).
// Every option is checked before any work (act_apps/cli.hpp): a bad value exits 1.
#include <act/perception/openpose_detector.hpp>
#include <act/perception/recorded_keypoints.hpp>
#include <act/perception/skeleton_pipeline.hpp>
#include <act/perception/stereo_recorder.hpp>
#include <act/perception/stereo_renderer.hpp>
#include <act/perception/stereo_replay.hpp>
#include <act/refinement/subject_tracker.hpp>

#include <act_apps/cli.hpp>
#include <act_apps/clips.hpp>
#include <act_apps/output.hpp>
#include <act_apps/skeleton_csv.hpp>

#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <utility>
#include <vector>

#include "scene.hpp"

#include <act/mocap/load.hpp>
#include <act/mocap/synthetic.hpp>

using namespace act;
using namespace act::perception;
namespace fs = std::filesystem;

namespace {

const cv::Scalar kOk(60, 220, 60), kBad(40, 40, 230);

void draw(cv::Mat& img, const SkeletonResult& r) {
  const Person2D& p = r.keypoints;
  for (const Limb& l : kLimbs) {
    const auto a = static_cast<std::size_t>(index(l.a)), b = static_cast<std::size_t>(index(l.b));
    if (p.valid.test(a) && p.valid.test(b)) cv::line(img, p.pixel[a], p.pixel[b], cv::Scalar(255, 200, 0), 2, cv::LINE_AA);
  }
  for (int j = 0; j < kJointCount; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    if (!p.valid.test(ju)) continue;
    const bool ok = r.world.valid.test(ju);
    cv::circle(img, p.pixel[ju], 4, ok ? kOk : kBad, -1, cv::LINE_AA);
    if (ok) {
      char t[32];
      std::snprintf(t, sizeof t, "%.2f", r.camera.positions(2, j));
      cv::putText(img, t, p.pixel[ju] + cv::Point2f(6, -4), cv::FONT_HERSHEY_SIMPLEX, 0.35, kOk, 1, cv::LINE_AA);
    }
  }
  cv::putText(img, std::string(to_string(r.status)), {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              r.status == FrameStatus::ok ? kOk : kBad, 1, cv::LINE_AA);
}

void write_csv_header(std::ostream& o) { act::apps::write_skeleton_csv_header(o); }
void write_csv(std::ostream& o, int frame, const SkeletonResult& r) { act::apps::write_skeleton_csv(o, frame, r); }

std::map<int, Transform<double, frame::W, frame::B>> read_poses(const std::string& file) {
  std::map<int, Transform<double, frame::W, frame::B>> m;
  std::ifstream in(file);
  if (!in) throw ParseError(file, 0, "cannot open drone pose file");
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0]))) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    int f;
    double x, y, z, qw, qx, qy, qz;
    if (!(s >> f >> x >> y >> z >> qw >> qx >> qy >> qz))
      throw ParseError(file, n, "expected frame,x,y,z,qw,qx,qy,qz");
    const Eigen::Quaterniond q(qw, qx, qy, qz);
    if (!Eigen::Vector3d(x, y, z).allFinite() || !q.coeffs().allFinite() || !(q.norm() > 1e-6) ||
        !(Eigen::Vector3d(x, y, z).norm() < 1e6))
      throw ParseError(file, n, "expected a finite position (within 1000 km) and a non-zero finite quaternion");
    m[f] = drone_pose(Eigen::Vector3d(x, y, z), Eigen::Quaterniond(qw, qx, qy, qz));
  }
  return m;
}

struct RunOptions {
  std::string left, right, recording, calib, calib2, model, config, layout, poses, csv, video, subjects;
  double t_scale = 1.0, mount_pitch_deg = 0;
  bool pitch_given = false, full_frame = false;
};

int run(RunOptions o) {
  const bool replay = !o.recording.empty();
  if (replay && o.calib.empty()) {
    o.calib = (fs::path(o.recording) / recording::kCalibration).string();
    if (!fs::is_regular_file(o.calib)) {
      std::cerr << "act_perceive: the recording " << o.recording << " has no " << recording::kCalibration << ": pass --calib\n";
      return 1;
    }
  }
  if (!replay && (o.left.empty() || o.right.empty() || o.calib.empty())) {
    std::cerr << "act_perceive: need --left, --right and --calib, or --recording DIR (see --help)\n";
    return 1;
  }
  // The calibration first: a bad file is reported whatever else is missing.
  CalibrationLoadParams lo;
  lo.translation_to_m = o.t_scale;
  const StereoCalibration calibration = load_stereo_calibration(o.calib, o.calib2, lo);
  Transform<double, frame::B, frame::C> T_BC = forward_camera_mount(o.mount_pitch_deg * frames::pi<double>() / 180);
  if (calibration.T_BC) {
    if (o.pitch_given) {
      std::cerr << "act_perceive: --mount-pitch-deg: " << o.calib
                << " gives the camera mount (R_BC, t_BC, written by act_calibrate); drop one of the two\n";
      return 1;
    }
    T_BC = *calibration.T_BC;
    std::cout << "act_perceive: camera mount from " << o.calib << " (R_BC, t_BC)\n";
  }
  const StereoCamera cam = StereoCamera::for_calibration(calibration);
  // A recording of the simulated camera keeps the stand-in detector's keypoints (its truth is
  // not in the images): without --model they are replayed (recorded_keypoints.hpp).
  const fs::path recorded_kp = replay ? fs::path(o.recording) / recording::kKeypoints : fs::path();
  std::unique_ptr<RecordedKeypointDetector> recorded;
  if (o.model.empty() && replay && fs::is_regular_file(recorded_kp)) {
    recorded = std::make_unique<RecordedKeypointDetector>(recorded_kp.string());
    std::cout << "act_perceive: the detector's keypoints from " << recorded_kp.string() << " (" << recorded->size()
              << " pairs; the recording's own detector was the stand-in)\n";
  }
  if (o.model.empty() && !recorded) {
    std::cerr << "act_perceive: no OpenPose model given: pass --model pose.onnx, or --model "
                 "pose_iter_440000.caffemodel --config pose_deploy_linevec.prototxt (COCO-18; --layout mpi for "
                 "MPI-15).\n  "
              << OpenPoseDetector::missing_model_text() << "\n";
    return 1;
  }
  // A recording is checked whole first (timestamps, images, pose log): errors name file and line.
  // Its poses are by capture time (unless --poses gives them by frame).
  std::vector<PoseSample> pose_log;
  std::unique_ptr<RecordingSource> rec;
  if (replay) {
    rec = std::make_unique<RecordingSource>(fs::path(o.recording));
    const fs::path log = fs::path(o.recording) / recording::kPoses;
    if (o.poses.empty() && fs::exists(log)) pose_log = recording::read_pose_log(log);
  }
  OpenPoseParams op;
  op.layout = o.layout == "mpi" ? OpenPoseLayout::mpi15 : OpenPoseLayout::coco18;
  std::unique_ptr<OpenPoseDetector> openpose;
  if (!recorded) openpose = std::make_unique<OpenPoseDetector>(o.model, o.config, op, cam.image_size());
  SkeletonPipelineParams pp;
  pp.full_frame = o.full_frame;
  if (replay && fs::is_regular_file(fs::path(o.recording) / "pipeline.yml")) {
    // the live pipeline's SGBM disparity range (act_onboard --record writes it with the recording)
    const std::string f = (fs::path(o.recording) / "pipeline.yml").string();
    cv::FileStorage fsr(f, cv::FileStorage::READ);
    const int nd = fsr.isOpened() ? static_cast<int>(fsr["num_disparities"]) : 0;
    if (nd <= 0 || nd % 16 != 0) throw ParseError(f, 0, "num_disparities: expected a positive multiple of 16");
    pp.sgbm.num_disparities = nd;
  }
  KeypointDetector& det = recorded ? static_cast<KeypointDetector&>(*recorded) : *openpose;
  SkeletonPipeline pipe(cam, det, pp, T_BC);
  const auto poses = o.poses.empty() ? std::map<int, Transform<double, frame::W, frame::B>>{} : read_poses(o.poses);

  cv::VideoCapture L, R;
  if (!replay) {
    L.open(o.left);
    R.open(o.right);
    if (!L.isOpened()) throw ParseError(o.left, 0, "cannot open the left video or image sequence");
    if (!R.isOpened()) throw ParseError(o.right, 0, "cannot open the right video or image sequence");
  }
  std::ofstream out;
  if (!o.csv.empty()) {
    out.open(o.csv);
    if (!out) throw ParseError(o.csv, 0, "cannot write");
    write_csv_header(out);
  }
  std::ofstream subj;
  act::refinement::SubjectTracker<double, 4> tracker;
  act::refinement::SubjectTracker<double, 4>::Input people_3d;
  int subject_ids = 0;
  double fps = 25;
  if (!o.subjects.empty()) {
    subj.open(o.subjects);
    if (!subj) throw ParseError(o.subjects, 0, "cannot write");
    subj << "frame,t_s,id,status,hip_x,hip_y,hip_z,joints\n";
    if (!replay && L.get(cv::CAP_PROP_FPS) > 0) fps = L.get(cv::CAP_PROP_FPS);
  }
  cv::VideoWriter vw;
  StereoFrame sf;
  cv::Mat ann;
  SkeletonResult res;
  int frame = 0, ok_frames = 0, joints = 0, no_pose = 0;
  Transform<double, frame::W, frame::B> T_WB;
  const auto next = [&]() -> bool {
    if (!replay) return L.read(sf.left) && R.read(sf.right);
    const PairResult r = rec->latest_pair(sf, 0);
    if (r.last_drop != DropReason::none)
      std::cerr << "recording: a pair before frame " << frame << " was dropped (" << to_string(r.last_drop) << ")\n";
    return r.status == PairStatus::ok;
  };
  while (next()) {
    if (auto it = poses.find(frame); it != poses.end()) T_WB = it->second;
    else if (!poses.empty()) std::cerr << "frame " << frame << ": no drone pose, keeping the last one\n";
    if (!pose_log.empty()) {
      PoseSample ps;
      if (pose_at(pose_log, sf.capture_time_s(), ps)) T_WB = drone_pose(ps.p_W, ps.q_WB);
      else ++no_pose;
    }
    if (recorded) recorded->set_pair(sf.pair_seq);
    pipe.process(sf.left, sf.right, T_WB, res);
    ok_frames += res.status == FrameStatus::ok;
    joints += static_cast<int>(res.world.valid.count());
    if (out) write_csv(out, frame, res);
    if (!o.video.empty()) {
      const cv::Mat& base = pipe.rectified_left().empty() ? sf.left : pipe.rectified_left();
      if (base.channels() == 1) cv::cvtColor(base, ann, cv::COLOR_GRAY2BGR);
      else base.copyTo(ann);
      draw(ann, res);
      if (!vw.isOpened()) {
        vw.open(o.video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, ann.size());
        if (!vw.isOpened()) throw ParseError(o.video, 0, "cannot write the video (MJPG .avi)");
      }
      vw.write(ann);
    }
    if (subj) {  // every person to 3D, then identities (after the video: probes() now follow the last person)
      people_3d.clear();
      SkeletonFrame<double> w;
      // the most confident people first: capacity keeps them
      std::vector<std::pair<float, std::size_t>> order;
      for (std::size_t i = 0; res.status == FrameStatus::ok && i < pipe.people().size(); ++i) {
        float c = 0;
        for (float x : pipe.people()[i].confidence) c += x;
        order.emplace_back(-c, i);
      }
      std::sort(order.begin(), order.end());
      for (const auto& [c, i] : order)
        if (pipe.reconstruct_person(i, w) && w.valid.any()) people_3d.push(w);
      const double t = replay ? sf.capture_time_s() : frame / fps;
      const auto tr = tracker.update(t, people_3d);
      subject_ids += tr.new_subjects;
      if (tr.dropped_overflow > 0) std::cerr << "frame " << frame << ": " << tr.dropped_overflow << " people beyond 4 ignored\n";
      for (const auto& s : tracker.subjects()) {
        if (!s.followed()) continue;
        const Eigen::Vector3d hip = s.refined.position(Joint::hip);
        subj << frame << ',' << t << ',' << s.id << ',' << act::refinement::to_string(s.status) << ',' << hip.x() << ','
             << hip.y() << ',' << hip.z() << ',' << s.refined.valid.count() << '\n';
      }
    }
    ++frame;
  }
  if (no_pose > 0)
    std::cerr << "act_perceive: " << no_pose << " frames had no pose in " << o.recording << "/" << recording::kPoses
              << " near their capture time: kept the last one\n";
  std::cout << "act_perceive: " << frame << " frames, " << ok_frames << " with a person, " << joints
            << " joints with a 3D position" << (replay ? ", from the recording " + o.recording : std::string())
            << (o.csv.empty() ? "" : ", CSV: " + o.csv) << (o.video.empty() ? "" : ", video: " + o.video)
            << (o.subjects.empty() ? "" : ", " + std::to_string(subject_ids) + " subject ids: " + o.subjects) << "\n";
  return frame > 0 ? 0 : 1;
}

// ---- demo: synthetic sequence, calibration, figures --------------------------------

cv::Mat colour_disparity(const cv::Mat& d16, int num_disp) {
  cv::Mat v, c;
  d16.convertTo(v, CV_8U, 255.0 / (num_disp * 16.0));
  cv::applyColorMap(v, c, cv::COLORMAP_TURBO);
  c.setTo(cv::Scalar(0, 0, 0), d16 < 0);
  return c;
}

// Side-by-side orthographic views (front: x-z, side: y-z, in the body's frame) of the
// ground-truth and the reconstructed skeleton.
cv::Mat skeleton_figure(const SkeletonFrame<double>& gt, const SkeletonFrame<double>& est, double view_yaw) {
  const int W = 760, H = 480;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  Eigen::Vector3d c;
  centroid(gt, c);
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(-view_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int v = 0; v < 2; ++v) {
    const int ox = v * W / 2 + W / 4, oy = H - 40;
    const double s = 220;  // px per metre
    auto P = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector3d q = Rz * (p - Eigen::Vector3d(c.x(), c.y(), 0));
      return cv::Point2f(static_cast<float>(ox + s * (v == 0 ? q.y() : q.x())), static_cast<float>(oy - s * q.z()));
    };
    cv::line(img, {v * W / 2 + 20, oy}, {v * W / 2 + W / 2 - 20, oy}, cv::Scalar(180, 180, 180), 1);
    cv::putText(img, v == 0 ? "view along the camera axis" : "side view", {v * W / 2 + 20, 24}, cv::FONT_HERSHEY_SIMPLEX,
                0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    for (const auto* f : {&gt, &est}) {
      const cv::Scalar col = f == &gt ? cv::Scalar(160, 160, 160) : cv::Scalar(200, 90, 0);
      const int th = f == &gt ? 5 : 2;
      for (const Limb& l : kLimbs)
        if (f->is_valid(l.a) && f->is_valid(l.b)) cv::line(img, P(f->position(l.a)), P(f->position(l.b)), col, th, cv::LINE_AA);
      for (int j = 0; j < kJointCount; ++j)
        if (f->valid.test(static_cast<std::size_t>(j))) cv::circle(img, P(f->positions.col(j)), th + 1, col, -1, cv::LINE_AA);
    }
  }
  cv::putText(img, "grey: ground truth (joint centres)   blue: stereo reconstruction", {20, H - 12},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return img;
}

int demo(const std::string& out_dir, int frames, const std::string& aloe) {
  fs::create_directories(out_dir);
  cv::setNumThreads(1);
  // The pose: CMU 02_01 (walk) when the clips are here, else the constructed one.
  std::vector<SkeletonFrame<double>> poses;
  std::string source = "act's synthetic walker";
  SkeletonSequence<double> seq;
  if (const fs::path dir = act::apps::mocap_dir(); !dir.empty() && fs::exists(dir / "02_01.amc")) {
    seq = mocap::load_clip(dir / "02_01.amc");
    source = "CMU 02_01 (walk)";
  } else {
    seq = mocap::synthetic_clip(mocap::SyntheticMotion::walker);
  }
  for (int i = 0; i < frames; ++i) poses.push_back(seq.frames[std::min(seq.size() - 1, seq.size() / 3 + 5 * std::size_t(i))]);
  // A calibrated rig like the paper's; the renderer draws its rectified views.
  StereoCalibration calib;
  calib.K1 = calib.K2 = cv::Matx33d(460, 0, 375.5, 0, 460, 239.5, 0, 0, 1);
  calib.T = cv::Vec3d(-0.25, 0, 0);
  save_stereo_calibration(out_dir + "/calibration.yml", calib);
  const StereoCamera cam = StereoCamera::from_calibration(calib);
  StereoRendererParams rp;
  rp.fx = cam.fx(), rp.fy = cam.fy(), rp.cx = cam.cx(), rp.cy = cam.cy(), rp.baseline_m = cam.baseline();
  StereoRenderer ren(rp);
  Eigen::Vector3d hip0 = poses[0].position(Joint::hip);
  // The drone 5 m in front of the subject, 30 degrees off its facing direction, at 1.6 m.
  const Eigen::Vector3d lat = poses[0].position(Joint::left_shoulder) - poses[0].position(Joint::right_shoulder);
  const double facing = std::atan2(-lat.x(), lat.y()), D = 5.0;  // forward = left x up
  const Eigen::Vector3d drone = Eigen::Vector3d(hip0.x(), hip0.y(), 1.6) + D * frames::direction_from_yaw_pitch(facing + 0.5, 0.0);
  const double yaw = facing + 0.5 + frames::pi<double>();
  const auto T_WB = level_pose(drone, yaw);
  const auto T_BC = forward_camera_mount(-0.12);
  FixedKeypointDetector det;
  SkeletonPipelineParams pp;
  pp.full_frame = true;
  SkeletonPipeline pipe(cam, det, pp, T_BC);
  RenderedStereoPair pr;
  SkeletonResult res;
  double err = 0;
  // The same sequence as a stereo recording (as act_onboard --record writes it), with
  // synthetic capture times at 25 fps and the drone's pose at each, and the poses by frame
  // for the image-sequence path (act_perceive --poses): both must give the same skeletons.
  StereoRecorderParams rec_params;
  rec_params.overwrite = true;
  rec_params.queue_pairs = frames;
  StereoRecorder recorder(fs::path(out_dir) / "recording", rec_params);
  recorder.copy_calibration(out_dir + "/calibration.yml");
  const Eigen::Quaterniond q_WB(T_WB.rotation);
  std::ofstream frame_poses(out_dir + "/drone_poses.csv");
  frame_poses << "frame,x,y,z,qw,qx,qy,qz\n";
  for (int i = 0; i < frames; ++i) {
    ren.render(poses[static_cast<std::size_t>(i)], cam.rectified_to_world(T_WB, T_BC), pr);
    StereoFrame sf;
    sf.left = pr.left, sf.right = pr.right;
    sf.left_capture_s = sf.right_capture_s = 1000.0 + 0.04 * i;
    sf.left_seq = sf.right_seq = sf.pair_seq = static_cast<std::uint64_t>(i);
    if (recorder.record(sf) != RecordStatus::ok) throw ParseError(recorder.directory().string(), 0, "recording failed");
    recorder.record_pose(sf.left_capture_s, T_WB.translation, q_WB);
    char row[256], *p = row, *e = row + sizeof row - 1;
    p = recording::write_number(p, e, static_cast<std::uint64_t>(i));
    for (const double v : {T_WB.translation.x(), T_WB.translation.y(), T_WB.translation.z(), q_WB.w(), q_WB.x(), q_WB.y(), q_WB.z()}) {
      *p++ = ',';
      p = recording::write_number(p, e, v);
    }
    frame_poses << std::string(row, p) << "\n";
    char name[64];
    std::snprintf(name, sizeof name, "/left_%03d.png", i);
    cv::imwrite(out_dir + name, pr.left);
    std::snprintf(name, sizeof name, "/right_%03d.png", i);
    cv::imwrite(out_dir + name, pr.right);
    Person2D gt;
    gt.pixel = pr.keypoints;
    gt.valid = pr.in_view;
    gt.confidence.fill(1.f);
    det.set(gt);
    pipe.process(pr.left, pr.right, T_WB, res);
    err = mean_joint_distance(res.world, poses[static_cast<std::size_t>(i)]);
  }
  recorder.close();
  if (!recorder.error().empty()) throw ParseError(recorder.directory().string(), 0, recorder.error());
  // Figures of the last frame.
  cv::Mat pair;
  cv::hconcat(pr.left, pr.right, pair);
  cv::resize(pair, pair, {}, 0.5, 0.5, cv::INTER_AREA);  // (figure size)
  cv::imwrite(out_dir + "/stereo_pair.png", pair);
  cv::Mat disp = colour_disparity(pipe.disparity(), pp.sgbm.num_disparities), ann = pr.left.clone();
  draw(ann, res);
  cv::Mat top;
  cv::hconcat(ann, disp, top);
  cv::resize(top, top, {}, 0.75, 0.75, cv::INTER_AREA);
  cv::imwrite(out_dir + "/disparity.png", top);
  cv::imwrite(out_dir + "/skeleton.png", skeleton_figure(poses.back(), res.world, yaw));
  std::cout << "act_perceive demo: " << source << ", " << frames << " frames at " << D << " m; last frame "
            << res.world.valid.count() << "/13 joints, mean joint distance to ground truth " << err << " m; wrote "
            << out_dir << "/{left,right}_NNN.png, calibration.yml, drone_poses.csv, recording/, stereo_pair.png, disparity.png, skeleton.png\n";
  if (!aloe.empty()) {
    const cv::Mat L0 = cv::imread(aloe + "/aloeL.jpg", cv::IMREAD_GRAYSCALE), R0 = cv::imread(aloe + "/aloeR.jpg", cv::IMREAD_GRAYSCALE),
                  G0 = cv::imread(aloe + "/aloeGT.png", cv::IMREAD_UNCHANGED);
    if (L0.empty() || R0.empty() || G0.empty()) throw ParseError(aloe, 0, "no aloeL.jpg / aloeR.jpg / aloeGT.png");
    const double s = 752.0 / L0.cols;
    const cv::Size sz(752, static_cast<int>(std::lround(L0.rows * s)));
    cv::Mat L, R, G, d16, g16;
    cv::resize(L0, L, sz, 0, 0, cv::INTER_AREA);
    cv::resize(R0, R, sz, 0, 0, cv::INTER_AREA);
    cv::resize(G0, G, sz, 0, 0, cv::INTER_NEAREST);
    KeypointDepthEstimator est;
    est.compute_full(L, R, d16);
    G.convertTo(g16, CV_16S, 16.0 * s);
    g16.setTo(-16, G == 0);
    cv::Mat a, b, row;
    cv::cvtColor(L, a, cv::COLOR_GRAY2BGR);
    cv::hconcat(std::vector<cv::Mat>{a, colour_disparity(d16, 128), colour_disparity(g16, 128)}, row);
    cv::resize(row, row, {}, 0.6, 0.6, cv::INTER_AREA);
    cv::imwrite(out_dir + "/aloe.png", row);
    std::cout << "wrote " << out_dir << "/aloe.png (left, SGBM_3WAY, ground truth)\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"act_perceive: 3D skeletons from a stereo pair (SGBM depth at OpenPose keypoints)"};
  RunOptions o;
  o.layout = "coco";
  // A video file, or a printf pattern of image files whose directory exists.
  const CLI::Validator input_sequence(
      [](std::string& s) -> std::string {
        std::error_code ec;
        if (s.find('%') != std::string::npos) {
          const fs::path dir = fs::path(s).parent_path();
          return fs::is_directory(dir.empty() ? fs::path(".") : dir, ec) ? std::string() : "directory of '" + s + "' does not exist";
        }
        return fs::is_regular_file(s, ec) ? std::string() : "'" + s + "' is not a file (nor a printf pattern such as left_%04d.png)";
      },
      "VIDEO|PATTERN", "INPUT_SEQUENCE");
  auto* left_opt = app.add_option("--left", o.left, "left video or image sequence (printf pattern, e.g. left_%04d.png)")->check(input_sequence);
  auto* right_opt = app.add_option("--right", o.right, "right video or image sequence")->check(input_sequence);
  app.add_option("--recording", o.recording,
                 "a stereo recording directory (left/, right/, timestamps.csv[, poses.csv, calibration.yml]) instead of --left/--right")
      ->check(CLI::ExistingDirectory)
      ->excludes(left_opt)
      ->excludes(right_opt);
  app.add_option("--calib", o.calib, "OpenCV stereo calibration (YAML/XML/JSON: K1 D1 K2 D2 R T image_size); with --recording: default DIR/calibration.yml")->check(CLI::ExistingFile);
  app.add_option("--calib2", o.calib2, "second calibration file (extrinsics, when split as stereo_calib writes)")->check(CLI::ExistingFile);
  app.add_option("--t-scale", o.t_scale, "multiply T by this to get metres (1e-3 for mm)")->check(act::apps::finite_range(1e-6, 1e3));
  app.add_option("--model", o.model, "OpenPose network: .onnx, or .caffemodel with --config")->check(CLI::ExistingFile);
  app.add_option("--config", o.config, "Caffe .prototxt of the model")->check(CLI::ExistingFile);
  app.add_option("--layout", o.layout, "model output layout")->check(act::apps::one_of({"coco", "mpi"}));
  app.add_option("--poses", o.poses, "drone poses CSV: frame,x,y,z,qw,qx,qy,qz (W, body FLU); with --recording: by pair number, instead of its poses.csv")->check(CLI::ExistingFile);
  auto* pitch_opt = app.add_option("--mount-pitch-deg", o.mount_pitch_deg, "camera pitch on the body (up positive), when the calibration has no R_BC/t_BC")
                        ->check(act::apps::finite_range(-90, 90, "deg"));
  app.add_option("--csv", o.csv, "output: one row per frame and joint")->check(act::apps::output_file());
  app.add_option("--subjects", o.subjects, "output: every detected person through the identity tracker, one row per frame and subject")
      ->check(act::apps::output_file());
  app.add_option("--video", o.video, "output: annotated rectified left view (MJPG .avi)")->check(act::apps::output_file());
  app.add_flag("--full-frame", o.full_frame, "full-frame SGBM instead of the keypoint fast path");
  auto* demo_cmd = app.add_subcommand("demo", "render a synthetic stereo sequence and write the docs figures");
  std::string out_dir = "perception_demo", aloe;
  int frames = 3;
  demo_cmd->add_option("--out", out_dir, "output directory")->check(act::apps::output_dir());
  demo_cmd->add_option("--frames", frames, "frames to render")->check(act::apps::integer_range(1, 500));
  demo_cmd->add_option("--aloe", aloe, "directory of the Middlebury Aloe pair: also write aloe.png")->check(CLI::ExistingDirectory);
  ACT_APP_PARSE(app, argc, argv);
  try {
    if (*demo_cmd) return demo(out_dir, frames, aloe);
    o.pitch_given = pitch_opt->count() > 0;
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "act_perceive: " << e.what() << "\n";
    return 1;
  }
}
