// act_apps/cli.hpp: the command-line rules every act app follows (issue 13): every option is
// checked while the command line is parsed, before any work, and a bad value ends the app
// with exit code 1 and a message that names the option ("--fov: 200 is outside [1, 179] deg").
//
//   ACT_APP_PARSE(app, argc, argv);                      instead of CLI11_PARSE: exit 1 on errors
//   app.add_option("--lag", o.lag)->check(finite_range(0, 5, "s"));
//   app.add_option("--seed", o.seed)->check(integer_range<std::uint64_t>(0, UINT64_MAX));
//   add_choice(app, "--timing", o.timing, {{"paper", TimingPolicy::paper_stretch}, ...}, "help");
//   app.add_option("--set", o.sets)->check(one_of({"slow", "fast"}));
//   app.add_option("--retreat", o.retreat)->check(boolean());
// Numbers are read with std::from_chars (locale-free): a leading '+' is accepted, hex and
// octal are not, and an integer option's text is rewritten to its decimal value, so that what
// CLI11 converts is what was checked.
#pragma once

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

namespace act::apps {

/// Parses the command line. Returns -1 to go on, or the exit code: 0 after --help, 1 after any
/// error (CLI11's message, which names the option, then a hint), never CLI11's own codes.
inline int parse(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    (void)app.exit(e);
    return 1;
  }
}

namespace detail {

inline std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

/// The whole of `s` as a double (leading '+' allowed; "nan", "inf" parse and are then judged).
inline bool read_double(const std::string& s, double& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  if (b == e) return false;
  const auto r = std::from_chars(b, e, v, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e;
}

}  // namespace detail

/// A finite number in [lo, hi]; `unit` is only for the messages and the help.
inline CLI::Validator finite_range(double lo, double hi, const std::string& unit = "") {
  const std::string range = "[" + detail::number_text(lo) + ", " + detail::number_text(hi) + "]" + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        double v = 0;
        if (!detail::read_double(s, v)) return "'" + s + "' is not a number (expected one in " + range + ")";
        if (!std::isfinite(v)) return "'" + s + "' is not a finite number (expected one in " + range + ")";
        if (!(v >= lo && v <= hi)) return s + " is outside " + range;
        return {};
      },
      range, "FINITE_RANGE");
}

/// An integer (decimal digits, optional sign) in [lo, hi]. Rewrites the text to its decimal
/// value ("007" -> "7"), so that CLI11, which reads "0x", "0" prefixes as hex and octal, gets
/// the number that was checked.
template <typename T>
CLI::Validator integer_range(T lo, T hi) {
  static_assert(std::is_integral_v<T>, "integer_range is for integer options");
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        T v{};
        const char* b = s.data();
        const char* e = b + s.size();
        if (b != e && *b == '+') ++b;
        const auto r = std::from_chars(b, e, v, 10);
        if (b == e || r.ptr != e) return "'" + s + "' is not an integer (expected one in " + range + ")";
        if (r.ec != std::errc() || v < lo || v > hi) return s + " is outside " + range;
        s = std::to_string(v);
        return {};
      },
      "INT in " + range, "INTEGER_RANGE");
}

/// A truth value: true, false, on, off, yes, no, 1 or 0 (CLI11 alone also takes "2" as true).
inline CLI::Validator boolean() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        for (const char* w : {"true", "false", "on", "off", "yes", "no", "1", "0"})
          if (s == w) return {};
        return "'" + s + "' is not true or false (also on/off, yes/no, 1/0)";
      },
      "BOOLEAN", "BOOLEAN");
}

/// The joined names of a choice list ("a, b or c").
inline std::string choice_list(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

/// One of a fixed list of words; the message lists them.
inline CLI::Validator one_of(std::vector<std::string> names) {
  std::string desc = "{";
  for (std::size_t i = 0; i < names.size(); ++i) desc += (i ? "|" : "") + names[i];
  desc += "}";
  return CLI::Validator(
      [names](std::string& s) -> std::string {
        for (const std::string& n : names)
          if (n == s) return {};
        return "'" + s + "' is not one of " + choice_list(names);
      },
      desc, "ONE_OF");
}

/// An option whose words map to a library enum: the word is checked (one_of) and `target` set.
/// The help shows the words and the current value of `target` as the default.
template <typename E>
CLI::Option* add_choice(CLI::App& app, const std::string& name, E& target, std::vector<std::pair<std::string, E>> choices,
                        const std::string& help) {
  std::vector<std::string> names;
  std::string def;
  for (const auto& [n, v] : choices) {
    names.push_back(n);
    if (v == target && def.empty()) def = n;
  }
  CLI::Option* opt = app.add_option_function<std::string>(
      name,
      [&target, choices](const std::string& s) {
        for (const auto& [n, v] : choices)
          if (n == s) target = v;
      },
      help);
  opt->check(one_of(names));
  if (!def.empty()) opt->default_str(def);
  return opt;
}

}  // namespace act::apps

/// CLI11_PARSE with act's exit codes (act::apps::parse): 0 after --help, 1 on any error.
#define ACT_APP_PARSE(app, argc, argv)                                                  \
  do {                                                                                  \
    if (const int act_app_rc_ = ::act::apps::parse((app), (argc), (argv)); act_app_rc_ >= 0) \
      return act_app_rc_;                                                               \
  } while (0)
