// fuzz/fuzz_bvh.cpp: libFuzzer harness of the BVH parser (act/mocap/bvh.hpp), then what
// load_clip does next with a file that parses: the joint map (when the names fit a family),
// the forward kinematics of every frame and the resampling to 25 Hz.
//
// Contract: any input ends in a parsed file or an act::ParseError. Anything else (another
// exception, a crash, a hang, a sanitizer report, a broken invariant) is a finding.
#include <act/mocap/bvh.hpp>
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
    std::fprintf(stderr, "fuzz_bvh: invariant broken: %s\n", what);
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  act::mocap::BvhFile f;
  try {
    f = act::mocap::parse_bvh(text, "fuzz.bvh");
  } catch (const act::ParseError&) {
    return 0;
  }
  const act::mocap::MocapLimits lim;
  require(!f.joints.empty() && f.joints.size() <= lim.max_joints, "1 <= joints <= max_joints");
  require(f.frames() >= 1 && f.frames() <= lim.max_frames, "1 <= frames <= max_frames");
  require(f.values.size() == f.frames() * f.channel_count, "values = frames x channels");
  require(f.frame_time >= lim.min_frame_time_s && f.frame_time <= lim.max_frame_time_s, "frame time in bounds");
  for (std::size_t i = 0; i < f.joints.size(); ++i) {
    require(f.joints[i].parent < static_cast<int>(i), "parents before children");
    require(f.joints[i].offset.allFinite() && f.joints[i].end_offset.allFinite(), "finite offsets");
  }
  act::SkeletonSequence<double> seq;
  try {
    seq = act::mocap::bvh_to_sequence(f);
  } catch (const act::ParseError&) {
    return 0;  // joint names that no family maps
  }
  require(seq.size() == f.frames(), "one skeleton per frame");
  (void)act::mocap::resample(seq, 25.0);
  return 0;
}
