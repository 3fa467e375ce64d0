// act_mocap: summary of a CMU clip (ASF/AMC or BVH) and CSV export of its 13-joint
// sequence in W (ENU, z up, metres), at the native or a chosen rate.
//
//   act_mocap                                the built-in synthetic walker (no data needed)
//   act_mocap 60_01.amc                      summary (clip found in $ACT_MOCAP_DIR too)
//   act_mocap 60_01.amc --csv out.csv --rate 30
//   act_mocap 60_01.amc --frame-data pose.dat --at 5.0   one frame for gnuplot (docs/)
//   act_mocap synthetic:dancer               the built-in dancer
// Every option is checked before the clip is read (act_apps/cli.hpp): a bad value exits 1.
#include <act/mocap/clip_stats.hpp>
#include <act/mocap/load.hpp>
#include <act/mocap/resample.hpp>

#include <act_apps/cli.hpp>
#include <act_apps/clips.hpp>
#include <act_apps/output.hpp>

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;

namespace {

bool write_csv(const act::SkeletonSequence<double>& s, const fs::path& file) {
  std::FILE* f = std::fopen(file.string().c_str(), "w");
  if (f == nullptr) return false;
  std::fputs("time", f);
  for (auto n : act::kJointNames) std::fprintf(f, ",%.*s_x,%.*s_y,%.*s_z", int(n.size()), n.data(), int(n.size()), n.data(), int(n.size()), n.data());
  std::fputc('\n', f);
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::fprintf(f, "%.6f", s.times[i]);
    for (int j = 0; j < act::kJointCount; ++j) {
      if (!s.frames[i].valid.test(static_cast<std::size_t>(j))) {
        std::fputs(",nan,nan,nan", f);
        continue;
      }
      const auto p = s.frames[i].positions.col(j);
      std::fprintf(f, ",%.6f,%.6f,%.6f", p.x(), p.y(), p.z());
    }
    std::fputc('\n', f);
  }
  return std::fclose(f) == 0;
}

