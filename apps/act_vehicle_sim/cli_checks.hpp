// apps/act_vehicle_sim/cli_checks.hpp: the option validators only act_vehicle_sim needs ("A,B"
// lists of finite numbers, TIME:KIND events), on top of the shared ones (act_apps/cli.hpp:
// finite_range, one_of, integer_range). Each failure message names the option (CLI11 prefixes it).
#pragma once

#include <act_apps/cli.hpp>

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace act_vehicle_sim {

/// Parses a whole string as a finite double (act_apps' locale-free reader); false on anything else.
inline bool parse_finite(const std::string& s, double& out) {
  return act::apps::detail::read_double(s, out) && std::isfinite(out);
}

/// n comma-separated finite numbers, each in [lo, hi] ("3,-2").
inline bool parse_list(const std::string& s, std::vector<double>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t c = s.find(',', start);
    double v = 0;
    if (!parse_finite(s.substr(start, c == std::string::npos ? std::string::npos : c - start), v)) return false;
    out.push_back(v);
    if (c == std::string::npos) return true;
    start = c + 1;
  }
}
inline CLI::Validator finite_list(std::size_t n_min, std::size_t n_max, double lo, double hi, const std::string& what) {
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        std::vector<double> v;
        if (!parse_list(s, v) || v.size() < n_min || v.size() > n_max)
          return "'" + s + "' is not " + what;
        for (double x : v)
          if (x < lo || x > hi) return "'" + s + "': each value must be in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]";
        return {};
      },
      what);
}

/// One scripted event, TIME:KIND.
struct ScriptedEvent {
  double t = 0;
  std::string kind;
};
inline const std::vector<std::string>& event_kinds() {
  static const std::vector<std::string> k = {"pilot_posctl", "link_cut", "link_restore"};
  return k;
}
inline bool parse_event(const std::string& s, ScriptedEvent& e, std::string& why) {
  const std::size_t c = s.find(':');
  if (c == std::string::npos) {
    why = "'" + s + "' is not TIME:KIND";
    return false;
  }
  if (!parse_finite(s.substr(0, c), e.t) || e.t < 0 || e.t > 1e6) {
    why = "'" + s + "': TIME must be a finite number of seconds in [0, 1e6]";
    return false;
  }
  e.kind = s.substr(c + 1);
  for (const auto& k : event_kinds())
    if (e.kind == k) return true;
  why = "'" + s + "': KIND must be one of pilot_posctl, link_cut, link_restore";
  return false;
}
inline CLI::Validator event_check() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        ScriptedEvent e;
        std::string why;
        return parse_event(s, e, why) ? std::string() : why;
      },
      "TIME:{pilot_posctl,link_cut,link_restore}");
}

}  // namespace act_vehicle_sim
