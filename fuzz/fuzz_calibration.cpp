// fuzz/fuzz_calibration.cpp: libFuzzer harness of the stereo calibration reader
// (act/perception/stereo_camera.hpp, parse_stereo_calibration, and calibration_file.hpp: the
// OpenCV FileStorage YAML, XML and JSON act reads), then the rectification of a calibration
// that parses, when its image is small enough to keep an execution fast. (Its first runs,
// through cv::FileStorage, found OpenCV's parser hanging and throwing std::length_error:
// fuzz/regressions/calibration/; act reads the text itself since.)
//
// Contract: any input ends in a calibration or an act::ParseError (act::InvalidParameter from
// the rectification, for a rig whose right camera is not on the right). Anything else (another
// exception, cv::Exception included, a crash, a sanitizer report, a broken invariant) is a finding.
// fuzz-needs: act::perception
#include <act/perception/stereo_camera.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {
void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_calibration: invariant broken: %s\n", what);
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  act::perception::StereoCalibration c;
  try {
    c = act::perception::parse_stereo_calibration(text, "fuzz.yml");
  } catch (const act::ParseError&) {
    return 0;
  }
  using namespace act::perception;
  require(c.image_size.width >= 1 && c.image_size.width <= kMaxCalibrationImageSide && c.image_size.height >= 1 &&
              c.image_size.height <= kMaxCalibrationImageSide,
          "image size in bounds");
  require(cv::checkRange(cv::Mat(c.K1)) && cv::checkRange(cv::Mat(c.K2)) && cv::checkRange(c.D1) && cv::checkRange(c.D2) &&
              cv::checkRange(cv::Mat(c.R)) && cv::checkRange(cv::Mat(c.T)),
          "finite matrices");
  const double b = cv::norm(c.T);
  require(b > kMinBaselineM && b < kMaxBaselineM, "plausible baseline");
  if (c.image_size.area() <= 64 * 64) {
    try {
      (void)StereoCamera::from_calibration(c);
    } catch (const act::InvalidParameter&) {
    }
  }
  return 0;
}
