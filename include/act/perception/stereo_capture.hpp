// act/perception/stereo_capture.hpp: live stereo capture (issue 12 item 1). One capture thread
// per camera (one for a side-by-side device, whose frames are split in two halves) reads as fast
// as the camera gives frames, stamps each one on the steady clock when the read returns, and
// hands it to the StereoPairer (stereo_pairing.hpp): pairing within a maximum skew, a single
// pair slot where the latest pair wins, every drop counted with its reason. The consumer (the
// perception thread) calls latest_pair(frame, timeout_s): noexcept, waits at most timeout_s,
// and says why no pair came: a camera stalled (no frame for stall_timeout_s, however long the
// read blocks), disconnected (the read failed; it is reopened every reconnect_interval_s), or
// ended (a video file). A slow consumer makes nothing grow: frames it did not take are counted
// as overwritten pairs.
//
// Threads: the capture threads share the pairing state (behind one mutex, held for a few Mat
// header swaps) with the consumer through a shared_ptr, so that close() can give up on a read
// that never returns (cv::VideoCapture cannot be interrupted): it waits close_timeout_s, then
// detaches the thread, which finds the stop flag when its read returns and exits.
//
// Use (act_onboard --left-camera L --right-camera R [--record DIR]: apps/act_onboard/perception_thread.hpp):
//   StereoCapture cams(StereoCapture::open_two(CameraSpec::parse(l), CameraSpec::parse(r), {}, {}));
//   StereoFrame f;                      // reused: no allocation per frame
//   for (;;) { PairResult r = cams.latest_pair(f, 0.1); if (r.status == PairStatus::ok) ...; }
#pragma once

