// act_onboard's cameras (--cameras sim | live | recording:DIR): the stereo source, the perception
// thread, the one-slot skeleton mailbox to the camera loop, the recording and the latency log
// (docs/onboard.md "Cameras on the drone").
//
//   source (capture threads | the simulated camera's render thread | replay)
//     -> latest_pair (latest wins: what the perception thread is too slow for is overwritten)
//     -> T_WB = the pose history at the pair's capture time (no pose: the frame is dropped, by reason)
//     -> SkeletonPipeline (rectify, 2D detector, SGBM at the keypoints, Eq. 1, R -> B -> W)
//     -> SkeletonMail (one slot, latest wins) -> the camera loop: Cinematographer::update(t_capture, ...)
//
// The simulated camera renders with act::perception::SimulatedStereoRig (the same rig and
// renderer as act_sim --perception rendered) the MoCap body where the camera loop placed it,
// from the vehicle pose the pose history gives at the capture instant.
#pragma once

#include <act/onboard/pose_history.hpp>
#include <act/perception/camera_backend.hpp>
#include <act/perception/openpose_detector.hpp>
#include <act/perception/projected_keypoint_detector.hpp>
#include <act/perception/recorded_keypoints.hpp>
#include <act/perception/rendered_perception.hpp>
#include <act/perception/skeleton_pipeline.hpp>
#include <act/perception/stereo_capture.hpp>
#include <act/perception/stereo_recorder.hpp>
#include <act/perception/stereo_replay.hpp>
#include <act/perception/stereo_source.hpp>
#include <act/sim/clip_placement.hpp>
#include <act/sim/clip_replay.hpp>

#include <act_apps/skeleton_csv.hpp>

#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace act_onboard {

namespace pc = act::perception;
namespace ob = act::onboard;

/// Lower this thread's priority (nice 10): the control loop and the autopilot link come first.
inline void lower_priority() noexcept {
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  setpriority(PRIO_PROCESS, tid, 10);
}

/// Where the camera loop placed the clip (written once, when filming starts).
struct SubjectShared {
  std::mutex m;
  bool placed = false;
  act::sim::ClipPlacement place;
  double filming_started = -1;
};

/// perception thread -> camera loop: the latest skeleton with its capture time (latest wins).
struct SkeletonMail {
  std::mutex m;
  bool fresh = false;
  std::uint64_t seq = 0;        ///< the pair's number
  double t_capture = 0;         ///< steady clock, s
  double t_published = 0;
  act::SkeletonFrame<double> skeleton;
  long overwritten = 0;         ///< skeletons replaced before the camera loop took them
};

/// The simulated stereo camera: a render thread at `rate_hz` renders the pair (SimulatedStereoRig)
/// of the placed MoCap body from the pose history's pose at the capture instant, into a
/// latest-wins slot; latest_pair hands it over like a live camera.
class SimCameraSource final : public pc::StereoSource {
 public:
  SimCameraSource(const pc::RenderedPerceptionParams& p, const act::sim::ClipReplay& clip, SubjectShared& subject,
                  const ob::PoseHistory& history, double rate_hz)
      : rig_(p), clip_(clip), subject_(subject), history_(history), period_(1.0 / rate_hz) {
    thread_ = std::thread([this] { loop(); });
  }
  ~SimCameraSource() override { close(); }

  const pc::SimulatedStereoRig& rig() const noexcept { return rig_; }
  /// The truth of the last pair latest_pair returned (for the stand-in detector).
  const pc::RenderedStereoPair& last_truth() const noexcept { return truth_out_; }

