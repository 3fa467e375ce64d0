// act/perception/camera_backend.hpp: one camera as StereoCapture's capture threads see it
// (issue 12 item 1): a blocking read of the next frame with the device's timestamp, and a
// reopen after a failure. CameraBackend is the seam where tests inject a scripted camera (stall,
// disconnect, skew, odd sizes); VideoCaptureBackend is the real one, over cv::VideoCapture:
// a V4L2 device by index or path, a GStreamer pipeline, or a video file / image sequence.
//
// Device timestamps (CAP_PROP_POS_MSEC after each read, in seconds here), by OpenCV backend:
//  - V4L2: the driver's buffer timestamp (struct v4l2_buffer.timestamp). UVC and most capture
//    drivers stamp it on CLOCK_MONOTONIC (V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) at the end of
//    the frame's transfer, i.e. on the steady clock's time base on Linux: directly comparable
//    to the capture times, and earlier than them by the dequeue latency.
//  - FFMPEG (files, RTSP/HTTP streams): the decoded frame's presentation time in the stream
//    (0 at the stream's start), not a wall or steady time.
//  - GStreamer: the pipeline's position (stream time); OpenCV itself warns it may be
//    unreliable (opencv/opencv#19025). Not on the steady clock.
//  - CV_IMAGES (printf patterns) and the rest: none, NaN.
// A stalled V4L2 device blocks cv::VideoCapture::read for OpenCV's select timeout (environment
// OPENCV_VIDEOIO_V4L_SELECT_TIMEOUT, 10 s by default) and then fails; StereoCapture reports the
// camera stalled after its own stall timeout meanwhile, without waiting for the read.
//
// Allocation (what cv::VideoCapture::read does with the Mat it is given, OpenCV 4.6): the
// FFMPEG and CV_IMAGES backends write into it, reusing its buffer when size and type match
// (tests/perception/test_perception_stereo_source.cpp checks that the data pointer stays put).
// V4L2 and GStreamer convert or copy the driver's / appsink's buffer into it; whether they
// reuse it could not be checked here (no camera, no appsink plugin on this machine), and V4L2
// MJPEG devices decode every frame with libjpeg. The decoders' own working memory (libavcodec
// frames, GStreamer buffer pools, libjpeg) is theirs. StereoCapture adds no allocation of its
// own per frame: it swaps Mat headers between four buffers per camera.
#pragma once

#include <act/core/error.hpp>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace act::perception {

/// What a blocking read gave.
enum class ReadStatus {
  ok,      ///< a frame (possibly empty: StereoCapture counts that as DropReason::empty_frame)
  failed,  ///< the device failed (unplugged, driver or pipeline error): the camera is disconnected
  ended,   ///< a finite input has no more frames
};

constexpr std::string_view to_string(ReadStatus s) noexcept {
  switch (s) {
    case ReadStatus::ok: return "ok";
    case ReadStatus::failed: return "failed";
    case ReadStatus::ended: return "ended";
  }
  return "unknown";
}

/// One camera. Only its capture thread calls read() and reopen(); interrupt() may come from
/// another thread.
class CameraBackend {
 public:
  virtual ~CameraBackend() = default;
  /// Blocks until the next frame. Writes it into `frame` (reusing the buffer where the
  /// backend can) and the device's timestamp in seconds, NaN when it has none.
  virtual ReadStatus read(cv::Mat& frame, double& device_time_s) noexcept = 0;
  /// After a failed read: tries to open the device again (true: frames may follow).
  virtual bool reopen() noexcept { return false; }
  /// Asks a read blocked in the capture thread to return soon (best effort: a
  /// cv::VideoCapture read cannot be interrupted; StereoCapture::close bounds the wait).
  virtual void interrupt() noexcept {}
  /// The frame size announced at open (0x0 when unknown): StereoCapture refuses a pair of
  /// cameras announcing different sizes at open.
  virtual cv::Size frame_size() const noexcept { return {}; }
  /// For messages: the device, pipeline or file.
  virtual const std::string& name() const noexcept = 0;
  /// What the open noted without failing (requests ignored or refused; VideoCaptureParams).
  virtual std::vector<std::string> warnings() const { return {}; }
};

