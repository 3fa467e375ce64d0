// fuzz/fuzz_amc.cpp: libFuzzer harness of the AMC motion parser (act/mocap/amc.hpp), against a
// fixed skeleton with CMU's 31 bones and their dof (subject 02's layout, no limits), then
// the forward kinematics, the 13-joint map and the resampling to 25 Hz of what parses.
// The seeds (fuzz/corpus/amc/) are the first frames of CMU clips, which share this layout.
//
// Contract: any input ends in a parsed motion or an act::ParseError. Anything else (another
// exception, a crash, a sanitizer report, a broken invariant) is a finding.
#include <act/mocap/amc.hpp>
#include <act/mocap/asf.hpp>
#include <act/mocap/resample.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace {

constexpr const char* kSkeleton = R"asf(:version 1.10
:name VICON
:units
  mass 1.0
  length 0.45
  angle deg
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
    name lhipjoint
    direction 0.655637 -0.713449 0.247245
    length 2.52691
    axis 0 0 0  XYZ
  end
  begin
    name lfemur
    direction 0.34202 -0.939693 0
    length 7.59371
    axis 0 0 20  XYZ
    dof rx ry rz
  end
  begin
    name ltibia
    direction 0.34202 -0.939693 0
    length 7.28717
    axis 0 0 20   XYZ
    dof rx
  end
  begin
    name lfoot
    direction 0.0886837 -0.243657 0.965798
    length 2.2218
    axis -90 7.62852e-016 20   XYZ
    dof rx rz
  end
  begin
    name ltoes
    direction 1.53547e-011 -4.22004e-011 1
    length 1.11249
    axis -90 7.62852e-016 20   XYZ
    dof rx
  end
  begin
    name rhipjoint
    direction -0.645062 -0.722004 0.250209
    length 2.49697
    axis 0 0 0  XYZ
  end
  begin
    name rfemur
    direction -0.34202 -0.939693 0
    length 7.58734
    axis 0 0 -20   XYZ
    dof rx ry rz
  end
  begin
    name rtibia
    direction -0.34202 -0.939693 0
    length 7.21538
    axis 0 0 -20   XYZ
    dof rx
 end
 begin
    name rfoot
    direction -0.102907 -0.282735 0.953662
    length 2.23735
    axis -90 -7.62852e-016 -20   XYZ
    dof rx rz
  end
  begin
    name rtoes
    direction -1.5354e-011 -4.21751e-011 1
    length 1.11569
    axis -90 -7.62852e-016 -20   XYZ
    dof rx
  end
  begin
    name lowerback
    direction 0.00952301 0.997604 -0.0685217
    length 2.05943
    axis 0 0 0   XYZ
    dof rx ry rz
  end
  begin
    name upperback
    direction 0.00494399 0.999577 -0.0286701
    length 2.06523
    axis 0 0 0   XYZ
    dof rx ry rz
  end
  begin
    name thorax
    direction 0.000729686 0.999992 0.00388603
    length 2.06807
    axis 0 0 0   XYZ
    dof rx ry rz
  end
  begin
    name lowerneck
    direction 0.00452882 0.995459 0.0950816
    length 1.57426
    axis 0 0 0   XYZ
    dof rx ry rz
  end
  begin
    name upperneck
    direction 0.021922 0.997711 -0.0639762
    length 1.56399
    axis 0 0 0   XYZ
    dof rx ry rz
  end
  begin
    name head
    direction 0.008024 0.999444 -0.0323691
    length 1.6265
    axis 0 0 0   XYZ
    dof rx ry rz
  end
  begin
    name lclavicle
    direction 0.967826 0.247107 -0.0474446
    length 3.6598
    axis 0 0 0   XYZ
    dof ry rz
  end
  begin
    name lhumerus
    direction 1 -4.48971e-011 -2.90544e-027
    length 4.86513
    axis 180 -30 -90   XYZ
    dof rx ry rz
  end
  begin
    name lradius
    direction 1 -4.48958e-011 1.79638e-026
    length 3.35554
    axis 180 -30 -90   XYZ
    dof rx
  end
  begin
    name lwrist
    direction 1 -4.48952e-011 3.34345e-026
    length 1.67777
    axis -2.22354e-014 90 90   XYZ
    dof ry
 end
  begin
    name lhand
    direction 1 -4.49055e-011 6.6869e-026
    length 0.661175
    axis -4.26681e-014 90 90   XYZ
    dof rx rz
  end
  begin
    name lfingers
    direction 1 -4.48731e-011 1.33738e-025
    length 0.533057
    axis -8.53362e-014 90 90   XYZ
    dof rx
  end
  begin
    name lthumb
    direction 0.707107 -6.35005e-011 0.707107
    length 0.765366
    axis -90 45 2.85299e-015   XYZ
    dof rx rz
  end
  begin
    name rclavicle
    direction -0.973174 0.211421 -0.0907389
    length 3.59444
    axis 0 0 0   XYZ
    dof ry rz
  end
  begin
    name rhumerus
    direction -1 -4.48964e-011 1.56311e-027
    length 5.02649
    axis 180 30 90   XYZ
    dof rx ry rz
  end
  begin
    name rradius
    direction -1 -4.48948e-011 2.01724e-026
    length 3.36431
    axis 180 30 90   XYZ
    dof rx
  end
  begin
    name rwrist
    direction -1 -4.49008e-011 3.34345e-026
    length 1.68216
    axis -2.22354e-014 -90 -90   XYZ
    dof ry
  end
  begin
    name rhand
    direction -1 -4.49013e-011 6.6869e-026
    length 0.730406
    axis -4.26681e-014 -90 -90   XYZ
    dof rx rz
  end
  begin
    name rfingers
    direction -1 -4.48867e-011 1.33738e-025
    length 0.588872
    axis -8.53362e-014 -90 -90   XYZ
    dof rx
  end
  begin
    name rthumb
    direction -0.707107 -6.34907e-011 0.707107
    length 0.845506
    axis -90 -45 -2.85299e-015   XYZ
    dof rx rz
  end