#include <act/core/error.hpp>
#include <act/perception/camera_backend.hpp>
#include <act/perception/stereo_pairing.hpp>
#include <act/perception/stereo_source.hpp>

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace act::perception {

struct StereoCaptureParams {
  StereoPairingParams pairing;
  /// A camera with no frame for this long is reported stalled, s (12 periods at 25 fps).
  double stall_timeout_s = 0.5;
  /// After a failed read, reopen the device every this often, s; 0: never (it stays disconnected).
  double reconnect_interval_s = 1.0;
  /// close() waits this long for a capture thread blocked in a read before detaching it, s.
  double close_timeout_s = 2.0;

  void validate() const {
    pairing.validate();
    if (!(stall_timeout_s > 0 && stall_timeout_s <= 60)) throw InvalidParameter("StereoCaptureParams.stall_timeout_s", "in (0, 60] s");
    if (!(reconnect_interval_s >= 0 && reconnect_interval_s <= 60))
      throw InvalidParameter("StereoCaptureParams.reconnect_interval_s", "in [0, 60] s (0: no reconnection)");
    if (!(close_timeout_s >= 0 && close_timeout_s <= 60)) throw InvalidParameter("StereoCaptureParams.close_timeout_s", "in [0, 60] s");
  }
};

class StereoCapture final : public StereoSource {
 public:
  /// Two cameras, one thread each. The backends are opened already; cameras announcing
  /// different frame sizes are refused (act::ParseError naming both).
  StereoCapture(std::unique_ptr<CameraBackend> left, std::unique_ptr<CameraBackend> right, StereoCaptureParams p = {})
      : sh_(std::make_shared<Shared>(p)) {
    if (!left || !right) throw InvalidParameter("StereoCapture", "null camera backend");
    const cv::Size a = left->frame_size(), b = right->frame_size();
    if (a.area() > 0 && b.area() > 0 && a != b)
      throw ParseError(right->name(), 0, "gives " + text(b) + " frames but the left camera " + left->name() + " gives " + text(a) +
                                             ": a stereo pair needs equal sizes");
    for (const CameraBackend* c : {left.get(), right.get()})
      for (std::string& w : c->warnings()) warnings_.push_back(std::move(w));
    start({std::shared_ptr<CameraBackend>(std::move(left)), std::shared_ptr<CameraBackend>(std::move(right))}, false);
  }

  struct SideBySide {};
  /// One device whose frames hold the left view in the left half and the right view in the
  /// right half (USB stereo cameras). An announced odd width is refused.
  StereoCapture(SideBySide, std::unique_ptr<CameraBackend> both, StereoCaptureParams p = {})
      : sh_(std::make_shared<Shared>(p)) {
    if (!both) throw InvalidParameter("StereoCapture", "null camera backend");
    if (both->frame_size().width % 2 != 0)
      throw ParseError(both->name(), 0, "gives " + text(both->frame_size()) + " frames: a side-by-side stereo frame needs an even width");
    warnings_ = both->warnings();
    start({std::shared_ptr<CameraBackend>(std::move(both))}, true);
  }

  /// Two cv::VideoCapture cameras (indices, /dev paths, gst: pipelines or files).
  static std::unique_ptr<StereoCapture> open_two(const CameraSpec& left, const CameraSpec& right, const VideoCaptureParams& v,
                                                 const StereoCaptureParams& p) {
    p.validate();
    return std::make_unique<StereoCapture>(std::make_unique<VideoCaptureBackend>(left, v),
                                           std::make_unique<VideoCaptureBackend>(right, v), p);
  }
  /// One side-by-side cv::VideoCapture device; `v.width` is the full (double) width.
  static std::unique_ptr<StereoCapture> open_side_by_side(const CameraSpec& both, const VideoCaptureParams& v,
                                                          const StereoCaptureParams& p) {
    p.validate();
    return std::make_unique<StereoCapture>(SideBySide{}, std::make_unique<VideoCaptureBackend>(both, v), p);
  }

  ~StereoCapture() override { close(); }
  StereoCapture(const StereoCapture&) = delete;
  StereoCapture& operator=(const StereoCapture&) = delete;

  const StereoCaptureParams& params() const noexcept { return sh_->p; }
  /// What the cameras noted at open without failing (VideoCaptureParams requests ignored by
  /// files and pipelines, or refused by a device with strict off): for the user's log.
  const std::vector<std::string>& warnings() const noexcept { return warnings_; }

  PairResult latest_pair(StereoFrame& out, double timeout_s) noexcept override {
    Shared& s = *sh_;
    const auto now0 = std::chrono::steady_clock::now();
    const double wait = std::isfinite(timeout_s) ? std::clamp(timeout_s, 0.0, 1e6) : (timeout_s > 0 ? 1e6 : 0.0);
    const auto deadline = now0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(wait));
    PairResult r;
    std::unique_lock<std::mutex> lk(s.m);
    for (;;) {
      if (s.pairer.take(out)) {
        r.status = PairStatus::ok;
        break;
      }
      if (s.closed) {
        r.status = PairStatus::closed;
        break;
      }
      if (s.no_more_pairs()) {
        r.status = PairStatus::end_of_stream;
        break;
      }
      if (std::chrono::steady_clock::now() >= deadline) {
        r.status = PairStatus::timeout;
        break;
      }
      s.cv.wait_until(lk, deadline);
    }
    const double now = steady_now_s();
    r.left = s.camera_state(0, now);
    r.right = s.camera_state(1, now);
    if (r.status == PairStatus::timeout) {
      if (r.left == CameraState::disconnected || r.right == CameraState::disconnected) r.status = PairStatus::disconnected;
      else if (r.left == CameraState::stalled || r.right == CameraState::stalled) r.status = PairStatus::stalled;
    }
    r.last_drop = s.pairer.take_last_drop();
    return r;
  }

  StereoSourceStats stats() const noexcept override {
    std::lock_guard<std::mutex> lk(sh_->m);
    return sh_->pairer.stats();
  }

  /// Capture threads that did not finish within close_timeout_s and were detached.
  int detached_threads() const noexcept { return detached_; }

  void close() noexcept override {
    Shared& s = *sh_;
    {
      std::lock_guard<std::mutex> lk(s.m);
      if (s.closed) return;
      s.closed = true;
    }
    s.cv.notify_all();
    for (auto& b : backends_) b->interrupt();
    bool all_done;
    {
      std::unique_lock<std::mutex> lk(s.m);
      const auto until = std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s.p.close_timeout_s));
      all_done = s.cv.wait_until(lk, until, [&] { return s.running == 0; });
    }
    (void)all_done;
    for (std::size_t i = 0; i < threads_.size(); ++i) {
      std::thread& t = threads_[i];
      if (!t.joinable()) continue;
      bool finished;
      {
        std::lock_guard<std::mutex> lk(s.m);
        finished = s.done[i];
      }
      if (finished) t.join();
      else {
        t.detach();  // its read never returned: it holds its own references and exits later
        ++detached_;
      }
    }
  }

 private:
  struct Shared {
    explicit Shared(const StereoCaptureParams& params) : p(params), pairer((params.validate(), params.pairing)) {}
    StereoCaptureParams p;
    std::mutex m;
    std::condition_variable cv;
    StereoPairer pairer;
    CameraState state[2] = {CameraState::waiting, CameraState::waiting};  // waiting, streaming, disconnected or ended
    double since_s[2] = {0, 0};  // the last frame, or the (re)start
    bool closed = false;
    int running = 0;
    bool done[2] = {false, false};  // per capture thread: its loop has returned

    // A camera ended and nothing of it can still pair: its last frame was used or dropped, or
    // the other camera ended too.
    bool no_more_pairs() const noexcept {
      for (int k = 0; k < 2; ++k)
        if (state[k] == CameraState::ended && (!pairer.pending(k) || state[1 - k] == CameraState::ended)) return true;
      return false;
    }

    CameraState camera_state(int side, double now) const noexcept {
      const CameraState st = state[side];
      if (st == CameraState::disconnected || st == CameraState::ended) return st;
      if (now - since_s[side] > p.stall_timeout_s) return CameraState::stalled;
      return st;
    }
  };

  static std::string text(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

  void start(std::vector<std::shared_ptr<CameraBackend>> backends, bool split) {
    backends_ = std::move(backends);
    const double t0 = steady_now_s();
    sh_->since_s[0] = sh_->since_s[1] = t0;
    sh_->running = static_cast<int>(backends_.size());
    try {
      for (std::size_t i = 0; i < backends_.size(); ++i)
        threads_.emplace_back(&StereoCapture::capture_loop, sh_, backends_[i], split ? -1 : static_cast<int>(i), static_cast<int>(i));
    } catch (...) {
      {
        std::lock_guard<std::mutex> lk(sh_->m);
        sh_->running -= static_cast<int>(backends_.size() - threads_.size());
      }
      close();
      throw;
    }
  }

  // side 0 / 1: one camera; -1: a side-by-side device feeding both.
  static void capture_loop(std::shared_ptr<Shared> sh, std::shared_ptr<CameraBackend> cam, int side, int thread_index) noexcept {
    Shared& s = *sh;
    cv::Mat full, half[2];
    std::uint64_t seq = 0;
    const int first = side < 0 ? 0 : side, last = side < 0 ? 1 : side;
    for (;;) {
      double device_s = std::numeric_limits<double>::quiet_NaN();
      const ReadStatus rs = cam->read(side < 0 ? full : half[side], device_s);
      const double t = steady_now_s();
      std::unique_lock<std::mutex> lk(s.m);
      if (s.closed) break;
      if (rs == ReadStatus::ok) {
        const cv::Mat& img = side < 0 ? full : half[side];
        if (img.empty()) {
          for (int k = first; k <= last; ++k) s.pairer.count_empty(k);
          ++seq;
          continue;
        }
        if (side < 0) {  // split outside the lock: the copies are the only work
          lk.unlock();
          const int w = full.cols / 2;
          full(cv::Rect(0, 0, w, full.rows)).copyTo(half[0]);
          full(cv::Rect(w, 0, full.cols - w, full.rows)).copyTo(half[1]);
          lk.lock();
          if (s.closed) break;
        }
        bool paired = false;
        for (int k = first; k <= last; ++k) {
          s.state[k] = CameraState::streaming;
          s.since_s[k] = t;
          paired |= s.pairer.push(k, half[k], t, device_s, seq);
        }
        ++seq;
        if (paired) {
          lk.unlock();
          s.cv.notify_all();
        }
        continue;
      }
      for (int k = first; k <= last; ++k) s.state[k] = rs == ReadStatus::ended ? CameraState::ended : CameraState::disconnected;
      if (rs == ReadStatus::failed)
        for (int k = first; k <= last; ++k) ++s.pairer.counters(k).read_failures;
      s.cv.notify_all();
      if (rs == ReadStatus::ended || s.p.reconnect_interval_s <= 0) break;
      // Reopen every reconnect_interval_s until it works or the capture closes.
      bool back = false;
      while (!back) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                                   std::chrono::duration<double>(s.p.reconnect_interval_s));
        if (s.cv.wait_until(lk, until, [&] { return s.closed; })) break;
        lk.unlock();
        back = cam->reopen();
        lk.lock();
        if (s.closed) break;
      }
      if (!back) break;
      for (int k = first; k <= last; ++k) {
        ++s.pairer.counters(k).reconnects;
        s.state[k] = CameraState::waiting;
        s.since_s[k] = steady_now_s();
      }
    }
    // (every break above left the loop's scope, and so released its lock)
    {
      std::lock_guard<std::mutex> lk(s.m);
      --s.running;
      s.done[thread_index] = true;
    }
    s.cv.notify_all();
  }

  std::shared_ptr<Shared> sh_;
  std::vector<std::string> warnings_;
  std::vector<std::shared_ptr<CameraBackend>> backends_;
  std::vector<std::thread> threads_;
  int detached_ = 0;
};

}  // namespace act::perception
