// fuzz/fuzz_c3d.cpp: libFuzzer harness of the C3D reader (act/mocap/c3d.hpp), then what
// load_clip does next with a file that parses: the 13-joint map of CMU's marker set
// (act/mocap/c3d_markers.hpp, when the labels have it) and the resampling to 25 Hz.
//
// Contract: any input ends in a parsed file or an act::ParseError. Anything else (another
// exception, a crash, a hang, a sanitizer report, a broken invariant) is a finding.
#include <act/mocap/c3d.hpp>
#include <act/mocap/c3d_markers.hpp>
#include <act/mocap/resample.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace {
void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_c3d: invariant broken: %s\n", what);
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const act::mocap::MocapLimits lim;
  act::mocap::C3dFile f;
  try {
    f = act::mocap::parse_c3d(bytes, "fuzz.c3d", lim);
  } catch (const act::ParseError&) {
    return 0;
  }
  require(f.frames >= 1 && f.frames <= lim.max_frames, "1 <= frames <= max_frames");
  require(f.points() >= 1 && f.xyz.size() == f.frames * f.points() * 3 && f.valid.size() == f.frames * f.points(),
          "xyz = frames x points x 3, valid = frames x points");
  require(f.rate_hz >= act::mocap::kMinClipRateHz && f.rate_hz <= act::mocap::kMaxClipRateHz, "rate in bounds");
  for (std::size_t i = 0; i < f.frames * f.points(); ++i)
    if (f.valid[i] != 0)
      require(std::isfinite(f.xyz[3 * i]) && std::isfinite(f.xyz[3 * i + 1]) && std::isfinite(f.xyz[3 * i + 2]),
              "seen points are finite");
  act::SkeletonSequence<double> seq;
  try {
    seq = act::mocap::c3d_to_sequence(f, "fuzz.c3d");
  } catch (const act::ParseError&) {
    return 0;  // labels without CMU's marker set, or an up axis act does not read
  }
  require(seq.size() == f.frames, "one skeleton per frame");
  (void)act::mocap::resample(seq, 25.0);
  return 0;
}