/// Whether this OpenCV was built with GStreamer (cv::getBuildInformation(): "GStreamer: YES").
inline bool gstreamer_available() { return cv::videoio_registry::hasBackend(cv::CAP_GSTREAMER); }

/// Which camera, from a command-line word (act_onboard --cameras, act_perceive).
struct CameraSpec {
  enum class Kind {
    v4l2_index,  ///< "0", "1": /dev/videoN through V4L2
    v4l2_path,   ///< "/dev/video0", "/dev/v4l/by-id/...": a device path through V4L2
    gstreamer,   ///< "gst:<pipeline ending in appsink>"
    file,        ///< anything else: a video file or a printf image pattern (finite: it ends)
  };
  Kind kind = Kind::v4l2_index;
  int index = 0;
  std::string text;  ///< the path, pipeline or file

  /// Reads "N", "/dev/...", "gst:PIPELINE" or a file path. Throws act::InvalidParameter
  /// naming `field` for an empty word or an empty pipeline.
  static CameraSpec parse(const std::string& word, const std::string& field = "camera") {
    CameraSpec s;
    if (word.empty()) throw InvalidParameter(field, "empty camera: give an index (0), a device (/dev/video0), gst:PIPELINE or a file");
    if (word.find_first_not_of("0123456789") == std::string::npos && word.size() <= 3) {
      s.kind = Kind::v4l2_index;
      s.index = std::stoi(word);
      s.text = "/dev/video" + word;
    } else if (word.rfind("gst:", 0) == 0) {
      s.kind = Kind::gstreamer;
      s.text = word.substr(4);
      if (s.text.find_first_not_of(" \t") == std::string::npos) throw InvalidParameter(field, "empty GStreamer pipeline after 'gst:'");
    } else if (word.rfind("/dev/", 0) == 0) {
      s.kind = Kind::v4l2_path;
      s.text = word;
    } else {
      s.kind = Kind::file;
      s.text = word;
    }
    return s;
  }
  std::string describe() const {
    switch (kind) {
      case Kind::v4l2_index: return "V4L2 camera " + std::to_string(index) + " (" + text + ")";
      case Kind::v4l2_path: return "V4L2 camera " + text;
      case Kind::gstreamer: return "GStreamer pipeline '" + text + "'";
      case Kind::file: return text;
    }
    return text;
  }
};

/// Requests made to a device at open (0 / empty: the device's default), applied to V4L2
/// devices with cv::VideoCapture::set after opening, in the order V4L2 wants them (pixel
/// format, size, then rate: a format has its own sizes, a size its own rates), and read back
/// with get(). A property the device refuses (set() fails, or get() gives another value; the
/// rate within 1 %) is an act::ParseError naming the camera, the property, what was asked and
/// what it gives, or with `strict` off a warning in VideoCaptureBackend::warnings() (the
/// camera runs with what it gives). A GStreamer pipeline says these in its caps
/// (`video/x-raw,width=752,height=480,framerate=25/1,format=GRAY8`); video files and image
/// sequences have their own: for those the requests are ignored, with a warning.
/// Live cameras are untested on hardware in this project (no camera on the build machine):
/// what is tested is the parsing, the validation, the readback comparison and its messages.
struct VideoCaptureParams {
  int width = 0, height = 0;  ///< px; the paper's cameras: 752 x 480
  double fps = 0;             ///< frames per second; the paper: 25
  std::string fourcc;         ///< pixel format, 4 printable characters ("GREY", "YUYV", "MJPG")
  int buffer_size = 1;        ///< driver queue length (CAP_PROP_BUFFERSIZE); 1: the latest frame, 0: default
  bool strict = true;         ///< a refused request is an error (false: a warning)

