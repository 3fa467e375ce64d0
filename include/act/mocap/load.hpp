// act/mocap/load.hpp: one call from a clip file to act's 13-joint sequence in W
// (ENU, z up, metres, seconds from 0), at the clip's native rate.
//
//   .amc  Acclaim motion; its skeleton is LoadParams::asf, or found next to it by
//         the CMU naming rule: NN_MM.amc -> NN.asf, name.amc / nameK.amc -> name.asf
//         (charleston1.amc -> charleston.asf). AMC files do not store a rate; CMU
//         captures at 120 Hz (mocap.cs.cmu.edu/info.php), the default amc_rate_hz.
//   .bvh  Biovision hierarchy; rate = 1 / Frame Time; skeleton family from the joint
//         names (act/mocap/bvh.hpp).
//   .c3d  raw marker trajectories (act/mocap/c3d.hpp) with CMU's plug-in-gait marker set,
//         mapped to the joints by act/mocap/c3d_markers.hpp; rate = POINT:RATE.
// Throws ParseError (file, line, what was expected) for anything it cannot read.
#pragma once

#include <act/core/error.hpp>
#include <act/core/skeleton.hpp>
#include <act/mocap/amc.hpp>
#include <act/mocap/asf.hpp>
#include <act/mocap/bvh.hpp>
#include <act/mocap/c3d.hpp>
#include <act/mocap/c3d_markers.hpp>
#include <act/mocap/joint_mapping.hpp>
#include <act/mocap/limits.hpp>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <string_view>
#include <string>
#include <system_error>
#include <vector>

namespace act::mocap {

struct LoadParams {
  std::filesystem::path asf;    ///< skeleton of an .amc; empty = found by the CMU naming rule
  double amc_rate_hz = 120;     ///< AMC frame rate (CMU's capture rate)
  double bvh_metres_per_unit = 0;  ///< BVH length unit; <= 0 = the skeleton family's (bvh.hpp)
  NoseModel nose{};             ///< nose offset from the head end (ASF/AMC, cgspeed BVH; the template uses its eyes)
  MocapLimits limits{};         ///< file size, joints, frames and physical bounds (act/mocap/limits.hpp)
  C3dMarkerParams c3d{};        ///< where the joints lie relative to a C3D file's markers

  void validate() const {
    if (!(amc_rate_hz >= kMinClipRateHz && amc_rate_hz <= kMaxClipRateHz))
      throw InvalidParameter("LoadParams::amc_rate_hz", "must be in [1, 10000] Hz");
    if (!std::isfinite(bvh_metres_per_unit) || bvh_metres_per_unit > 1e3)
      throw InvalidParameter("LoadParams::bvh_metres_per_unit", "must be finite and <= 1000 (<= 0: the family's unit)");
    limits.validate();
    c3d.validate();
  }
};

enum class ClipFormat { amc, bvh, c3d };

constexpr std::string_view to_string(ClipFormat f) noexcept {
  return f == ClipFormat::amc ? "amc" : f == ClipFormat::bvh ? "bvh" : "c3d";
}

namespace detail {
inline std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}
}  // namespace detail

/// The format a file name says; ParseError for any other extension.
inline ClipFormat clip_format(const std::filesystem::path& file) {
  const std::string e = detail::lower_extension(file);
  if (e == ".amc") return ClipFormat::amc;
  if (e == ".bvh") return ClipFormat::bvh;
  if (e == ".c3d") return ClipFormat::c3d;
  throw ParseError(file.string(), 0, "unknown clip format '" + e + "': expected .amc (with its .asf), .bvh or .c3d");
}

/// The ASF candidates for an AMC by the CMU naming rule, most specific first:
/// "NN_MM.amc" -> "NN.asf"; "nameK.amc" -> "nameK.asf", then "name.asf" (digits stripped).
inline std::vector<std::filesystem::path> asf_candidates(const std::filesystem::path& amc) {
  std::vector<std::filesystem::path> out;
  const std::filesystem::path dir = amc.parent_path();
  const std::string stem = amc.stem().string();
  const auto us = stem.find('_');
  if (us != std::string::npos && us > 0) out.push_back(dir / (stem.substr(0, us) + ".asf"));
  out.push_back(dir / (stem + ".asf"));
  std::string s = stem;
  while (!s.empty() && std::isdigit(static_cast<unsigned char>(s.back()))) s.pop_back();
  if (!s.empty() && s != stem && s.back() != '_') out.push_back(dir / (s + ".asf"));
  return out;
}

/// The ASF to use for an AMC (LoadParams::asf or the naming rule). ParseError when none exists.
inline std::filesystem::path find_asf(const std::filesystem::path& amc, const LoadParams& opt = {}) {
  if (!opt.asf.empty()) return opt.asf;
  std::string tried;
  for (const auto& c : asf_candidates(amc)) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(c, ec)) return c;
    tried += (tried.empty() ? "" : ", ") + c.filename().string();
  }
  throw ParseError(amc.string(), 0, "no skeleton found: expected one of " + tried + " next to it (or LoadParams::asf)");
}

/// Loads a clip as the 13-joint sequence in W at its native rate. See the file comment.
inline SkeletonSequence<double> load_clip(const std::filesystem::path& file, const LoadParams& opt = {}) {
  opt.validate();
  const ClipFormat fmt = clip_format(file);
  if (fmt == ClipFormat::amc) {
    {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(file, ec)) throw ParseError(file.string(), 0, "cannot open: no such regular file");
    }
    const AsfSkeleton skel = load_asf(find_asf(file, opt), opt.limits);
    const AmcMotion motion = load_amc(file, skel, opt.limits);
    return amc_to_sequence(skel, motion, opt.amc_rate_hz, opt.nose);
  }
  if (fmt == ClipFormat::c3d) return c3d_to_sequence(load_c3d(file, opt.limits), file.string(), opt.nose, opt.c3d);
  const BvhFile bvh = load_bvh(file, opt.limits);
  return bvh_to_sequence(bvh, opt.bvh_metres_per_unit, opt.nose);
}

}  // namespace act::mocap