  pc::PairResult latest_pair(pc::StereoFrame& out, double timeout_s) noexcept override {
    pc::PairResult r;
    r.left = r.right = pc::CameraState::streaming;
    std::unique_lock<std::mutex> lk(m_);
    const bool got = cv_.wait_for(lk, std::chrono::duration<double>(std::max(0.0, timeout_s)), [&] { return fresh_ || closed_; });
    if (closed_) {
      r.status = pc::PairStatus::closed;
      return r;
    }
    if (!got) {
      r.status = pc::PairStatus::timeout;
      return r;
    }
    cv::swap(out.left, slot_.left);
    cv::swap(out.right, slot_.right);
    truth_out_.keypoints = slot_.keypoints;
    truth_out_.in_view = slot_.in_view;
    truth_out_.visible = slot_.visible;
    truth_out_.joint_depth = slot_.joint_depth;
    truth_out_.region = slot_.region;
    out.left_capture_s = out.right_capture_s = slot_t_;
    out.left_seq = out.right_seq = out.pair_seq = slot_seq_;
    fresh_ = false;
    ++stats_.delivered;
    r.status = pc::PairStatus::ok;
    return r;
  }
  pc::StereoSourceStats stats() const noexcept override {
    std::lock_guard<std::mutex> lk(m_);
    return stats_;
  }
  void close() noexcept override {
    {
      std::lock_guard<std::mutex> lk(m_);
      if (closed_) return;
      closed_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  /// Frames not rendered for want of a pose at the capture instant, by PoseQueryStatus.
  std::map<std::string, long> no_pose() const {
    std::lock_guard<std::mutex> lk(m_);
    return no_pose_;
  }
  double render_s_total() const {
    std::lock_guard<std::mutex> lk(m_);
    return render_total_;
  }

 private:
  void loop() noexcept {
    lower_priority();
    double next = pc::steady_now_s();
    act::SkeletonFrame<double> raw, body;
    std::uint64_t seq = 0;
    for (;;) {
      next += period_;
      std::this_thread::sleep_until(std::chrono::steady_clock::time_point(
          std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(next))));
      {
        std::lock_guard<std::mutex> lk(m_);
        if (closed_) return;
      }
      const double t = pc::steady_now_s();
      if (t > next + period_) next = t;  // behind (rendering is slower than the rate): skip, never catch up
      act::sim::ClipPlacement place;
      double fs0;
      {
        std::lock_guard<std::mutex> lk(subject_.m);
        if (!subject_.placed) continue;  // nobody in front of the camera before filming starts
        place = subject_.place;
        fs0 = subject_.filming_started;
      }
      const ob::PoseQuery q = history_.query(t);
      if (!q.valid()) {
        std::lock_guard<std::mutex> lk(m_);
        ++no_pose_[std::string(ob::to_string(q.status))];
        continue;
      }
      clip_.pose_at(std::max(0.0, t - fs0), raw);
      place.apply(raw, body);
      const double r0 = pc::steady_now_s();
      if (!rig_.render(body, pc::drone_pose<double>(q.position, q.attitude), work_)) continue;
      const double r1 = pc::steady_now_s();
      {
        std::lock_guard<std::mutex> lk(m_);
        render_total_ += r1 - r0;
        if (fresh_) ++stats_.overwritten;
        std::swap(slot_, work_);
        slot_t_ = t;
        slot_seq_ = seq++;
        fresh_ = true;
        ++stats_.pairs;
        ++stats_.left.frames;
        ++stats_.right.frames;
      }
      cv_.notify_one();
    }
  }

  pc::SimulatedStereoRig rig_;
  const act::sim::ClipReplay& clip_;
  SubjectShared& subject_;
  const ob::PoseHistory& history_;
  double period_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  bool closed_ = false, fresh_ = false;
  pc::RenderedStereoPair work_, slot_, truth_out_;
  double slot_t_ = 0;
  std::uint64_t slot_seq_ = 0;
  pc::StereoSourceStats stats_;
  std::map<std::string, long> no_pose_;
  double render_total_ = 0;
  std::thread thread_;
};

struct CamerasOptions {
  std::string cameras;              ///< "", "sim", "sbs:SPEC", "recording:DIR", "live" (left/right given)
  std::string left, right;          ///< --left-camera / --right-camera
  std::string calib;
  double mount_pitch_deg = -15;
  bool pitch_given = false;
  std::string model, config, layout = "coco";
  std::string record_dir;
  double camera_rate = 25;
  int render_supersample = 1;       ///< the simulated camera's rays per pixel side (act_sim's offline default: 2)
  int width = 0, height = 0;
  double fps = 0;
  std::string fourcc;
  std::uint64_t seed = 1;
};

/// One processed (or dropped) pair of the perception thread: the latency log.
struct PerceptionRow {
  std::uint64_t seq = 0;
  double capture = 0, got = 0, rectify = 0, detect = 0, depth = 0, done = 0;
  std::string_view status;  ///< FrameStatus, or why the frame was dropped before the pipeline
  int joints = 0;
};

class PerceptionThread {
 public:
  PerceptionThread(const CamerasOptions& o, const act::sim::ClipReplay& clip, SubjectShared& subject,
                   const ob::PoseHistory& history, SkeletonMail& mail, const std::string& log_dir)
      : o_(o), subject_(subject), history_(history), mail_(mail), log_dir_(log_dir) {
    cv::setNumThreads(1);  // SGBM and remap on this thread only: the two cores belong to the control loop too
    pc::StereoCalibration calib;
    bool have_calib = false;
    recording_source_ = o.cameras.rfind("recording:", 0) == 0;
    if (o.cameras == "sim") {
      pc::RenderedPerceptionParams rp;
      rp.seed = static_cast<std::uint32_t>(o.seed);
      rp.detector.seed = static_cast<std::uint32_t>(o.seed);
      rp.supersample = o.render_supersample;
      pp_ = rp.pipeline_params();
      auto sim = std::make_unique<SimCameraSource>(rp, clip, subject, history, o.camera_rate);
      sim_ = sim.get();
      camera_ = sim_->rig().camera();
      T_BC_ = sim_->rig().camera_mount();
      calib = sim_->rig().calibration();
      have_calib = true;
      stand_in_ = std::make_unique<pc::ProjectedKeypointDetector>(rp.detector);
      source_ = std::move(sim);
      source_name_ = "sim";
    } else {
      std::string calib_file = o.calib;
      if (recording_source_) {
        const std::filesystem::path dir = o.cameras.substr(10);
        if (calib_file.empty()) calib_file = (dir / pc::recording::kCalibration).string();
        pc::ReplayParams rp;
        rp.pacing = pc::ReplayPacing::recorded_rate;
        source_ = std::make_unique<pc::RecordingSource>(dir, rp);
        if (o.model.empty()) {
          const auto kp = dir / pc::recording::kKeypoints;
          if (!std::filesystem::is_regular_file(kp))
            throw std::invalid_argument("--cameras " + o.cameras + ": no --model and no " + kp.string() +
                                        " (the stand-in detector's keypoints of a simulated-camera recording)");
          recorded_ = std::make_unique<pc::RecordedKeypointDetector>(kp.string());
        }
        read_pipeline_yml(dir / "pipeline.yml");
        source_name_ = "recording";
      }
      if (calib_file.empty()) throw std::invalid_argument("--calib: live cameras need the rig's calibration file");
      if (!std::filesystem::is_regular_file(calib_file))
        throw std::invalid_argument("--calib: " + calib_file + " is not a file");
      calib = pc::load_stereo_calibration(calib_file);  // act::ParseError naming file and line
      calib_file_ = calib_file;
      have_calib = true;
      camera_ = pc::StereoCamera::for_calibration(calib);
      T_BC_ = pc::forward_camera_mount<double>(o.mount_pitch_deg * act::frames::pi<double>() / 180);
      if (calib.T_BC) {
        if (o.pitch_given)
          throw std::invalid_argument("--camera-pitch-deg: " + calib_file + " gives the camera mount (R_BC, t_BC); drop one of the two");
        T_BC_ = *calib.T_BC;
      }
      if (!recording_source_) {
        pc::VideoCaptureParams v;
        v.width = o.width;
        v.height = o.height;
        v.fps = o.fps;
        v.fourcc = o.fourcc;
        pc::StereoCaptureParams cp;
        cp.pairing.expected_size = calib.image_size;
        std::unique_ptr<pc::StereoCapture> cap;
        if (o.cameras.rfind("sbs:", 0) == 0) {
          cap = pc::StereoCapture::open_side_by_side(pc::CameraSpec::parse(o.cameras.substr(4), "--cameras"), v, cp);
          source_name_ = "side_by_side";
        } else {
          cap = pc::StereoCapture::open_two(pc::CameraSpec::parse(o.left, "--left-camera"),
                                            pc::CameraSpec::parse(o.right, "--right-camera"), v, cp);
          source_name_ = "two_cameras";
        }
        camera_warnings_ = cap->warnings();  // requests a file / pipeline ignores (a refusal is an error)
        for (const std::string& w : camera_warnings_) std::fprintf(stderr, "act_onboard: warning: %s\n", w.c_str());
        source_ = std::move(cap);
        if (o.model.empty())
          throw std::invalid_argument("--model: live cameras need the OpenPose network (the stand-in detector needs the simulator's truth)");
      }
    }
    (void)have_calib;
    if (!o.model.empty()) {
      pc::OpenPoseParams op;
      op.layout = o.layout == "mpi" ? pc::OpenPoseLayout::mpi15 : pc::OpenPoseLayout::coco18;
      openpose_ = std::make_unique<pc::OpenPoseDetector>(o.model, o.config, op, camera_.image_size());
      detector_ = openpose_.get();
      detector_name_ = "openpose";
    } else if (recorded_) {
      detector_ = recorded_.get();
      detector_name_ = "recorded_keypoints";
    } else {
      detector_ = stand_in_.get();
      detector_name_ = "stand_in";
    }
    pipeline_ = std::make_unique<pc::SkeletonPipeline>(camera_, *detector_, pp_, T_BC_);
    if (!o.record_dir.empty()) {
      recorder_ = std::make_unique<pc::StereoRecorder>(o.record_dir);
      if (!calib_file_.empty()) recorder_->copy_calibration(calib_file_);
      else pc::save_stereo_calibration((std::filesystem::path(o.record_dir) / pc::recording::kCalibration).string(), calib);
      cv::FileStorage f((std::filesystem::path(o.record_dir) / "pipeline.yml").string(), cv::FileStorage::WRITE);
      f << "num_disparities" << pp_.sgbm.num_disparities;
      if (detector_ != openpose_.get()) {
        keypoints_ = std::fopen((std::filesystem::path(o.record_dir) / pc::recording::kKeypoints).c_str(), "w");
        if (keypoints_ == nullptr) throw std::runtime_error("--record " + o.record_dir + ": cannot write keypoints.csv");
        std::fprintf(keypoints_, "%s\n", pc::recording::keypoints_header().c_str());
      }
    }
    if (!log_dir.empty()) {
      std::filesystem::create_directories(log_dir);
      skeletons_.open(std::filesystem::path(log_dir) / "skeletons.csv");
      act::apps::write_skeleton_csv_header(skeletons_);
    }
    rows_.reserve(1 << 16);
  }

