// act/perception/stereo_recorder.hpp: writes what a stereo source gave, so that a flight
// replays offline bit for bit (issue 12 item 1): both images losslessly (PNG), their
// timestamps, and the vehicle pose log, in the layout of stereo_recording.hpp.
//
// The perception thread calls record(frame) right after latest_pair(): it copies the pair
// into one of `queue_pairs` preallocated slots and returns (noexcept; after the first
// `queue_pairs` pairs of a size it allocates nothing); a writer thread encodes and writes.
// A full queue (the disk slower than the cameras) drops the new pair and counts it: the
// recording then has a gap in pair_seq, never a stalled perception thread. record_pose() is
// the hook the onboard app's link thread calls with each vehicle pose (any thread; a
// fixed-capacity ring, dropped and counted when full). A write that fails (disk full) stops
// the recording; error() says which file and why, record() returns writer_failed.
//
// Allocation: record() and record_pose() allocate nothing after the first queue_pairs pairs
// of a size. The writer thread builds no std::string per pair either: every file name is
// made at construction (the CSVs) or formatted into a buffer reserved then (the images), and
// the error message of a failure is built inside fail()'s own try (a failure that cannot
// allocate its message still stops the recording: stats().failed, error() empty). What
// cv::imwrite allocates to encode a PNG is OpenCV's.
#pragma once

#include <act/core/error.hpp>
#include <act/perception/stereo_recording.hpp>
#include <act/perception/stereo_source.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace act::perception {

struct StereoRecorderParams {
  /// Pairs waiting for the writer, each a copy of both images (8 = 0.32 s at 25 fps; 5.8 MB at 752x480 grey).
  int queue_pairs = 8;
  /// PNG zlib level 0..9: every level is lossless; 1 is the fastest that still compresses.
  int png_compression = 1;
  /// Pose rows waiting for the writer (4096 = 41 s of 100 Hz poses).
  int pose_queue = 4096;
  /// Write into a directory that already holds a recording (its files are replaced).
  bool overwrite = false;

  void validate() const {
    if (queue_pairs < 1 || queue_pairs > 1024) throw InvalidParameter("StereoRecorderParams.queue_pairs", "in 1..1024");
    if (png_compression < 0 || png_compression > 9) throw InvalidParameter("StereoRecorderParams.png_compression", "in 0..9");
    if (pose_queue < 1 || pose_queue > 1'000'000) throw InvalidParameter("StereoRecorderParams.pose_queue", "in 1..1000000");
  }
};

enum class RecordStatus {
  ok,                 ///< queued for writing
  queue_full,         ///< the writer is behind: this pair (or pose) was dropped, counted
  unsupported_image,  ///< empty, or not 8/16-bit with 1, 3 or 4 channels (PNG): dropped, counted
  writer_failed,      ///< an earlier write failed (error()): nothing more is recorded
  closed,             ///< close() was called
};

constexpr std::string_view to_string(RecordStatus s) noexcept {
  switch (s) {
    case RecordStatus::ok: return "ok";
    case RecordStatus::queue_full: return "queue_full";
    case RecordStatus::unsupported_image: return "unsupported_image";
    case RecordStatus::writer_failed: return "writer_failed";
    case RecordStatus::closed: return "closed";
  }
  return "unknown";
}

struct RecorderStats {
  std::uint64_t pairs_written = 0;
  std::uint64_t pairs_dropped = 0;      ///< queue full
  std::uint64_t pairs_unsupported = 0;
  std::uint64_t poses_written = 0;
  std::uint64_t poses_dropped = 0;      ///< pose ring full
  bool failed = false;
};