/// One frame for gnuplot: index 0 = the 13 joints (x y z name), index 1 = the 12
/// limbs (x1 y1 z1 x2 y2 z2 per line), index 2 = the clip's hip path (x y 0).
bool write_frame_data(const act::SkeletonSequence<double>& s, std::size_t i, const fs::path& file) {
  std::FILE* f = std::fopen(file.string().c_str(), "w");
  if (f == nullptr) return false;
  const auto& fr = s.frames[i];
  std::fprintf(f, "# frame %zu, t = %.4f s; x y z (W: ENU, z up, m) joint\n", i, s.times[i]);
  for (int j = 0; j < act::kJointCount; ++j) {
    const auto p = fr.positions.col(j);
    const auto n = act::kJointNames[static_cast<std::size_t>(j)];
    std::fprintf(f, "%.6f %.6f %.6f %.*s\n", p.x(), p.y(), p.z(), int(n.size()), n.data());
  }
  std::fputs("\n\n", f);
  for (const act::Limb& l : act::kLimbs) {
    const auto a = fr.position(l.a), b = fr.position(l.b);
    std::fprintf(f, "%.6f %.6f %.6f %.6f %.6f %.6f\n", a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
  }
  std::fputs("\n\n", f);
  for (const auto& g : s.frames) {
    const auto h = g.position(act::Joint::hip);
    std::fprintf(f, "%.6f %.6f 0\n", h.x(), h.y());
  }
  return std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  using act::apps::finite_range;
  CLI::App app{"Summary and CSV export of a MoCap clip as act's 13-joint skeleton (W: ENU, z up, metres)"};
  std::string clip = "synthetic:walker", asf, csv, frame_data;
  double rate = 0, amc_rate = 120, at = 0;
  app.add_option("clip,--clip", clip, ".amc (with its .asf), .bvh or .c3d (CMU marker set); a bare name is also looked up in $ACT_MOCAP_DIR; "
                                      "synthetic:walker (the default) or synthetic:dancer need no data")
      ->check(act::apps::clip_exists())->capture_default_str();
  app.add_option("--asf", asf, "skeleton for an .amc (default: NN_MM.amc -> NN.asf, nameK.amc -> name.asf)")->check(CLI::ExistingFile);
  app.add_option("--amc-rate", amc_rate, "AMC frame rate in Hz (AMC files do not store it; CMU records at 120)")
      ->check(finite_range(act::mocap::kMinClipRateHz, act::mocap::kMaxClipRateHz, "Hz"))->capture_default_str();
  app.add_option("--csv", csv, "write the 13-joint sequence: time, then x y z per joint in act::Joint order, header row")
      ->check(act::apps::output_file());
  app.add_option("--rate", rate, "export at this rate in Hz, anti-aliased (act::mocap::resample); the summary is of the native clip")
      ->check(finite_range(1, 1000, "Hz"));
  app.add_option("--frame-data", frame_data, "write one frame for gnuplot (joints, limbs, hip path); see docs/skeleton.md")
      ->check(act::apps::output_file());
  app.add_option("--at", at, "time in s of the --frame-data frame (nearest frame)")->check(finite_range(0, 1e6, "s"));
  ACT_APP_PARSE(app, argc, argv);

  act::mocap::LoadParams opt;
  opt.asf = asf;
  opt.amc_rate_hz = amc_rate;
  act::SkeletonSequence<double> seq, out;
  std::string skeleton, format;
  std::string where;
  try {
    const act::apps::ClipSource src = act::apps::find_clip(clip);
    if (src.synthetic) {
      format = "synthetic " + src.name + " (act/mocap/synthetic.hpp)";
      where = clip;
    } else {
      const act::mocap::ClipFormat f = act::mocap::clip_format(src.file);
      format = f == act::mocap::ClipFormat::amc ? "ASF/AMC" : f == act::mocap::ClipFormat::bvh ? "BVH" : "C3D";  // the report's wording (to_string: "amc")
      if (f == act::mocap::ClipFormat::amc) skeleton = act::mocap::find_asf(src.file, opt).string();
      where = src.file.string();
    }
    seq = act::apps::load(src, opt);
    out = rate > 0 ? act::mocap::resample(seq, rate) : seq;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "act_mocap: %s\n", e.what());
    return 1;
  }
  const act::mocap::ClipStats st = act::mocap::clip_stats(seq);
  std::string never;
  for (int j = 0; j < act::kJointCount; ++j)
    if (st.never_valid.test(static_cast<std::size_t>(j))) never += std::string(never.empty() ? "" : " ") + std::string(act::kJointNames[static_cast<std::size_t>(j)]);
  std::printf("clip           %s\n", where.c_str());
  std::printf("format         %s%s%s\n", format.c_str(), skeleton.empty() ? "" : ", skeleton ", skeleton.c_str());
  std::printf("frames         %zu\n", st.frames);
  std::printf("rate           %g Hz%s\n", seq.frame_rate_hz,
              format == "ASF/AMC" ? " (AMC: --amc-rate, CMU default 120)" : format == "BVH" ? " (1 / BVH Frame Time)" : " (MoCap rate)");
  std::printf("duration       %.3f s\n", st.duration_s);
  std::printf("stature        %.3f m (95th percentile of head top above the lower ankle)\n", st.stature_m);
  std::printf("root speed     mean %.2f m/s, max %.2f m/s\n", st.mean_root_speed, st.max_root_speed);
  std::printf("feet on floor  %.1f %% of frames (lower ankle within 0.15 m of z = 0)\n", 100 * st.feet_on_floor_fraction);
  std::printf("never valid    %s\n", never.empty() ? "none" : never.c_str());
  if (!csv.empty()) {
    if (!write_csv(out, csv)) {
      std::fprintf(stderr, "act_mocap: cannot write %s\n", csv.c_str());
      return 1;
    }
    std::printf("wrote          %s (%zu rows at %g Hz%s)\n", csv.c_str(), out.size(), out.frame_rate_hz,
                rate > 0 ? ", anti-aliased resampling" : "");
  }
  if (!frame_data.empty()) {
    std::size_t i = 0;
    while (i + 1 < out.size() && std::abs(out.times[i + 1] - at) < std::abs(out.times[i] - at)) ++i;
    if (out.empty() || !write_frame_data(out, i, frame_data)) {
      std::fprintf(stderr, "act_mocap: cannot write %s\n", frame_data.c_str());
      return 1;
    }
    std::printf("wrote          %s (frame %zu, t = %.3f s)\n", frame_data.c_str(), i, out.times[i]);
  }
  return 0;
}