  ~PerceptionThread() {
    stop();
    if (keypoints_) std::fclose(keypoints_);
  }

  void start() {
    thread_ = std::thread([this] {
      lower_priority();
      run();
    });
  }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    if (source_) source_->close();
    if (recorder_) recorder_->close();
  }

  /// The camera loop's record of when it used a skeleton.
  void add_use(std::uint64_t seq, double age) { uses_.emplace_back(seq, age); }  // camera-loop thread only

  /// After stop(): perception.csv and the summary block.
  nlohmann::json report(double run_s) {
    using nlohmann::json;
    std::map<std::uint64_t, double> age;
    for (const auto& u : uses_) age[u.first] = u.second;
    std::vector<double> cap, rect, det, dep, tot, ages;
    if (!log_dir_.empty()) {
      std::ofstream f(std::filesystem::path(log_dir_) / "perception.csv");
      f << "pair_seq,capture_s,capture_to_pair_s,rectify_s,detect_s,depth_s,total_s,age_at_use_s,status,joints\n";
      char buf[512];
      for (const auto& r : rows_) {
        const auto it = age.find(r.seq);
        std::snprintf(buf, sizeof buf, "%llu,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s,%.*s,%d\n", static_cast<unsigned long long>(r.seq),
                      r.capture, r.got - r.capture, r.rectify, r.detect, r.depth, r.done - r.capture,
                      it == age.end() ? "" : std::to_string(it->second).c_str(), static_cast<int>(r.status.size()),
                      r.status.data(), r.joints);
        f << buf;
      }
    }
    for (const auto& r : rows_) {
      if (r.done <= 0) continue;
      cap.push_back(r.got - r.capture);
      rect.push_back(r.rectify);
      det.push_back(r.detect);
      dep.push_back(r.depth);
      tot.push_back(r.done - r.capture);
    }
    for (const auto& u : uses_) ages.push_back(u.second);
    const auto pct = [](std::vector<double> v) {
      if (v.empty()) return json(nullptr);
      std::sort(v.begin(), v.end());
      return json{{"p50", v[v.size() / 2]}, {"p99", v[std::min(v.size() - 1, v.size() * 99 / 100)]}, {"max", v.back()}, {"n", v.size()}};
    };
    const pc::StereoSourceStats ss = source_->stats();
    json j;
    j["source"] = source_name_;
    j["camera_warnings"] = camera_warnings_;
    j["detector"] = detector_name_;
    j["pairs_taken"] = taken_;
    j["processed"] = processed_;
    j["published"] = published_;
    j["skeletons_used"] = uses_.size();
    j["skeletons_overwritten_in_mailbox"] = mail_.overwritten;
    j["processed_rate_hz"] = run_s > 0 ? processed_ / run_s : 0.0;
    j["camera_rate_hz"] = o_.camera_rate;
    j["dropped"] = drops_;
    j["source_stats"] = {{"pairs", ss.pairs}, {"delivered", ss.delivered}, {"overwritten", ss.overwritten},
                         {"size_mismatch", ss.size_mismatch}, {"unexpected_size", ss.unexpected_size}, {"unreadable", ss.unreadable}};
    if (sim_) {
      j["sim_camera_no_pose"] = sim_->no_pose();
      j["sim_render_mean_s"] = ss.pairs ? sim_->render_s_total() / double(ss.pairs) : 0.0;
    }
    j["latency_s"] = {{"capture_to_pair", pct(cap)}, {"rectify", pct(rect)}, {"detect", pct(det)},
                      {"depth", pct(dep)}, {"total", pct(tot)}, {"age_at_use", pct(ages)}};
    if (recorder_) {
      const pc::RecorderStats rs = recorder_->stats();
      j["recording"] = {{"dir", o_.record_dir}, {"pairs_recorded", recorded_pairs_}, {"pairs_dropped", rs.pairs_dropped},
                        {"error", recorder_->error()}};
    }
    return j;
  }

