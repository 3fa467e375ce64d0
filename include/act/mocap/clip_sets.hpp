// act/mocap/clip_sets.hpp: the paper's slow / fast motion split (Sec. V, the
// evaluation of prediction and planning on slow and fast motions) as CMU clip names
// in ACT_MOCAP_DIR (see its SOURCES.md for what each clip is).
//
// Slow: walks, a martial-arts walk (135_06, the stand-in for the paper's tai chi:
// no CMU tai chi clip was found), stylised walks and a zombie walk. Fast: dances and
// runs. Held out: the shared clips in neither set. File names are without directory.
#pragma once

#include <array>
#include <string_view>

namespace act::mocap {

inline constexpr std::array<std::string_view, 10> kSlowClips = {
    "02_01.amc", "05_01.amc", "07_01.amc", "07_05.amc", "35_01.amc",
    "35_02.amc", "135_06.amc", "120_09.amc", "120_11.amc", "zombie.amc"};

inline constexpr std::array<std::string_view, 15> kFastClips = {
    "05_02.amc",     "05_10.amc",       "05_12.amc",       "pirouette.amc", "60_01.amc",
    "61_01.amc",     "131_04.amc",      "charleston1.amc", "charleston2.amc", "lambada.amc",
    "02_03.amc",     "09_01.amc",       "09_06.amc",       "35_17.amc",     "35_18.amc"};

/// The shared clips in neither set, on which no planning idea was tuned (docs/results.md,
/// "Held out"): start - walk - stop, a backflip, and two C3D files of raw markers.
inline constexpr std::array<std::string_view, 4> kHeldOutClips = {"131_01.bvh", "backflip.amc", "135_02.c3d", "85_02.c3d"};

/// The plain walks (root speed 0.3 - 2 m/s) and the runs (2.5 - 5 m/s) of the sets above.
inline constexpr std::array<std::string_view, 6> kWalkClips = {"02_01.amc", "05_01.amc", "07_01.amc",
                                                               "07_05.amc", "35_01.amc", "35_02.amc"};
inline constexpr std::array<std::string_view, 5> kRunClips = {"02_03.amc", "09_01.amc", "09_06.amc", "35_17.amc",
                                                              "35_18.amc"};

}  // namespace act::mocap
