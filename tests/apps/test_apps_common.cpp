// apps/common (act_apps_common), the pieces every app shares: the validators accept what
// they document and reject the rest with a message, a parse error exits 1 (never CLI11's
// codes), the clip lookup finds files, names and the synthetic subjects, and WrittenFiles
// lists only files that exist.
#include <act/planning/replanner.hpp>

#include <act_apps/cli.hpp>
#include <act_apps/clips.hpp>
#include <act_apps/output.hpp>

#include "check.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace apps = act::apps;

namespace {

/// What the validator says of `text` ("" = accepted), and the text after it (validators may rewrite).
std::string judge(const CLI::Validator& v, std::string& text) { return v(text); }

bool accepts(const CLI::Validator& v, std::string text) { return judge(v, text).empty(); }

int parse_rc(CLI::App& app, std::vector<std::string> args) {
  std::vector<const char*> argv{"app"};
  for (const auto& a : args) argv.push_back(a.c_str());
  return apps::parse(app, static_cast<int>(argv.size()), argv.data());
}

}  // namespace

int main() {
  // ---- finite_range ----
  const CLI::Validator r = apps::finite_range(0, 5, "s");
  ACT_CHECK(accepts(r, "0") && accepts(r, "5") && accepts(r, "2.5") && accepts(r, "+1") && accepts(r, "1e-3"));
  for (const char* bad : {"nan", "inf", "-inf", "-1", "5.0001", "1e300", "", "abc", "1,5", "0x1", " 1"}) ACT_CHECK(!accepts(r, bad));
  std::string t = "nan";
  ACT_CHECK(judge(r, t).find("not a finite number") != std::string::npos);
  t = "7";
  ACT_CHECK(judge(r, t) == "7 is outside [0, 5] s");
  // ---- integer_range: decimal only, the text rewritten to what was checked ----
  const CLI::Validator i = apps::integer_range(1, 32);
  ACT_CHECK(accepts(i, "1") && accepts(i, "32") && !accepts(i, "0") && !accepts(i, "33") && !accepts(i, "1.5") && !accepts(i, "1e1"));
  t = "010";
  ACT_CHECK(judge(i, t).empty() && t == "10");  // not octal 8, as CLI11 would read it
  const CLI::Validator u = apps::integer_range<std::uint64_t>(0, UINT64_MAX);
  ACT_CHECK(accepts(u, "0") && accepts(u, "18446744073709551615") && !accepts(u, "-1") && !accepts(u, "18446744073709551616") &&
            !accepts(u, "0x10"));
  // ---- one_of, boolean ----
  const CLI::Validator o = apps::one_of({"paper", "minimal"});
  t = "fast";
  ACT_CHECK(judge(o, t) == "'fast' is not one of paper or minimal");
  ACT_CHECK(accepts(apps::boolean(), "false") && accepts(apps::boolean(), "1") && !accepts(apps::boolean(), "2") &&
            !accepts(apps::boolean(), "maybe"));
  // ---- add_choice sets the enum; parse exits 1 on errors, 0 on --help, -1 to go on ----
  {
    CLI::App app;
    act::planning::TimingPolicy timing = act::planning::TimingPolicy::paper_stretch;
    double lag = 0;
    apps::add_choice(app, "--timing", timing,
                     {{"paper", act::planning::TimingPolicy::paper_stretch}, {"minimal", act::planning::TimingPolicy::minimal_time}},
                     "timing");
    app.add_option("--lag", lag)->check(apps::finite_range(0, 5));
    ACT_CHECK(parse_rc(app, {"--timing", "minimal"}) == -1 && timing == act::planning::TimingPolicy::minimal_time);
    ACT_CHECK(parse_rc(app, {"--timing", "fast"}) == 1);
    ACT_CHECK(parse_rc(app, {"--lag", "nan"}) == 1);
    ACT_CHECK(parse_rc(app, {"--no-such-option"}) == 1);  // CLI11 alone: 109
    ACT_CHECK(parse_rc(app, {"--help"}) == 0);
  }
  // ---- clips: synthetic subjects, files, names in a directory ----
  const fs::path dir = fs::temp_directory_path() / ("act_apps_common_" + std::to_string(std::random_device{}()));
  fs::create_directories(dir / "sub");
  {
    const apps::ClipSource w = apps::find_clip("synthetic:walker", {});
    ACT_CHECK(w.synthetic && *w.synthetic == act::mocap::SyntheticMotion::walker && w.name == "walker" && w.file.empty());
    ACT_CHECK(apps::load(w).size() == 2401);
    ACT_CHECK_THROWS(apps::find_clip("synthetic:runner", {}), std::runtime_error, "unknown synthetic subject");
    ACT_CHECK_THROWS(apps::find_clip("02_01", {}), std::runtime_error, "ACT_MOCAP_DIR is not set");
    std::ofstream(dir / "x_01.bvh") << "HIERARCHY\n";
    ACT_CHECK(apps::find_clip((dir / "x_01.bvh").string(), {}).name == "x_01");
    ACT_CHECK(apps::find_clip("x_01", dir).file == dir / "x_01.bvh");
    ACT_CHECK_THROWS(apps::find_clip("x_02", dir), std::runtime_error, "nor in ACT_MOCAP_DIR=" + dir.string());
    ACT_CHECK(apps::clip_set("synthetic", {}).size() == 2);
    ACT_CHECK_THROWS(apps::clip_set("slow", {}), std::runtime_error, "set ACT_MOCAP_DIR");
    ACT_CHECK_THROWS(apps::clip_set("heldout", {}), std::runtime_error, "set ACT_MOCAP_DIR");
    ACT_CHECK_THROWS(apps::clip_set("tuned", {}), std::runtime_error, "slow, fast, heldout or synthetic");
    ACT_CHECK(apps::clips_in(dir).size() == 1);
    std::ofstream(dir / "y_02.c3d") << "not read here";
    ACT_CHECK(apps::find_clip("y_02", dir).file == dir / "y_02.c3d");
    ACT_CHECK(apps::clips_in(dir).size() == 2);
  }
  // ---- output paths and the files written ----
  {
    std::string d = (dir / "new" / "deeper").string();
    ACT_CHECK(accepts(apps::output_dir(), d));                               // created later, under a writable directory
    ACT_CHECK(!accepts(apps::output_dir(), (dir / "x_01.bvh" / "o").string()));  // under a file
    ACT_CHECK(!accepts(apps::output_dir(), (dir / "x_01.bvh").string()));        // a file
    ACT_CHECK(!fs::exists(dir / "new"));                                     // the check creates nothing
    ACT_CHECK(accepts(apps::output_file(), (dir / "out.csv").string()));
    ACT_CHECK(!accepts(apps::output_file(), (dir / "nope" / "out.csv").string()));
    ACT_CHECK(!accepts(apps::output_file(), (dir / "sub").string()));
    apps::WrittenFiles w;
    std::ofstream(dir / "summary.json") << "{}";
    std::ofstream(dir / "sub" / "a.csv") << "1";
    std::ofstream(dir / "empty.png");
    ACT_CHECK(w.add(dir / "summary.json") && w.add(dir / "sub" / "a.csv"));
    ACT_CHECK(!w.add(dir / "fig11.png") && !w.add(dir / "empty.png"));  // absent, empty: not listed
    const std::string s = w.summary(dir);
    ACT_CHECK(s.find("summary.json") != std::string::npos && s.find("a.csv") != std::string::npos && s.find("png") == std::string::npos);
  }
  fs::remove_all(dir);
  return act::test::finish();
}