  void validate() const {
    if (width < 0 || width > 16384) throw InvalidParameter("VideoCaptureParams.width", "in 0..16384 px (0: default)");
    if (height < 0 || height > 16384) throw InvalidParameter("VideoCaptureParams.height", "in 0..16384 px (0: default)");
    if (!(fps >= 0 && fps <= 1000)) throw InvalidParameter("VideoCaptureParams.fps", "in 0..1000 (0: default)");
    if (!fourcc.empty() && fourcc.size() != 4) throw InvalidParameter("VideoCaptureParams.fourcc", "4 characters, e.g. YUYV");
    for (char c : fourcc)
      if (c < 0x20 || c > 0x7e) throw InvalidParameter("VideoCaptureParams.fourcc", "printable ASCII characters, e.g. YUYV");
    if (buffer_size < 0 || buffer_size > 32) throw InvalidParameter("VideoCaptureParams.buffer_size", "in 0..32 (0: default)");
  }
  /// Whether any of size, rate or pixel format is asked for.
  bool any_format_request() const noexcept { return width > 0 || height > 0 || fps > 0 || !fourcc.empty(); }
};

/// "WxH" (e.g. "752x480", positive integers up to 16384) as a size; act::InvalidParameter
/// naming `field` otherwise.
inline cv::Size parse_frame_size(const std::string& text, const std::string& field = "size") {
  const std::size_t x = text.find_first_of("xX");
  const auto number = [&](const std::string& t) {
    if (t.empty() || t.size() > 5 || t.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::stoi(t);
  };
  const int w = x == std::string::npos ? -1 : number(text.substr(0, x));
  const int h = x == std::string::npos ? -1 : number(text.substr(x + 1));
  if (w < 1 || h < 1 || w > 16384 || h > 16384)
    throw InvalidParameter(field, "expects WIDTHxHEIGHT in px, each 1..16384 (e.g. 752x480), got '" + text + "'");
  return {w, h};
}

/// The four characters of a CAP_PROP_FOURCC value ("" for 0 or a non-printable code).
inline std::string fourcc_text(double code) {
  if (!(code > 0) || !(code < 4294967296.0)) return {};
  const auto c = static_cast<std::uint32_t>(code);
  std::string s(4, ' ');
  for (int i = 0; i < 4; ++i) {
    s[static_cast<std::size_t>(i)] = static_cast<char>((c >> (8 * i)) & 0xff);
    if (s[static_cast<std::size_t>(i)] < 0x20 || s[static_cast<std::size_t>(i)] > 0x7e) return {};
  }
  return s;
}

/// What a device says it gives after the requests (cv::VideoCapture::get), and which set()
/// calls it accepted.
struct CaptureReadback {
  int width = 0, height = 0;
  double fps = 0;
  std::string fourcc;  ///< "" when unknown
  bool width_set = true, height_set = true, fps_set = true, fourcc_set = true;
};

/// The requests of `asked` that `got` does not honour, one message each naming the camera,
/// the property, what was asked and what the device gives (empty: all honoured).
inline std::vector<std::string> refused_requests(const std::string& camera, const VideoCaptureParams& asked,
                                                 const CaptureReadback& got) {
  std::vector<std::string> out;
  const auto refused = [&](const char* prop, const std::string& want, const std::string& gives, bool set_ok) {
    out.push_back(camera + ": the camera refuses " + prop + " " + want + (set_ok ? "" : " (set() failed)") + ": it gives " +
                  (gives.empty() ? std::string("an unknown value") : gives));
  };
  const auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  if (!asked.fourcc.empty() && (!got.fourcc_set || got.fourcc != asked.fourcc))
    refused("pixel format (fourcc)", asked.fourcc, got.fourcc, got.fourcc_set);
  if (asked.width > 0 && (!got.width_set || got.width != asked.width))
    refused("width", std::to_string(asked.width) + " px", got.width > 0 ? std::to_string(got.width) + " px" : "", got.width_set);
  if (asked.height > 0 && (!got.height_set || got.height != asked.height))
    refused("height", std::to_string(asked.height) + " px", got.height > 0 ? std::to_string(got.height) + " px" : "", got.height_set);
  if (asked.fps > 0 && (!got.fps_set || !(std::abs(got.fps - asked.fps) <= 0.01 * asked.fps)))
    refused("frame rate", num(asked.fps) + " fps", got.fps > 0 ? num(got.fps) + " fps" : "", got.fps_set);
  return out;
}

/// A camera through cv::VideoCapture.
class VideoCaptureBackend final : public CameraBackend {
 public:
  /// Opens it; act::ParseError naming the device when it cannot, act::InvalidParameter for a
  /// GStreamer pipeline when this OpenCV has no GStreamer.
  explicit VideoCaptureBackend(CameraSpec spec, VideoCaptureParams params = {})
      : spec_(std::move(spec)), params_(std::move(params)), name_(spec_.describe()) {
    params_.validate();
    if (spec_.kind == CameraSpec::Kind::gstreamer && !gstreamer_available())
      throw InvalidParameter("camera", name_ + ": this OpenCV was built without GStreamer (cv::getBuildInformation() "
                                       "says 'GStreamer: NO'); use a V4L2 device or rebuild OpenCV with GStreamer");
    if (spec_.kind == CameraSpec::Kind::file && spec_.text.find('%') == std::string::npos &&
        !std::filesystem::is_regular_file(spec_.text))
      throw ParseError(spec_.text, 0, "no such video file (nor a device /dev/..., an index or gst:PIPELINE)");
    if (params_.any_format_request() && !is_v4l2())
      warnings_.push_back(name_ + ": the size / frame rate / pixel format requests are ignored: " +
                          (spec_.kind == CameraSpec::Kind::gstreamer
                               ? "a GStreamer pipeline says them in its caps (video/x-raw,width=W,height=H,framerate=N/1,format=F)"
                               : "a video file or image sequence has its own"));
    if (!open())
      throw ParseError(name_, 0, std::string("cannot open") +
                                     (spec_.kind == CameraSpec::Kind::gstreamer
                                          ? " (the pipeline must parse and end in appsink; GST_DEBUG=3 shows why not)"
                                          : spec_.kind == CameraSpec::Kind::file ? " as a video or image sequence"
                                                                                  : " (no such device, busy, or no permission)"));
    if (is_v4l2()) {
      std::vector<std::string> refused = refused_requests(name_, params_, applied_);
      if (!refused.empty() && params_.strict) {
        std::string msg;
        for (const std::string& r : refused) msg += (msg.empty() ? "" : "; ") + r.substr(name_.size() + 2);
        throw ParseError(name_, 0, msg + " (v4l2-ctl --device " + spec_.text +
                                       " --list-formats-ext lists what it can; 0 / no option: its default)");
      }
      for (std::string& r : refused) warnings_.push_back(std::move(r));
    }
    const std::string backend = cap_.getBackendName();
    has_device_time_ = backend == "V4L2" || backend == "FFMPEG" || backend == "GSTREAMER";
    size_ = cv::Size(static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_WIDTH)), static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_HEIGHT)));
    if (size_.width <= 0 || size_.height <= 0) size_ = {};
  }

  ReadStatus read(cv::Mat& frame, double& device_time_s) noexcept override {
    device_time_s = std::numeric_limits<double>::quiet_NaN();
    try {
      if (!cap_.isOpened()) return ReadStatus::failed;
      if (!cap_.read(frame)) return spec_.kind == CameraSpec::Kind::file ? ReadStatus::ended : ReadStatus::failed;
      if (has_device_time_) {
        const double ms = cap_.get(cv::CAP_PROP_POS_MSEC);
        if (std::isfinite(ms) && ms >= 0) device_time_s = ms * 1e-3;
      }
      return ReadStatus::ok;
    } catch (...) {  // cv::Exception from a backend (decoder, conversion)
      return ReadStatus::failed;
    }
  }

  bool reopen() noexcept override {
    if (spec_.kind == CameraSpec::Kind::file) return false;
    try {
      cap_.release();
      if (!open()) return false;
      // A device that came back with other settings (another camera on the same path) is
      // not the one the calibration is for: with strict requests it stays disconnected.
      if (is_v4l2() && params_.strict && !refused_requests(name_, params_, applied_).empty()) {
        cap_.release();
        return false;
      }
      return true;
    } catch (...) {
      return false;
    }
  }

  cv::Size frame_size() const noexcept override { return size_; }
  const std::string& name() const noexcept override { return name_; }
  /// OpenCV's name of the backend in use ("V4L2", "FFMPEG", "GSTREAMER", "CV_IMAGES").
  std::string backend_name() const { return cap_.getBackendName(); }
  bool has_device_time() const noexcept { return has_device_time_; }
  /// Requests ignored (files, pipelines) or, with VideoCaptureParams::strict off, refused.
  std::vector<std::string> warnings() const override { return warnings_; }
  /// What the device said it gives after the requests (V4L2 only; all zero otherwise).
  const CaptureReadback& readback() const noexcept { return applied_; }

 private:
  bool is_v4l2() const noexcept {
    return spec_.kind == CameraSpec::Kind::v4l2_index || spec_.kind == CameraSpec::Kind::v4l2_path;
  }

  /// Opens the device; V4L2: then applies the requests and reads them back into applied_
  /// (the caller compares; a reopen after a disconnect applies them again).
  bool open() {
    switch (spec_.kind) {
      case CameraSpec::Kind::v4l2_index: cap_.open(spec_.index, cv::CAP_V4L2); break;
      case CameraSpec::Kind::v4l2_path: cap_.open(spec_.text, cv::CAP_V4L2); break;
      case CameraSpec::Kind::gstreamer: cap_.open(spec_.text, cv::CAP_GSTREAMER); break;
      case CameraSpec::Kind::file:  // a printf pattern is an image sequence (FFMPEG would read it too, with made-up times)
        cap_.open(spec_.text, spec_.text.find('%') != std::string::npos ? cv::CAP_IMAGES : cv::CAP_ANY);
        break;
    }
    if (!cap_.isOpened()) return false;
    if (is_v4l2()) {
      CaptureReadback& a = applied_;
      a = {};
      const VideoCaptureParams& v = params_;
      if (!v.fourcc.empty())
        a.fourcc_set = cap_.set(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc(v.fourcc[0], v.fourcc[1], v.fourcc[2], v.fourcc[3]));
      if (v.width > 0) a.width_set = cap_.set(cv::CAP_PROP_FRAME_WIDTH, v.width);
      if (v.height > 0) a.height_set = cap_.set(cv::CAP_PROP_FRAME_HEIGHT, v.height);
      if (v.fps > 0) a.fps_set = cap_.set(cv::CAP_PROP_FPS, v.fps);
      a.fourcc = fourcc_text(cap_.get(cv::CAP_PROP_FOURCC));
      a.width = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_WIDTH));
      a.height = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_HEIGHT));
      a.fps = cap_.get(cv::CAP_PROP_FPS);
      if (params_.buffer_size > 0) cap_.set(cv::CAP_PROP_BUFFERSIZE, params_.buffer_size);  // not every driver supports it
    } else if (spec_.kind == CameraSpec::Kind::gstreamer && params_.buffer_size > 0) {
      cap_.set(cv::CAP_PROP_BUFFERSIZE, params_.buffer_size);
    }
    return true;
  }

  CameraSpec spec_;
  VideoCaptureParams params_;
  std::string name_;
  cv::VideoCapture cap_;
  bool has_device_time_ = false;
  cv::Size size_;
  CaptureReadback applied_;
  std::vector<std::string> warnings_;
};

}  // namespace act::perception
