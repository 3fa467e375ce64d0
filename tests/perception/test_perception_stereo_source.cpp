// Stereo sources, recording and replay (issue 12 item 1): pairing within the skew and every
// drop counted, a slow consumer that makes nothing grow, a stalled / disconnected / ended
// camera reported within the consumer's timeout, mismatched sizes refused at open or dropped
// with a reason, close() bounded even with a wedged read, side-by-side splitting, real
// cv::VideoCapture files as cameras, record then replay bit for bit (pixels, times, sequence
// numbers, poses), the same skeletons live and replayed, and clear errors naming file and
// line for broken recordings. Cameras are scripted (fake_camera.hpp): no timing is asserted
// except that bounded waits end (with generous bounds).
#include <act/perception/camera_backend.hpp>
#include <act/perception/skeleton_pipeline.hpp>
#include <act/perception/stereo_capture.hpp>
#include <act/perception/stereo_recorder.hpp>
#include <act/perception/stereo_replay.hpp>
#include <act/perception/stereo_renderer.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <set>
#include <thread>

#include "check.hpp"
#include "fake_camera.hpp"
#include "scene.hpp"

using namespace act;
using namespace act::perception;
using act::test::FakeCamera;
namespace fs = std::filesystem;

namespace {

template <class P>
bool wait_for(P pred, double seconds = 10) {
  const double end = steady_now_s() + seconds;
  while (!pred()) {
    if (steady_now_s() > end) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("act_stereo_source_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

cv::Mat image(cv::Size s, int type, double v) { return cv::Mat(s, type, cv::Scalar::all(v)); }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

bool contains(const std::string& s, const std::string& part) {
  const bool ok = s.find(part) != std::string::npos;
  if (!ok) std::cerr << "  message: " << s << "\n  lacks:   " << part << "\n";
  return ok;
}

// Every frame read is accounted for: in a pair (delivered, overwritten, dropped for its size,
// waiting in the slot), dropped as unpaired or empty, or still pending.
bool accounted(const StereoSourceStats& s, bool slot_full) {
  const std::uint64_t pairs = s.delivered + s.overwritten + s.size_mismatch + s.unexpected_size + (slot_full ? 1 : 0);
  const bool ok = s.pairs == pairs && s.left.frames >= pairs + s.left.unpaired && s.left.frames <= pairs + s.left.unpaired + 1 &&
                  s.right.frames >= pairs + s.right.unpaired && s.right.frames <= pairs + s.right.unpaired + 1;
  if (!ok)
    std::cerr << "  pairs " << s.pairs << " delivered " << s.delivered << " overwritten " << s.overwritten << " size " << s.size_mismatch
              << " unexpected " << s.unexpected_size << " L " << s.left.frames << "/" << s.left.unpaired << " R " << s.right.frames << "/"
              << s.right.unpaired << "\n";
  return ok;
}

// ---------------------------------------------------------------------------------------------
void enums_and_params() {
  ACT_CHECK(to_string(PairStatus::stalled) == "stalled");
  ACT_CHECK(to_string(PairStatus::end_of_stream) == "end_of_stream");
  ACT_CHECK(to_string(CameraState::disconnected) == "disconnected");
  ACT_CHECK(to_string(DropReason::size_mismatch) == "size_mismatch");
  ACT_CHECK(to_string(DropReason::unreadable_image) == "unreadable_image");
  ACT_CHECK(to_string(ReadStatus::ended) == "ended");
  ACT_CHECK(to_string(PairClock::device) == "device");
  ACT_CHECK(to_string(RecordStatus::queue_full) == "queue_full");
  ACT_CHECK(to_string(ReplayPacing::recorded_rate) == "recorded_rate");
  ACT_CHECK(is_terminal(PairStatus::closed) && !is_terminal(PairStatus::disconnected));
  StereoCaptureParams p;
  p.pairing.max_skew_s = 0;
  ACT_CHECK_THROWS(p.validate(), InvalidParameter, "max_skew_s");
  p = {};
  p.stall_timeout_s = std::nan("");
  ACT_CHECK_THROWS(p.validate(), InvalidParameter, "stall_timeout_s");
  p = {};
  p.pairing.expected_size = cv::Size(10, 0);
  ACT_CHECK_THROWS(p.validate(), InvalidParameter, "expected_size");
  StereoRecorderParams rp;
  rp.queue_pairs = 0;
  ACT_CHECK_THROWS(rp.validate(), InvalidParameter, "queue_pairs");
  ReplayParams pp;
  pp.speed = -1;
  ACT_CHECK_THROWS(pp.validate(), InvalidParameter, "speed");
  VideoCaptureParams vp;
  vp.fourcc = "YUV";
  ACT_CHECK_THROWS(vp.validate(), InvalidParameter, "fourcc");
}

// ---- the pairing core, frame by frame -------------------------------------------------------
void pairing_core() {
  StereoPairingParams pp;
  pp.max_skew_s = 0.010;
  StereoPairer P(pp);
  const cv::Size sz(32, 24);
  cv::Mat buf = image(sz, CV_8UC1, 1);
  StereoFrame out;
  // Within the skew: a pair.
  ACT_CHECK(!P.push(0, buf, 1.000, NAN, 0));
  buf = image(sz, CV_8UC1, 2);
  ACT_CHECK(P.push(1, buf, 1.004, NAN, 0));
  ACT_CHECK(P.take(out));
  ACT_CHECK(out.left.at<uchar>(0, 0) == 1 && out.right.at<uchar>(0, 0) == 2);
  ACT_CHECK(out.left_capture_s == 1.000 && out.right_capture_s == 1.004 && out.pair_seq == 0);
  ACT_CHECK(!P.take(out));
  ACT_CHECK(P.take_last_drop() == DropReason::none);
  // Too far apart: the older one can never pair and is dropped.
  buf = image(sz, CV_8UC1, 3);
  P.push(0, buf, 1.040, NAN, 1);
  buf = image(sz, CV_8UC1, 4);
  ACT_CHECK(!P.push(1, buf, 1.075, NAN, 1));
  ACT_CHECK(P.stats().left.unpaired == 1 && P.stats().right.unpaired == 0);
  ACT_CHECK(P.take_last_drop() == DropReason::unpaired);
  buf = image(sz, CV_8UC1, 5);
  ACT_CHECK(P.push(0, buf, 1.080, NAN, 2));  // pairs with the waiting right frame (5 ms)
  ACT_CHECK(P.take(out) && out.left.at<uchar>(0, 0) == 5 && out.right.at<uchar>(0, 0) == 4 && out.left_seq == 2 &&
            out.right_seq == 1);
  // A camera whose frame is replaced before a partner came: the replaced one is unpaired.
  buf = image(sz, CV_8UC1, 6);
  P.push(1, buf, 1.120, NAN, 2);
  buf = image(sz, CV_8UC1, 7);
  P.push(1, buf, 1.160, NAN, 3);
  buf = image(sz, CV_8UC1, 8);
  ACT_CHECK(P.push(0, buf, 1.161, NAN, 3));
  ACT_CHECK(P.stats().right.unpaired == 1);
  ACT_CHECK(P.take(out) && out.right.at<uchar>(0, 0) == 7);
  // Mismatched sizes and types: a counted drop with its reason, nothing delivered.
  buf = image(sz, CV_8UC1, 9);
  P.push(0, buf, 2.0, NAN, 4);
  buf = image(cv::Size(32, 20), CV_8UC1, 9);
  ACT_CHECK(!P.push(1, buf, 2.0, NAN, 4));
  ACT_CHECK(P.stats().size_mismatch == 1 && !P.has_pair());
  ACT_CHECK(P.take_last_drop() == DropReason::size_mismatch);
  buf = image(sz, CV_8UC1, 9);
  P.push(0, buf, 2.04, NAN, 5);
  buf = image(sz, CV_8UC3, 9);
  ACT_CHECK(!P.push(1, buf, 2.04, NAN, 5));
  ACT_CHECK(P.stats().size_mismatch == 2);
  // A slow consumer: pairs not taken are overwritten, the latest wins.
  for (int k = 0; k < 5; ++k) {
    buf = image(sz, CV_8UC1, 20 + k);
    P.push(0, buf, 3.0 + 0.04 * k, NAN, 6 + k);
    buf = image(sz, CV_8UC1, 20 + k);
    P.push(1, buf, 3.0 + 0.04 * k, NAN, 6 + k);
  }
  ACT_CHECK(P.stats().overwritten == 4);
  ACT_CHECK(P.take(out) && out.left.at<uchar>(0, 0) == 24);
  ACT_CHECK(P.take_last_drop() == DropReason::overwritten);
  ACT_CHECK(accounted(P.stats(), P.has_pair()));
  ACT_CHECK(out.pair_seq == P.stats().pairs - 1);

  // The expected size.
  StereoPairingParams pe;
  pe.expected_size = cv::Size(32, 24);
  StereoPairer E(pe);
  buf = image(cv::Size(16, 12), CV_8UC1, 1);
  E.push(0, buf, 0, NAN, 0);
  buf = image(cv::Size(16, 12), CV_8UC1, 1);
  ACT_CHECK(!E.push(1, buf, 0, NAN, 0));
  ACT_CHECK(E.stats().unexpected_size == 1 && E.take_last_drop() == DropReason::unexpected_size);

  // The device clock pairs by the backends' times, and falls back to capture times without them.
  StereoPairingParams pd;
  pd.max_skew_s = 0.005;
  pd.pair_clock = PairClock::device;
  StereoPairer D(pd);
  buf = image(sz, CV_8UC1, 1);
  D.push(0, buf, 10.000, 5.000, 0);
  buf = image(sz, CV_8UC1, 1);
  ACT_CHECK(D.push(1, buf, 10.030, 5.001, 0));  // 30 ms apart on arrival, 1 ms at the sensors
  buf = image(sz, CV_8UC1, 1);
  D.push(0, buf, 11.000, NAN, 1);
  buf = image(sz, CV_8UC1, 1);
  ACT_CHECK(!D.push(1, buf, 11.030, 6.0, 1));  // one side without a device time: capture times, too far
  pd.pair_clock = PairClock::capture;
  StereoPairer C(pd);
  buf = image(sz, CV_8UC1, 1);
  C.push(0, buf, 10.000, 5.000, 0);
  buf = image(sz, CV_8UC1, 1);
  ACT_CHECK(!C.push(1, buf, 10.030, 5.001, 0));

  // Buffers cycle through a fixed set (no allocation per frame); a buffer the consumer still
  // shares is never written again.
  StereoPairer B;
  std::set<const uchar*> seen_l, seen_r;
  cv::Mat bl, br;
  cv::Mat kept;
  for (int k = 0; k < 200; ++k) {
    bl.create(sz, CV_8UC1);
    bl.setTo(k % 250);
    br.create(sz, CV_8UC1);
    br.setTo(k % 250);
    B.push(0, bl, 0.04 * k, NAN, static_cast<std::uint64_t>(k));
    B.push(1, br, 0.04 * k, NAN, static_cast<std::uint64_t>(k));
    if (k % 3 == 0 && B.take(out)) {
      seen_l.insert(out.left.data);
      seen_r.insert(out.right.data);
      if (k == 30) kept = out.left;  // shared from here on
    }
  }
  ACT_CHECK(seen_l.size() <= 4 && seen_r.size() <= 4);
  ACT_CHECK(kept.at<uchar>(0, 0) == 30 && cv::countNonZero(kept != 30) == 0);
}

// ---- live capture with scripted cameras ------------------------------------------------------
struct Rig {
  FakeCamera* l;
  FakeCamera* r;
  std::unique_ptr<StereoCapture> cap;
  explicit Rig(StereoCaptureParams p = {}, cv::Size sz = {64, 48}) {
    auto a = std::make_unique<FakeCamera>("fake-left", sz, CV_8UC1, 0.04, 0);
    auto b = std::make_unique<FakeCamera>("fake-right", sz, CV_8UC1, 0.04, 1);
    l = a.get(), r = b.get();
    p.pairing.pair_clock = PairClock::device;  // scripted times: deterministic pairing
    cap = std::make_unique<StereoCapture>(std::move(a), std::move(b), p);
  }
  // Releases one frame to each camera and waits until both were taken in.
  bool step() {
    const auto s0 = cap->stats();
    l->release();
    r->release();
    return wait_for([&] {
      const auto s = cap->stats();
      return s.left.frames > s0.left.frames && s.right.frames > s0.right.frames;
    });
  }
};

void capture_pairs_in_order() {
  Rig rig;
  StereoFrame f;
  bool all = true;
  for (std::uint64_t k = 0; k < 50; ++k) {
    all &= rig.step();
    const PairResult r = rig.cap->latest_pair(f, 5.0);
    all &= r.status == PairStatus::ok && f.left_seq == k && f.right_seq == k && f.pair_seq == k &&
           FakeCamera::frame_id(f.left) == k && FakeCamera::frame_id(f.right) == k && f.left_device_s == 0.04 * double(k) &&
           f.left.at<uchar>(0, 20) == (k * 3) % 256 && f.right.at<uchar>(0, 20) == (k * 3 + 1) % 256 &&
           f.left_capture_s <= steady_now_s() && r.left == CameraState::streaming;
  }
  ACT_CHECK(all);
  const auto s = rig.cap->stats();
  ACT_CHECK(s.delivered == 50 && s.left.unpaired == 0 && s.overwritten == 0);
  // Nothing new: a timeout after the wait, not a repeated pair.
  const PairResult t = rig.cap->latest_pair(f, 0.05);
  ACT_CHECK(t.status == PairStatus::timeout && f.pair_seq == 49);
}

// Resident memory of the process (Linux): whatever allocator or arena holds the images.
long resident_bytes() {
  std::ifstream in("/proc/self/statm");
  long size = 0, resident = 0;
  in >> size >> resident;
  return resident * ::sysconf(_SC_PAGESIZE);
}

void slow_consumer_bounded() {
  const cv::Size sz(752, 480);
  Rig rig({}, sz);
  StereoFrame f;
  // Warm up: every buffer of the circulation is allocated after a few pairs.
  for (int k = 0; k < 8; ++k) {
    rig.step();
    rig.cap->latest_pair(f, 5.0);
  }
  const long before = resident_bytes();
  // 300 pairs while the consumer sleeps: one slot, latest wins.
  bool ok = true;
  for (int k = 0; k < 300; ++k) ok &= rig.step();
  const long grown = resident_bytes() - before;
  ACT_CHECK(ok);
  const PairResult r = rig.cap->latest_pair(f, 5.0);
  ACT_CHECK(r.status == PairStatus::ok && r.last_drop == DropReason::overwritten);
  ACT_CHECK(f.pair_seq == 307 && FakeCamera::frame_id(f.left) == 307);
  const auto s = rig.cap->stats();
  ACT_CHECK(s.overwritten == 299);
  ACT_CHECK(accounted(s, false));
  // 300 pairs are 217 MB; what the process holds must not grow with them (a pair is 722 kB;
  // the bound allows a few pairs of allocator noise, queueing would exceed it 25 times).
  std::cout << "slow consumer: resident memory grew by " << grown << " bytes over 300 pairs not taken\n";
  ACT_CHECK(grown < 8 * 1024 * 1024);
  // And the consumer's images cycle through a fixed set of buffers.
  std::set<const uchar*> seen;
  for (int k = 0; k < 40; ++k) {
    rig.step();
    if (rig.cap->latest_pair(f, 5.0).status == PairStatus::ok) seen.insert(f.left.data);
  }
  ACT_CHECK(seen.size() <= 4);
}

void skew_drops_counted() {
  StereoCaptureParams p;
  p.pairing.max_skew_s = 0.010;
  Rig rig(p);
  rig.r->set_device_offset(0.020);  // right frames half a period (20 ms) after the left ones: never a pair
  StereoFrame f;
  for (int k = 0; k < 10; ++k) rig.step();
  const PairResult r = rig.cap->latest_pair(f, 0.05);
  ACT_CHECK(r.status == PairStatus::timeout);
  ACT_CHECK(r.last_drop == DropReason::unpaired);
  const auto s = rig.cap->stats();
  ACT_CHECK(s.pairs == 0 && s.left.unpaired + s.right.unpaired >= 9);
  ACT_CHECK(accounted(s, false));
  // Within the skew again (offset 5 ms): pairs come.
  rig.r->set_device_offset(0.005);
  for (int k = 0; k < 3; ++k) rig.step();
  ACT_CHECK(rig.cap->latest_pair(f, 5.0).status == PairStatus::ok);
}

void stall_reported() {
  StereoCaptureParams p;
  p.stall_timeout_s = 0.2;
  Rig rig(p);
  StereoFrame f;
  for (int k = 0; k < 3; ++k) rig.step();
  ACT_CHECK(rig.cap->latest_pair(f, 5.0).status == PairStatus::ok);
  // The left camera stops giving frames (its read blocks); the right one goes on.
  const double t0 = steady_now_s();
  PairResult r;
  int calls = 0;
  do {
    rig.r->release();
    r = rig.cap->latest_pair(f, 0.1);
    ++calls;
  } while (r.status == PairStatus::timeout && calls < 100);
  const double waited = steady_now_s() - t0;
  ACT_CHECK(r.status == PairStatus::stalled);
  ACT_CHECK(r.left == CameraState::stalled && r.right == CameraState::streaming);
  ACT_CHECK(r.last_drop == DropReason::unpaired || r.last_drop == DropReason::none);
  // Reported after the stall timeout, within a few of the consumer's waits (bound generous).
  ACT_CHECK(waited >= 0.15 && waited < 3.0);
  // A camera that never gave a frame stalls too.
  Rig quiet(p);
  const PairResult q = quiet.cap->latest_pair(f, 0.4);
  ACT_CHECK(q.status == PairStatus::stalled && q.left == CameraState::stalled && q.right == CameraState::stalled);
  // The stalled camera comes back: pairs again.
  // (the left camera catches up with the right one's frame numbers, then both step on)
  rig.l->release(static_cast<int>(rig.r->served() - rig.l->served()) + 1);
  rig.r->release(1);
  ACT_CHECK(wait_for([&] { return rig.cap->latest_pair(f, 0.1).status == PairStatus::ok; }));
}

void disconnect_reported() {
  {
    StereoCaptureParams p;
    p.reconnect_interval_s = 0.02;
    Rig rig(p);
    StereoFrame f;
    rig.step();
    ACT_CHECK(rig.cap->latest_pair(f, 5.0).status == PairStatus::ok);
    rig.l->script(1, ReadStatus::failed);  // unplugged
    rig.l->release();
    const double t0 = steady_now_s();
    const PairResult r = rig.cap->latest_pair(f, 0.3);
    ACT_CHECK(r.status == PairStatus::disconnected && r.left == CameraState::disconnected && r.right != CameraState::disconnected);
    ACT_CHECK(steady_now_s() - t0 < 3.0);
    ACT_CHECK(rig.cap->stats().left.read_failures == 1);
    ACT_CHECK(wait_for([&] { return rig.l->reopens() >= 2; }));  // keeps trying
    // Plugged back in: the next reopen works and frames flow again.
    rig.l->set_reopen_ok(true);
    ACT_CHECK(wait_for([&] { return rig.cap->stats().left.reconnects == 1; }));
    rig.r->set_device_offset(0.04);  // the left camera lost frame 1: its frame k+1 goes with the right's k
    ACT_CHECK(rig.step());
    ACT_CHECK(rig.cap->latest_pair(f, 5.0).status == PairStatus::ok && f.left_seq == 1 && f.right_seq == 1);
  }
  {
    StereoCaptureParams p;
    p.reconnect_interval_s = 0;  // no reconnection: disconnected for good, never a hang
    Rig rig(p);
    StereoFrame f;
    rig.r->script(0, ReadStatus::failed);
    rig.r->release();
    const PairResult r = rig.cap->latest_pair(f, 0.2);
    ACT_CHECK(r.status == PairStatus::disconnected && r.right == CameraState::disconnected);
    ACT_CHECK(rig.cap->latest_pair(f, 0.0).status == PairStatus::disconnected);
  }
  {
    Rig rig;  // a finite input that ends
    StereoFrame f;
    rig.l->script(0, ReadStatus::ended);
    rig.l->release();
    const PairResult r = rig.cap->latest_pair(f, 5.0);
    ACT_CHECK(r.status == PairStatus::end_of_stream && r.left == CameraState::ended);
  }
}

void sizes_checked() {
  // At open: cameras that announce different sizes are refused, naming both.
  auto a = std::make_unique<FakeCamera>("cam-A");
  auto b = std::make_unique<FakeCamera>("cam-B");
  a->announce({752, 480});
  b->announce({640, 480});
  const std::string e = error_of([&] { StereoCapture c(std::move(a), std::move(b)); });
  ACT_CHECK(contains(e, "cam-B") && contains(e, "640x480") && contains(e, "cam-A") && contains(e, "752x480"));
  // Per frame: a pair of different sizes is dropped with the reason.
  Rig rig;
  StereoFrame f;
  rig.r->set_size({64, 40});
  for (int k = 0; k < 3; ++k) rig.step();
  const PairResult r = rig.cap->latest_pair(f, 0.05);
  ACT_CHECK(r.status == PairStatus::timeout && r.last_drop == DropReason::size_mismatch);
  ACT_CHECK(rig.cap->stats().size_mismatch == 3);
  // The expected size (the calibration's).
  StereoCaptureParams p;
  p.pairing.expected_size = {752, 480};
  Rig rig2(p);
  rig2.step();
  const PairResult r2 = rig2.cap->latest_pair(f, 0.05);
  ACT_CHECK(r2.last_drop == DropReason::unexpected_size && rig2.cap->stats().unexpected_size == 1);
}

void close_bounded() {
  StereoCaptureParams p;
  p.close_timeout_s = 0.2;
  Rig rig(p);
  rig.l->set_ignore_interrupt(true);  // a read that never returns
  FakeCamera* wedged = rig.l;
  const auto gone = rig.l->destroyed_flag();
  const double t0 = steady_now_s();
  rig.cap->close();
  ACT_CHECK(steady_now_s() - t0 < 3.0);
  ACT_CHECK(rig.cap->detached_threads() == 1);
  StereoFrame f;
  ACT_CHECK(rig.cap->latest_pair(f, 1.0).status == PairStatus::closed);
  rig.cap.reset();   // the detached thread keeps its camera alive ...
  ACT_CHECK(!*gone);
  wedged->release();  // ... and exits when its read returns, letting the camera go
  ACT_CHECK(wait_for([&] { return gone->load(); }));
  // An ordinary close joins at once.
  Rig ok;
  ok.step();
  ok.cap->close();
  ACT_CHECK(ok.cap->detached_threads() == 0);
}

void side_by_side() {
  auto cam = std::make_unique<FakeCamera>("sbs", cv::Size(128, 48), CV_8UC1);
  cv::Mat sbs(48, 128, CV_8UC1);
  sbs.colRange(0, 64).setTo(11);
  sbs.colRange(64, 128).setTo(22);
  cam->set_images({sbs});
  FakeCamera* c = cam.get();
  StereoCapture cap(StereoCapture::SideBySide{}, std::move(cam));
  StereoFrame f;
  c->release();
  const PairResult r = cap.latest_pair(f, 5.0);
  ACT_CHECK(r.status == PairStatus::ok);
  ACT_CHECK(f.left.size() == cv::Size(64, 48) && f.right.size() == cv::Size(64, 48));
  ACT_CHECK(cv::countNonZero(f.left != 11) == 0 && cv::countNonZero(f.right != 22) == 0);
  ACT_CHECK(f.left_capture_s == f.right_capture_s && f.left_seq == f.right_seq);
  auto odd = std::make_unique<FakeCamera>("sbs-odd");
  odd->announce({127, 48});
  ACT_CHECK(contains(error_of([&] { StereoCapture x(StereoCapture::SideBySide{}, std::move(odd)); }), "even width"));
}

// ---- cv::VideoCapture as the camera ----------------------------------------------------------
void video_capture_backends() {
  ACT_CHECK(CameraSpec::parse("0").kind == CameraSpec::Kind::v4l2_index);
  ACT_CHECK(CameraSpec::parse("2").index == 2);
  ACT_CHECK(CameraSpec::parse("/dev/video3").kind == CameraSpec::Kind::v4l2_path);
  ACT_CHECK(CameraSpec::parse("gst:v4l2src ! appsink").kind == CameraSpec::Kind::gstreamer);
  ACT_CHECK(CameraSpec::parse("gst:v4l2src ! appsink").text == "v4l2src ! appsink");
  ACT_CHECK(CameraSpec::parse("left.avi").kind == CameraSpec::Kind::file);
  ACT_CHECK_THROWS(CameraSpec::parse("gst:  "), InvalidParameter, "empty GStreamer pipeline");
  ACT_CHECK_THROWS(CameraSpec::parse(""), InvalidParameter, "empty camera");
  ACT_CHECK_THROWS(VideoCaptureBackend(CameraSpec::parse("/tmp/act_no_such_video.avi")), ParseError, "no such video file");
  ACT_CHECK_THROWS(VideoCaptureBackend(CameraSpec::parse("/dev/act_no_such_camera")), ParseError, "/dev/act_no_such_camera");
  // GStreamer: with it, a pipeline that cannot run is a clear error naming it; without it, says so.
  const std::string g = error_of([] { VideoCaptureBackend b(CameraSpec::parse("gst:act_no_such_element ! appsink")); });
  ACT_CHECK(contains(g, gstreamer_available() ? "GStreamer pipeline 'act_no_such_element ! appsink'" : "without GStreamer"));
  std::cout << "GStreamer in this OpenCV: " << (gstreamer_available() ? "yes" : "no") << "\n";

  // Two video files as the two cameras: FFMPEG backend, device times = stream times.
  const fs::path d = temp_dir("videos");
  const int n = 12;
  for (int k = 0; k < 2; ++k) {
    cv::VideoWriter w((d / (k == 0 ? "l.avi" : "r.avi")).string(), cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 25, {96, 64}, true);
    ACT_CHECK(w.isOpened());
    for (int i = 0; i < n; ++i) w.write(cv::Mat(64, 96, CV_8UC3, cv::Scalar(i * 10 + k, 5, 7)));
  }
  VideoCaptureBackend probe(CameraSpec::parse((d / "l.avi").string()));
  ACT_CHECK(probe.backend_name() == "FFMPEG" && probe.has_device_time() && probe.frame_size() == cv::Size(96, 64));
  cv::Mat m;
  double dev = 0;
  ACT_CHECK(probe.read(m, dev) == ReadStatus::ok);
  const uchar* data = m.data;
  ACT_CHECK(probe.read(m, dev) == ReadStatus::ok);
  ACT_CHECK(m.data == data);  // read() reuses the Mat it is given
  ACT_CHECK_NEAR(dev, 0.040, 1e-9);
  StereoCaptureParams p;
  p.pairing.pair_clock = PairClock::device;  // the files' stream times (the threads race through them)
  p.pairing.max_skew_s = 0.001;
  auto cap = StereoCapture::open_two(CameraSpec::parse((d / "l.avi").string()), CameraSpec::parse((d / "r.avi").string()), {}, p);
  StereoFrame f;
  PairResult r;
  int ok = 0, bad = 0;
  while (!is_terminal((r = cap->latest_pair(f, 5.0)).status)) {
    if (r.status != PairStatus::ok) break;
    ++ok;
    const int i = static_cast<int>(std::lround(f.left_device_s / 0.04));
    bad += f.left_device_s != f.right_device_s || f.left.at<cv::Vec3b>(3, 3)[0] != i * 10 || f.right.at<cv::Vec3b>(3, 3)[0] != i * 10 + 1;
  }
  ACT_CHECK(r.status == PairStatus::end_of_stream);
  ACT_CHECK(ok >= 1 && bad == 0);  // the consumer may miss pairs (latest wins); those it gets are true pairs
  const auto s = cap->stats();
  ACT_CHECK(s.left.frames == n && s.right.frames == n);
  // Format requests on files: ignored (a file has its own size and rate), said in the
  // warnings; the frames are the file's.
  VideoCaptureParams want;
  want.width = 752, want.height = 480, want.fps = 25, want.fourcc = "GREY";
  VideoCaptureBackend asked(CameraSpec::parse((d / "l.avi").string()), want);
  ACT_CHECK(asked.warnings().size() == 1 && contains(asked.warnings()[0], "l.avi") && contains(asked.warnings()[0], "ignored"));
  ACT_CHECK(asked.frame_size() == cv::Size(96, 64));
  ACT_CHECK(asked.read(m, dev) == ReadStatus::ok && m.size() == cv::Size(96, 64));
  ACT_CHECK(probe.warnings().empty());  // nothing asked, nothing said
  auto cap2 = StereoCapture::open_two(CameraSpec::parse((d / "l.avi").string()), CameraSpec::parse((d / "r.avi").string()), want, p);
  ACT_CHECK(cap2->warnings().size() == 2 && contains(cap2->warnings()[1], "r.avi"));
  cap2.reset();
  auto cap3 = StereoCapture::open_two(CameraSpec::parse((d / "l.avi").string()), CameraSpec::parse((d / "r.avi").string()), {}, p);
  ACT_CHECK(cap3->warnings().empty());
  cap3.reset();
  // A device that cannot open fails before any request is made: the open error, not a refusal.
  ACT_CHECK_THROWS(VideoCaptureBackend(CameraSpec::parse("/dev/act_no_such_camera"), want), ParseError, "cannot open");
  // An image sequence (CV_IMAGES): no device time.
  for (int i = 0; i < 3; ++i) cv::imwrite((d / ("seq_" + std::to_string(i) + ".png")).string(), image({16, 16}, CV_8UC1, i));
  VideoCaptureBackend seq(CameraSpec::parse((d / "seq_%d.png").string()));
  ACT_CHECK(seq.read(m, dev) == ReadStatus::ok && std::isnan(dev));
}

// ---- live cameras' format requests (VideoCaptureParams): parsing, validation, the readback --
// No camera on this machine: the V4L2 set()/get() calls are not exercised here; the
// comparison of what was asked with what a device reports, and its messages, are.
void capture_requests() {
  ACT_CHECK(parse_frame_size("752x480") == cv::Size(752, 480));
  ACT_CHECK(parse_frame_size("1280X720") == cv::Size(1280, 720));
  for (const char* bad : {"", "752", "x480", "752x", "0x480", "752x0", "-752x480", "752x480x3", "752 x 480", "99999x480", "16385x2", "axb"})
    ACT_CHECK_THROWS(parse_frame_size(bad, "--camera-size"), InvalidParameter, "--camera-size");
  ACT_CHECK(contains(error_of([] { parse_frame_size("752", "--camera-size"); }), "got '752'"));
  ACT_CHECK(fourcc_text(cv::VideoWriter::fourcc('Y', 'U', 'Y', 'V')) == "YUYV");
  ACT_CHECK(fourcc_text(cv::VideoWriter::fourcc('G', 'R', 'E', 'Y')) == "GREY");
  ACT_CHECK(fourcc_text(0).empty() && fourcc_text(std::nan("")).empty() && fourcc_text(1.0).empty());
  VideoCaptureParams v;
  v.fourcc = std::string("GR\x01Y");
  ACT_CHECK_THROWS(v.validate(), InvalidParameter, "printable");
  v = {};
  v.fps = -1;
  ACT_CHECK_THROWS(v.validate(), InvalidParameter, "fps");
  v = {};
  ACT_CHECK(!v.any_format_request());
  v.width = 752, v.height = 480, v.fps = 25, v.fourcc = "GREY";
  ACT_CHECK(v.any_format_request());
  v.validate();
  // All honoured (the rate within 1 %: drivers report 1 / frame interval).
  CaptureReadback got;
  got.width = 752, got.height = 480, got.fps = 25.0001, got.fourcc = "GREY";
  const std::string cam = "V4L2 camera 0 (/dev/video0)";
  ACT_CHECK(refused_requests(cam, v, got).empty());
  ACT_CHECK(refused_requests(cam, VideoCaptureParams{}, CaptureReadback{}).empty());  // nothing asked
  // What a device does instead: nearest size, another rate, another format, a failed set().
  got.width = 640, got.height = 480, got.fps = 30, got.fourcc = "YUYV";
  std::vector<std::string> r = refused_requests(cam, v, got);
  ACT_CHECK(r.size() == 3);
  if (r.size() == 3) {
    ACT_CHECK(r[0] == cam + ": the camera refuses pixel format (fourcc) GREY: it gives YUYV");
    ACT_CHECK(r[1] == cam + ": the camera refuses width 752 px: it gives 640 px");
    ACT_CHECK(r[2] == cam + ": the camera refuses frame rate 25 fps: it gives 30 fps");
  }
  got = {};
  got.width = 752, got.height = 480, got.fps = 25, got.fourcc = "";  // format unknown after the request
  got.fourcc_set = false;
  r = refused_requests(cam, v, got);
  ACT_CHECK(r.size() == 1 && !r.empty() && r[0] == cam + ": the camera refuses pixel format (fourcc) GREY (set() failed): it gives an unknown value");
  got = {};
  got.width = 752, got.height = 480, got.fps = 24.9, got.fourcc = "GREY";  // 0.4 %: honoured
  ACT_CHECK(refused_requests(cam, v, got).empty());
  got.fps = 24.7;  // 1.2 %: not
  ACT_CHECK(refused_requests(cam, v, got).size() == 1);
  // Only what was asked is compared: a width alone.
  VideoCaptureParams w;
  w.width = 1280;
  got = {};
  got.width = 1280, got.height = 720, got.fps = 60, got.fourcc = "MJPG";
  ACT_CHECK(refused_requests(cam, w, got).empty());
}

// ---- recording and replay ---------------------------------------------------------------------
StereoFrame make_frame(int k, cv::Size sz, int type) {
  StereoFrame f;
  f.left.create(sz, type);
  f.right.create(sz, type);
  cv::randu(f.left, 0, type == CV_16UC1 ? 65535 : 255);
  cv::randu(f.right, 0, type == CV_16UC1 ? 65535 : 255);
  f.left_capture_s = 12345.678901234567 + 0.04 * k;  // all 17 digits must survive
  f.right_capture_s = f.left_capture_s + 1.0 / 3e4;
  f.left_device_s = k % 2 ? NAN : 0.04 * k + 1e-9;
  f.right_device_s = k % 3 ? 0.1 * k : NAN;
  f.left_seq = 3 * static_cast<std::uint64_t>(k), f.right_seq = 3 * static_cast<std::uint64_t>(k) + 1;
  f.pair_seq = 2 * static_cast<std::uint64_t>(k);
  return f;
}

bool same_time(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }
bool same_image(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && (a.empty() || cv::norm(a, b, cv::NORM_INF) == 0);
}

void record_then_replay() {
  const fs::path d = temp_dir("rec");
  std::vector<StereoFrame> frames;
  {
    StereoRecorderParams rp;
    rp.queue_pairs = 16;  // all nine pairs fit: none may be dropped here
    StereoRecorder rec(d, rp);
    int k = 0;
    for (const int type : {CV_8UC1, CV_8UC3, CV_16UC1})
      for (int i = 0; i < 3; ++i, ++k) {
        frames.push_back(make_frame(k, {80, 60}, type));
        ACT_CHECK(rec.record(frames.back()) == RecordStatus::ok);
      }
    for (int i = 0; i < 5; ++i)
      ACT_CHECK(rec.record_pose(100 + 0.1 * i, Eigen::Vector3d(i, -2.5 * i, 1.0 / 3), Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()))) ==
                RecordStatus::ok);
    StereoFrame bad = make_frame(0, {8, 8}, CV_8UC1);
    bad.left = cv::Mat(8, 8, CV_32F, 1.f);
    ACT_CHECK(rec.record(bad) == RecordStatus::unsupported_image);
    rec.close();
    ACT_CHECK(rec.record(frames[0]) == RecordStatus::closed);
    const auto s = rec.stats();
    ACT_CHECK(s.pairs_written == 9 && s.poses_written == 5 && s.pairs_unsupported == 1 && !s.failed && rec.error().empty());
  }
  ACT_CHECK(fs::is_regular_file(d / "left" / "000008.png") && fs::is_regular_file(d / "right" / "000000.png"));
  RecordingSource src(d);
  ACT_CHECK(src.size() == 9 && src.image_size() == cv::Size(80, 60));
  StereoFrame f;
  bool exact = true;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const StereoFrame& a = frames[i];
    exact &= src.latest_pair(f, 0) .status == PairStatus::ok;
    exact &= same_image(a.left, f.left) && same_image(a.right, f.right);
    exact &= same_time(a.left_capture_s, f.left_capture_s) && same_time(a.right_capture_s, f.right_capture_s) &&
             same_time(a.left_device_s, f.left_device_s) && same_time(a.right_device_s, f.right_device_s);
    exact &= a.left_seq == f.left_seq && a.right_seq == f.right_seq && a.pair_seq == f.pair_seq;
  }
  ACT_CHECK(exact);
  const PairResult end = src.latest_pair(f, 1.0);
  ACT_CHECK(end.status == PairStatus::end_of_stream && end.left == CameraState::ended);
  // The pose log reads back exactly and interpolates.
  const auto poses = recording::read_pose_log(d / "poses.csv");
  ACT_CHECK(poses.size() == 5 && poses[3].time_s == 100 + 0.1 * 3 && poses[2].p_W.z() == 1.0 / 3 && poses[4].p_W.y() == -10.0);
  PoseSample ps;
  ACT_CHECK(pose_at(poses, 100.05, ps));
  ACT_CHECK_NEAR(ps.p_W.x(), 0.5, 1e-9);
  ACT_CHECK_NEAR(Eigen::AngleAxisd(ps.q_WB).angle(), 0.05, 1e-9);
  ACT_CHECK(!pose_at(poses, 99.0, ps) && !pose_at(poses, 101.0, ps));
  // A directory that holds a recording is not overwritten by accident.
  ACT_CHECK_THROWS(StereoRecorder(d), ParseError, "holds a recording already");
  // Rewind and read again: same first frame.
  src.rewind();
  ACT_CHECK(src.latest_pair(f, 0).status == PairStatus::ok && same_image(frames[0].left, f.left));

  // Paced replay: pair k at its recorded time; a late consumer skips (counted), an early one waits.
  ReplayParams pr;
  pr.pacing = ReplayPacing::recorded_rate;
  pr.speed = 4.0;  // recorded 40 ms apart -> 10 ms
  RecordingSource paced(d, pr);
  ACT_CHECK(paced.latest_pair(f, 1.0).status == PairStatus::ok && f.pair_seq == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(55));
  const PairResult late = paced.latest_pair(f, 1.0);
  ACT_CHECK(late.status == PairStatus::ok && late.last_drop == DropReason::overwritten && paced.stats().overwritten >= 1);
  int got = 0;
  while (paced.latest_pair(f, 1.0).status == PairStatus::ok) ++got;
  ACT_CHECK(got >= 1 && paced.stats().delivered + paced.stats().overwritten == 9);
}

void recorder_failures() {
  // The writer fails (its directory removed under it): a clear error naming the file; the
  // recording stops, record() says so, nothing blocks.
  const fs::path d = temp_dir("fail");
  StereoRecorder rec(d);
  fs::remove_all(d / "left");
  const StereoFrame f = make_frame(0, {16, 16}, CV_8UC1);
  ACT_CHECK(rec.record(f) == RecordStatus::ok);
  ACT_CHECK(wait_for([&] { return rec.stats().failed; }));
  ACT_CHECK(rec.record(f) == RecordStatus::writer_failed);
  ACT_CHECK(contains(rec.error(), (d / "left" / "000000.png").string()));
  rec.close();
  // A full queue drops, counted: everything recorded is written or counted dropped.
  const fs::path d2 = temp_dir("full");
  StereoRecorderParams p;
  p.queue_pairs = 1;
  p.png_compression = 9;
  std::uint64_t ok = 0;
  {
    StereoRecorder r2(d2, p);
    StereoFrame big = make_frame(0, {752, 480}, CV_8UC3);
    for (int k = 0; k < 20; ++k) {
      big.pair_seq = static_cast<std::uint64_t>(k);
      ok += r2.record(big) == RecordStatus::ok;
    }
    r2.close();
    const auto s = r2.stats();
    ACT_CHECK(s.pairs_written == ok && s.pairs_written + s.pairs_dropped == 20);
    std::cout << "queue of 1, 20 pairs of 752x480 at PNG level 9: " << s.pairs_written << " written, " << s.pairs_dropped << " dropped\n";
  }
  // The recorded pair_seq shows the gaps.
  RecordingSource src(d2);
  ACT_CHECK(src.size() == ok && src.pairs().front().pair_seq == 0);
}

void write_text(const fs::path& f, const std::string& s) { std::ofstream(f, std::ios::binary) << s; }

void broken_recordings() {
  const fs::path d = temp_dir("broken");
  {
    StereoRecorder rec(d);
    for (int k = 0; k < 3; ++k) rec.record(make_frame(k, {16, 16}, CV_8UC1));
  }
  const fs::path ts = d / "timestamps.csv";
  std::string good;
  {
    std::ifstream in(ts);
    good.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto lines = [&] {
    std::vector<std::string> v;
    std::istringstream s(good);
    for (std::string l; std::getline(s, l);) v.push_back(l);
    return v;
  }();
  ACT_CHECK(lines.size() == 4 && lines[0] == recording::kTimestampsHeader);
  const std::string file = ts.string();
  // Missing timestamps file.
  fs::rename(ts, d / "moved.csv");
  ACT_CHECK(contains(error_of([&] { RecordingSource s(d); }), file + ": cannot open"));
  fs::rename(d / "moved.csv", ts);
  // Wrong header.
  write_text(ts, "frame,t\n" + lines[1] + "\n");
  ACT_CHECK(contains(error_of([&] { RecordingSource s(d); }), file + ":1: expected the header"));
  // A field that is not a number: file, line and column.
  write_text(ts, lines[0] + "\n" + lines[1] + "\n1,1,1,1,12x,3,,\n");
  ACT_CHECK(contains(error_of([&] { RecordingSource s(d); }), file + ":3: left_capture_s = '12x' is not a finite number"));
  // Wrong number of fields.
  write_text(ts, lines[0] + "\n" + lines[1] + "\n" + lines[2] + ",7\n");
  ACT_CHECK(contains(error_of([&] { RecordingSource s(d); }), file + ":3: expected 8 comma-separated fields"));
  // Index not growing; time going back.
  write_text(ts, lines[0] + "\n" + lines[2] + "\n" + lines[1] + "\n");
  ACT_CHECK(contains(error_of([&] { RecordingSource s(d); }), file + ":3: index 0 does not grow"));
  // Header only; empty file.
  write_text(ts, lines[0] + "\n");
  ACT_CHECK(contains(error_of([&] { RecordingSource s(d); }), "no pairs recorded"));
  write_text(ts, "");
  ACT_CHECK(contains(error_of([&] { RecordingSource s(d); }), file + ": empty file"));
  // A missing image: the CSV line that names it and the image's path.
  write_text(ts, good);
  fs::remove(d / "right" / "000002.png");
  ACT_CHECK(contains(error_of([&] { RecordingSource s(d); }),
                     file + ":4: right image " + (d / "right" / "000002.png").string() + " of pair index 2 is missing"));
  // An image that is not an image at open (the first pair) ...
  cv::imwrite((d / "right" / "000002.png").string(), image({16, 16}, CV_8UC1, 0));
  write_text(d / "left" / "000000.png", "not a png");
  ACT_CHECK(contains(error_of([&] { RecordingSource s(d); }), (d / "left" / "000000.png").string() + ": is not a readable image"));
  // ... and one that broke after: dropped with the reason, the replay goes on.
  cv::imwrite((d / "left" / "000000.png").string(), image({16, 16}, CV_8UC1, 0));
  RecordingSource src(d);
  write_text(d / "left" / "000001.png", "\x89PNG garbage");
  StereoFrame f;
  ACT_CHECK(src.latest_pair(f, 0).status == PairStatus::ok);
  const PairResult r = src.latest_pair(f, 0);
  ACT_CHECK(r.status == PairStatus::ok && r.last_drop == DropReason::unreadable_image && src.last_index() == 2);
  ACT_CHECK(src.stats().unreadable == 1);
  // A pair of different sizes in a recording: dropped with the reason.
  cv::imwrite((d / "left" / "000001.png").string(), image({16, 12}, CV_8UC1, 0));
  src.rewind();
  src.latest_pair(f, 0);
  ACT_CHECK(src.latest_pair(f, 0).last_drop == DropReason::size_mismatch);
  // Image patterns other than one %llu are refused (snprintf is given the index).
  ACT_CHECK_THROWS(RecordingSource((d / "left/%04d.png").string(), (d / "right/%06llu.png").string(), ts), InvalidParameter,
                   "exactly one %llu");
  ACT_CHECK_THROWS(RecordingSource((d / "left/%06llu.png").string(), (d / "right/x.png").string(), ts), InvalidParameter, "right pattern");
  RecordingSource by_pattern((d / "left/%06llu.png").string(), (d / "right/%06llu.png").string(), ts);
  ACT_CHECK(by_pattern.size() == 3);
  // A corrupt pose log: file and line.
  write_text(d / "poses.csv", std::string(recording::kPosesHeader) + "\n1,0,0,0,1,0,0,0\n2,0,0,0,0,0,0,0\n");
  ACT_CHECK(contains(error_of([&] { recording::read_pose_log(d / "poses.csv"); }), (d / "poses.csv").string() + ":3: the quaternion"));
  write_text(d / "poses.csv", std::string(recording::kPosesHeader) + "\n1,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n");
  ACT_CHECK(contains(error_of([&] { recording::read_pose_log(d / "poses.csv"); }), ":3: time_s does not grow"));
}

// ---- the acceptance line: a replay gives the same skeletons as live ----------------------------
void replay_same_skeletons_as_live() {
  StereoRendererParams rp;
  rp.size = {376, 240};
  rp.fx = rp.fy = 230;
  rp.cx = 187.5, rp.cy = 119.5;
  StereoRenderer ren(rp);
  const StereoCamera cam = rp.camera();
  const int n = 4;
  std::vector<cv::Mat> lefts, rights;
  std::vector<Person2D> truth;
  SkeletonFrame<double> pose = test::walking_pose();
  RenderedStereoPair pr;
  for (int k = 0; k < n; ++k) {
    ren.render(pose, test::look_at(pose.position(Joint::hip), 4.0 + 0.5 * k, 0.4 * k, 1.6), pr);
    lefts.push_back(pr.left.clone());
    rights.push_back(pr.right.clone());
    Person2D p;
    p.pixel = pr.keypoints;
    p.valid = pr.in_view;
    p.confidence.fill(1.f);
    truth.push_back(p);
  }
  const fs::path d = temp_dir("live");
  FixedKeypointDetector det;
  SkeletonPipelineParams pp;
  SkeletonPipeline pipe(cam, det, pp, forward_camera_mount(0.0));
  const auto T_WB = level_pose(Eigen::Vector3d(1, 2, 1.6), 0.3);
  std::vector<SkeletonResult> live(n), replayed(n);
  {
    auto a = std::make_unique<FakeCamera>("L"), b = std::make_unique<FakeCamera>("R");
    a->set_images(lefts);
    b->set_images(rights);
    FakeCamera *l = a.get(), *r = b.get();
    StereoCapture cap(std::move(a), std::move(b));
    StereoRecorder rec(d);
    StereoFrame f;
    for (int k = 0; k < n; ++k) {
      l->release();
      r->release();
      ACT_CHECK(cap.latest_pair(f, 5.0).status == PairStatus::ok);
      ACT_CHECK(f.left_seq == static_cast<std::uint64_t>(k));
      det.set(truth[f.left_seq]);  // the stand-in detector: this frame's true keypoints
      pipe.process(f.left, f.right, T_WB, live[static_cast<std::size_t>(k)]);
      ACT_CHECK(rec.record(f) == RecordStatus::ok);
    }
    rec.close();
    ACT_CHECK(rec.stats().pairs_written == static_cast<std::uint64_t>(n));
  }
  RecordingSource src(d);
  StereoFrame f;
  int k = 0;
  while (src.latest_pair(f, 0).status == PairStatus::ok) {
    det.set(truth[f.left_seq]);
    pipe.process(f.left, f.right, T_WB, replayed[static_cast<std::size_t>(k++)]);
  }
  ACT_CHECK(k == n);
  bool same = true;
  int joints = 0;
  for (int i = 0; i < n; ++i) {
    const auto &a = live[static_cast<std::size_t>(i)], &b = replayed[static_cast<std::size_t>(i)];
    same &= a.status == b.status && a.world.valid == b.world.valid;
    for (int j = 0; j < kJointCount; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (!a.world.valid.test(ju)) continue;
      ++joints;
      same &= a.world.positions.col(j) == b.world.positions.col(j) && a.depth[ju].disparity == b.depth[ju].disparity;
    }
  }
  std::cout << "live vs replay: " << n << " frames, " << joints << " joints with a 3D position, identical: " << (same ? "yes" : "no") << "\n";
  ACT_CHECK(same);
  ACT_CHECK(joints >= 8 * n);
}

}  // namespace

int main() {
  enums_and_params();
  pairing_core();
  capture_pairs_in_order();
  slow_consumer_bounded();
  skew_drops_counted();
  stall_reported();
  disconnect_reported();
  sizes_checked();
  close_bounded();
  side_by_side();
  video_capture_backends();
  capture_requests();
  record_then_replay();
  recorder_failures();
  broken_recordings();
  replay_same_skeletons_as_live();
  fs::remove_all(fs::temp_directory_path() / ("act_stereo_source_" + std::to_string(::getpid())));
  return act::test::finish();
}
