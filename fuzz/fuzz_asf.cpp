// fuzz/fuzz_asf.cpp: libFuzzer harness of the ASF skeleton parser (act/mocap/asf.hpp), then
// what a caller does next with a skeleton that parses: the forward kinematics of one frame
// and, when the nine bones it needs are there, the 13-joint map.
//
// Contract: any input ends in a skeleton or an act::ParseError. Anything else (another
// exception, a crash, a hang, a sanitizer report, a broken invariant) is a finding.
#include <act/mocap/amc.hpp>
#include <act/mocap/asf.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

namespace {
void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_asf: invariant broken: %s\n", what);
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  act::mocap::AsfSkeleton s;
  try {
    s = act::mocap::parse_asf(text, "fuzz.asf");
  } catch (const act::ParseError&) {
    return 0;
  }
  // What a parsed skeleton promises (act/mocap/limits.hpp).
  const act::mocap::MocapLimits lim;
  require(!s.bones.empty() && s.bones.size() <= lim.max_joints, "1 <= bones <= max_joints");
  require(s.order.size() == s.bones.size(), "parent-first order covers every bone once");
  std::vector<char> placed(s.bones.size(), 0);
  for (int b : s.order) {
    const int p = s.bones[static_cast<std::size_t>(b)].parent;
    require(p < 0 || placed[static_cast<std::size_t>(p)], "parents before children");
    placed[static_cast<std::size_t>(b)] = 1;
  }
  require(s.length_unit >= lim.min_length_unit && s.length_unit <= lim.max_length_unit, "length unit in bounds");
  require(s.root_position.allFinite() && s.root_orientation.allFinite(), "finite root");
  for (const act::mocap::AsfBone& b : s.bones) {
    require(std::isfinite(b.length) && b.length * s.metres_per_unit() <= lim.max_bone_length_m, "bone length in bounds");
    require(b.axis.allFinite() && b.direction.allFinite(), "finite axis and direction");
  }
  act::mocap::AsfKinematics fk(s);
  std::vector<double> row(fk.layout().values_per_frame, 0.25);
  act::mocap::AsfPose pose;
  fk.compute(row.data(), pose);
  try {
    const act::mocap::AsfJointMap map(s);
    (void)map.map(pose);
  } catch (const act::ParseError&) {
    // a skeleton without the nine bones of the 13-joint map
  }
  return 0;
}