 private:
  void read_pipeline_yml(const std::filesystem::path& f) {
    if (!std::filesystem::is_regular_file(f)) return;
    cv::FileStorage fs(f.string(), cv::FileStorage::READ);
    const int nd = fs.isOpened() ? static_cast<int>(fs["num_disparities"]) : 0;
    if (nd <= 0 || nd % 16 != 0) throw act::ParseError(f.string(), 0, "num_disparities: expected a positive multiple of 16");
    pp_.sgbm.num_disparities = nd;
  }

  void drop(const std::string& why) { ++drops_[why]; }

  void run() {
    pc::StereoFrame frame;
    pc::SkeletonResult result;
    char line[2048];
    while (!stop_.load()) {
      {  // nobody to film before filming starts (a replay starts its clock at the first take)
        std::unique_lock<std::mutex> lk(subject_.m);
        if (!subject_.placed) {
          lk.unlock();
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
          continue;
        }
      }
      const pc::PairResult r = source_->latest_pair(frame, 0.1);
      if (r.status != pc::PairStatus::ok) {
        drop("pair_" + std::string(pc::to_string(r.status)));
        if (pc::is_terminal(r.status)) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      ++taken_;
      PerceptionRow row;
      row.got = pc::steady_now_s();
      if (recording_source_) frame.left_capture_s = frame.right_capture_s = row.got;  // the replay plays a camera
      row.seq = frame.pair_seq;
      row.capture = frame.capture_time_s();
      const ob::PoseQuery q = history_.query(row.capture);
      if (!q.valid()) {
        drop("pose_" + std::string(ob::to_string(q.status)));
        row.status = "no_pose";
        rows_.push_back(row);
        continue;
      }
      if (sim_ && detector_ == stand_in_.get()) stand_in_->set_truth(sim_->last_truth());
      if (recorded_) recorded_->set_pair(frame.pair_seq);
      const auto T_WB = pc::drone_pose<double>(q.position, q.attitude);
      pipeline_->process(frame.left, frame.right, T_WB, result);
      row.done = pc::steady_now_s();
      row.rectify = result.rectify_s;
      row.detect = result.detect_s;
      row.depth = result.depth_s;
      row.status = to_string(result.status);
      row.joints = static_cast<int>(result.world.valid.count());
      ++processed_;
      if (result.status != pc::FrameStatus::ok && result.status != pc::FrameStatus::no_person)
        drop("frame_" + std::string(to_string(result.status)));
      bool log_it = true;
      if (recorder_) {  // the recording holds exactly the frames processed (and logged in skeletons.csv)
        log_it = recorder_->record(frame) == pc::RecordStatus::ok;
        if (log_it) {
          recorder_->record_pose(row.capture, q.position, q.attitude);
          if (keypoints_) {
            const bool person = result.status == pc::FrameStatus::ok || result.status == pc::FrameStatus::no_person;
            const std::size_t n = pc::recording::keypoints_row(line, sizeof line, frame.pair_seq,
                                                                person && result.keypoints.part_count > 0 ? &result.keypoints : nullptr);
            std::fwrite(line, 1, n, keypoints_);
          }
          ++recorded_pairs_;
        } else {
          drop("record_failed");
        }
      }
      if (log_it && skeletons_.is_open()) act::apps::write_skeleton_csv(skeletons_, logged_++, result);
      {
        std::lock_guard<std::mutex> lk(mail_.m);
        if (mail_.fresh) ++mail_.overwritten;
        mail_.fresh = true;
        mail_.seq = frame.pair_seq;
        mail_.t_capture = row.capture;
        mail_.t_published = row.done;
        mail_.skeleton = result.world;
      }
      ++published_;
      rows_.push_back(row);
    }
  }

  const CamerasOptions& o_;
  SubjectShared& subject_;
  const ob::PoseHistory& history_;
  SkeletonMail& mail_;
  std::string log_dir_, calib_file_;
  std::unique_ptr<pc::StereoSource> source_;
  SimCameraSource* sim_ = nullptr;
  bool recording_source_ = false;
  std::string source_name_, detector_name_;
  std::vector<std::string> camera_warnings_;
  pc::StereoCamera camera_ = pc::StereoCamera::rectified(450, 450, 376, 240, 0.12, {752, 480});
  pc::Transform<double, pc::frame::B, pc::frame::C> T_BC_;
  pc::SkeletonPipelineParams pp_;
  std::unique_ptr<pc::ProjectedKeypointDetector> stand_in_;
  std::unique_ptr<pc::OpenPoseDetector> openpose_;
  std::unique_ptr<pc::RecordedKeypointDetector> recorded_;
  pc::KeypointDetector* detector_ = nullptr;
  std::unique_ptr<pc::SkeletonPipeline> pipeline_;
  std::unique_ptr<pc::StereoRecorder> recorder_;
  std::FILE* keypoints_ = nullptr;
  std::ofstream skeletons_;
  std::vector<PerceptionRow> rows_;
  std::vector<std::pair<std::uint64_t, double>> uses_;
  std::map<std::string, long> drops_;
  long taken_ = 0, processed_ = 0, published_ = 0, recorded_pairs_ = 0, logged_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace act_onboard