class StereoRecorder {
 public:
  /// Creates DIR (and DIR/left, DIR/right), the CSV headers, and starts the writer thread.
  /// A DIR holding a recording already is refused unless params.overwrite (act::ParseError).
  explicit StereoRecorder(std::filesystem::path dir, StereoRecorderParams p = {}) : dir_(std::move(dir)), p_(p) {
    p_.validate();
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(dir_ / recording::kTimestamps, ec) && !p_.overwrite)
      throw ParseError(dir_.string(), 0, "holds a recording already (timestamps.csv); choose another directory or overwrite");
    for (const char* sub : {recording::kLeftDir, recording::kRightDir}) {
      fs::create_directories(dir_ / sub, ec);
      if (ec || !fs::is_directory(dir_ / sub)) throw ParseError((dir_ / sub).string(), 0, "cannot create the directory: " + ec.message());
    }
    ts_ = open_csv(dir_ / recording::kTimestamps, recording::kTimestampsHeader);
    try {
      poses_ = open_csv(dir_ / recording::kPoses, recording::kPosesHeader);
      slots_.resize(static_cast<std::size_t>(p_.queue_pairs));
      pose_ring_.resize(static_cast<std::size_t>(p_.pose_queue));
      png_params_ = {cv::IMWRITE_PNG_COMPRESSION, p_.png_compression};
      ts_file_ = (dir_ / recording::kTimestamps).string();
      poses_file_ = (dir_ / recording::kPoses).string();
      for (int k = 0; k < 2; ++k) {
        image_prefix_[k] = (dir_ / (k == 0 ? recording::kLeftDir : recording::kRightDir)).string();
        image_prefix_[k] += static_cast<char>(std::filesystem::path::preferred_separator);
      }
      image_file_.reserve(std::max(image_prefix_[0].size(), image_prefix_[1].size()) + 32);
      writer_ = std::thread([this] { write_loop(); });
    } catch (...) {
      for (std::FILE* f : {ts_, poses_})
        if (f) std::fclose(f);
      throw;
    }
  }

  ~StereoRecorder() { close(); }
  StereoRecorder(const StereoRecorder&) = delete;
  StereoRecorder& operator=(const StereoRecorder&) = delete;

  const std::filesystem::path& directory() const noexcept { return dir_; }
  const StereoRecorderParams& params() const noexcept { return p_; }

  /// Copies the rig's calibration file into DIR/calibration.yml (set-up; throws on failure).
  void copy_calibration(const std::filesystem::path& file) {
    std::error_code ec;
    std::filesystem::copy_file(file, dir_ / recording::kCalibration, std::filesystem::copy_options::overwrite_existing, ec);
    if (ec) throw ParseError(file.string(), 0, "cannot copy the calibration into the recording: " + ec.message());
  }

  /// Queues a pair. Call from one thread (the perception thread).
  RecordStatus record(const StereoFrame& f) noexcept {
    const auto storable = [](const cv::Mat& m) {
      return !m.empty() && (m.depth() == CV_8U || m.depth() == CV_16U) && (m.channels() == 1 || m.channels() == 3 || m.channels() == 4);
    };
    std::size_t idx;
    {
      std::lock_guard<std::mutex> lk(m_);
      if (closed_) return RecordStatus::closed;
      if (failed_) return RecordStatus::writer_failed;
      if (!storable(f.left) || !storable(f.right)) {
        ++stats_.pairs_unsupported;
        return RecordStatus::unsupported_image;
      }
      if (committed_ == slots_.size()) {
        ++stats_.pairs_dropped;
        return RecordStatus::queue_full;
      }
      idx = (head_ + committed_) % slots_.size();
    }
    Slot& s = slots_[idx];  // the writer never touches it until committed
    try {
      f.left.copyTo(s.left);
      f.right.copyTo(s.right);
    } catch (...) {  // out of memory
      std::lock_guard<std::mutex> lk(m_);
      ++stats_.pairs_dropped;
      return RecordStatus::queue_full;
    }
    s.row.pair_seq = f.pair_seq, s.row.left_seq = f.left_seq, s.row.right_seq = f.right_seq;
    s.row.left_capture_s = f.left_capture_s, s.row.right_capture_s = f.right_capture_s;
    s.row.left_device_s = f.left_device_s, s.row.right_device_s = f.right_device_s;
    {
      std::lock_guard<std::mutex> lk(m_);
      ++committed_;
    }
    cv_.notify_one();
    return RecordStatus::ok;
  }

  /// Queues one vehicle pose (any thread): time on the steady clock, position in W, q_WB.
  RecordStatus record_pose(double time_s, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WB) noexcept {
    {
      std::lock_guard<std::mutex> lk(m_);
      if (closed_) return RecordStatus::closed;
      if (failed_) return RecordStatus::writer_failed;
      if (pose_count_ == pose_ring_.size()) {
        ++stats_.poses_dropped;
        return RecordStatus::queue_full;
      }
      PoseSample& s = pose_ring_[(pose_head_ + pose_count_) % pose_ring_.size()];
      s.time_s = time_s, s.p_W = p_W, s.q_WB = q_WB;
      ++pose_count_;
    }
    cv_.notify_one();
    return RecordStatus::ok;
  }

  RecorderStats stats() const noexcept {
    std::lock_guard<std::mutex> lk(m_);
    RecorderStats s = stats_;
    s.failed = failed_;
    return s;
  }
  /// The first write failure ("file: why"), empty if none. Stable once close() returned.
  std::string error() const {
    std::lock_guard<std::mutex> lk(m_);
    return error_;
  }

  /// Writes everything queued, closes the files and joins the writer. Idempotent.
  void close() noexcept {
    {
      std::lock_guard<std::mutex> lk(m_);
      if (closed_) return;
      closed_ = true;
    }
    cv_.notify_all();
    if (writer_.joinable()) writer_.join();
    for (std::FILE** f : {&ts_, &poses_})
      if (*f) {
        if (std::fclose(*f) != 0) fail(f == &ts_ ? ts_file_.c_str() : poses_file_.c_str(), "cannot close (the last write failed)");
        *f = nullptr;
      }
  }

 private:
  struct Slot {
    cv::Mat left, right;
    RecordedPair row;
  };

  static std::FILE* open_csv(const std::filesystem::path& file, std::string_view header) {
    std::FILE* f = std::fopen(file.c_str(), "wb");
    if (!f) throw ParseError(file.string(), 0, "cannot write");
    if (std::fwrite(header.data(), 1, header.size(), f) != header.size() || std::fputc('\n', f) == EOF || std::fflush(f) != 0) {
      std::fclose(f);
      throw ParseError(file.string(), 0, "cannot write");
    }
    return f;
  }

  /// The first failure stops the recording; error() becomes "file: why". Builds the message
  /// here, inside the try: a message that cannot be allocated still fails the recording.
  void fail(const char* file, const char* why) noexcept {
    try {
      std::lock_guard<std::mutex> lk(m_);
      if (failed_) return;
      failed_ = true;
      try {
        error_.assign(file).append(": ").append(why);
      } catch (...) {
        error_ = {};  // out of memory: stats().failed says it, error() cannot (see the class comment)
      }
    } catch (...) {  // std::mutex::lock: std::system_error
    }
  }

  void write_loop() noexcept {
    char line[512];
    for (;;) {
      std::size_t idx = 0;
      bool have_pair = false;
      std::size_t poses = 0;
      PoseSample pose_batch[64];
      {
        std::unique_lock<std::mutex> lk(m_);
        cv_.wait(lk, [&] { return committed_ > 0 || pose_count_ > 0 || closed_; });
        while (pose_count_ > 0 && poses < 64) {
          pose_batch[poses++] = pose_ring_[pose_head_];
          pose_head_ = (pose_head_ + 1) % pose_ring_.size();
          --pose_count_;
        }
        if (committed_ > 0) {
          idx = head_;
          have_pair = true;
        } else if (poses == 0 && closed_) {
          return;
        }
      }
      const bool ok = !stats().failed;
      for (std::size_t i = 0; i < poses && ok; ++i) {
        const std::size_t n = recording::format_pose_row(line, sizeof line, pose_batch[i]);
        if (std::fwrite(line, 1, n, poses_) != n) fail(poses_file_.c_str(), "write failed");
      }
      if (poses > 0 && ok) {
        if (std::fflush(poses_) != 0) fail(poses_file_.c_str(), "write failed");
        std::lock_guard<std::mutex> lk(m_);
        stats_.poses_written += poses;
      }
      if (!have_pair) continue;
      Slot& s = slots_[idx];
      if (!stats().failed) write_pair(s, line, sizeof line);
      std::lock_guard<std::mutex> lk(m_);
      head_ = (head_ + 1) % slots_.size();
      --committed_;
    }
  }

  void write_pair(Slot& s, char* line, std::size_t size) noexcept {
    s.row.index = next_index_;
    char name[32];
    std::snprintf(name, sizeof name, recording::kImagePattern, static_cast<unsigned long long>(next_index_));
    for (int k = 0; k < 2; ++k) {
      image_file_.assign(image_prefix_[k]).append(name);  // within the capacity reserved at construction
      bool written = false;
      try {
        written = cv::imwrite(image_file_, k == 0 ? s.left : s.right, png_params_);
      } catch (const std::exception& e) {  // an encoder error, out of memory
        fail(image_file_.c_str(), e.what());
        return;
      } catch (...) {
        fail(image_file_.c_str(), "cannot write the image");
        return;
      }
      if (!written) {
        fail(image_file_.c_str(), "cannot write the image (disk full? permissions? directory removed?)");
        return;
      }
    }
    const std::size_t n = recording::format_timestamps_row(line, size, s.row);
    if (std::fwrite(line, 1, n, ts_) != n || std::fflush(ts_) != 0) {
      fail(ts_file_.c_str(), "write failed");
      return;
    }
    ++next_index_;
    std::lock_guard<std::mutex> lk(m_);
    ++stats_.pairs_written;
  }

  std::filesystem::path dir_;
  StereoRecorderParams p_;
  std::FILE* ts_ = nullptr;
  std::FILE* poses_ = nullptr;
  std::vector<int> png_params_;
  std::vector<Slot> slots_;
  std::size_t head_ = 0, committed_ = 0;
  std::vector<PoseSample> pose_ring_;
  std::size_t pose_head_ = 0, pose_count_ = 0;
  std::uint64_t next_index_ = 0;
  mutable std::mutex m_;
  std::condition_variable cv_;
  bool closed_ = false, failed_ = false;
  std::string error_;
  std::string ts_file_, poses_file_;  ///< made at construction: the writer builds no strings
  std::string image_prefix_[2];                  ///< DIR/left/, DIR/right/
  std::string image_file_;                       ///< the image being written (capacity reserved at construction)
  RecorderStats stats_;
  std::thread writer_;
};

}  // namespace act::perception