:hierarchy
  begin
    root lhipjoint rhipjoint lowerback
    lhipjoint lfemur
    lfemur ltibia
    ltibia lfoot
    lfoot ltoes
    rhipjoint rfemur
    rfemur rtibia
    rtibia rfoot
    rfoot rtoes
    lowerback upperback
    upperback thorax
    thorax lowerneck lclavicle rclavicle
    lowerneck upperneck
    upperneck head
    lclavicle lhumerus
    lhumerus lradius
    lradius lwrist
    lwrist lhand lthumb
    lhand lfingers
    rclavicle rhumerus
    rhumerus rradius
    rradius rwrist
    rwrist rhand rthumb
    rhand rfingers
  end
)asf";

const act::mocap::AsfSkeleton& skeleton() {
  static const act::mocap::AsfSkeleton s = act::mocap::parse_asf(kSkeleton, "fuzz_amc_skeleton.asf");
  return s;
}

void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_amc: invariant broken: %s\n", what);
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const act::mocap::AsfSkeleton& s = skeleton();
  act::mocap::AmcMotion m;
  try {
    m = act::mocap::parse_amc(text, "fuzz.amc", s);
  } catch (const act::ParseError&) {
    return 0;
  }
  const act::mocap::MocapLimits lim;
  require(m.frames() >= 1 && m.frames() <= lim.max_frames, "1 <= frames <= max_frames");
  require(m.values.size() == m.frames() * m.values_per_frame, "values = frames x values per frame");
  for (std::size_t i = 0; i < m.frames(); ++i)
    for (std::size_t k = 0; k < s.root_order.size(); ++k)
      if (!act::mocap::is_rotation(s.root_order[k])) require(!(std::abs(m.row(i)[k]) > lim.max_translation), "bounded translations");
  const act::SkeletonSequence<double> seq = act::mocap::amc_to_sequence(s, m, 120.0);
  require(seq.size() == m.frames(), "one skeleton per frame");
  (void)act::mocap::resample(seq, 25.0);
  return 0;
}
