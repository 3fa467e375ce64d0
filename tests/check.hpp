// tests/check.hpp: the small check vocabulary every act test uses (no framework).
//
//   ACT_CHECK(cond)                    record a failure when cond is false
//   ACT_CHECK_NEAR(a, b, tol)          |a - b| <= tol (NaN fails)
//   ACT_CHECK_REL(a, b, rel)           |a - b| <= rel * max(1, |a|, |b|)
//   ACT_CHECK_THROWS(expr, Type, text) expr throws Type whose what() contains text
//   return act::test::finish();        prints "N passed, N failed" and returns the exit code
//   act::test::data_dir("ACT_MOCAP_DIR") the directory, or exits 77 (CTest: skipped)
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

namespace act::test {

struct Counters {
  long passed = 0;
  long failed = 0;
};
inline Counters& counters() {
  static Counters c;
  return c;
}

inline void report(bool ok, const char* file, int line, const std::string& what) {
  if (ok) {
    ++counters().passed;
    return;
  }
  ++counters().failed;
  std::cerr << file << ":" << line << ": check failed: " << what << "\n";
}

inline int finish() {
  std::cout << counters().passed << " passed, " << counters().failed << " failed\n";
  return counters().failed == 0 && counters().passed > 0 ? 0 : 1;
}

/// The directory named by an environment variable, or exit 77 (skipped) when unset/missing.
inline std::filesystem::path data_dir(const char* var) {
  const char* v = std::getenv(var);
  if (v == nullptr || *v == '\0' || !std::filesystem::is_directory(v)) {
    std::cout << "SKIPPED: " << var << " is not set to a directory\n";
    std::exit(77);
  }
  return std::filesystem::path(v);
}

template <typename A, typename B>
std::string near_text(const char* ea, const char* eb, A a, B b, double tol) {
  std::ostringstream os;
  os.precision(17);
  os << ea << " = " << a << " vs " << eb << " = " << b << " (tol " << tol << ")";
  return os.str();
}

}  // namespace act::test

#define ACT_CHECK(cond) ::act::test::report(static_cast<bool>(cond), __FILE__, __LINE__, #cond)

#define ACT_CHECK_NEAR(a, b, tol)                                                                 \
  do {                                                                                            \
    const double act_a_ = static_cast<double>(a), act_b_ = static_cast<double>(b);               \
    ::act::test::report(std::abs(act_a_ - act_b_) <= (tol), __FILE__, __LINE__,                  \
                        ::act::test::near_text(#a, #b, act_a_, act_b_, (tol)));                   \
  } while (0)

#define ACT_CHECK_REL(a, b, rel)                                                                  \
  do {                                                                                            \
    const double act_a_ = static_cast<double>(a), act_b_ = static_cast<double>(b);               \
    const double act_s_ = std::max({1.0, std::abs(act_a_), std::abs(act_b_)});                    \
    ::act::test::report(std::abs(act_a_ - act_b_) <= (rel)*act_s_, __FILE__, __LINE__,           \
                        ::act::test::near_text(#a, #b, act_a_, act_b_, (rel)*act_s_));            \
  } while (0)

#define ACT_CHECK_THROWS(expr, Type, text)                                                        \
  do {                                                                                            \
    bool act_thrown_ = false;                                                                     \
    std::string act_msg_;                                                                         \
    try {                                                                                         \
      (void)(expr);                                                                               \
    } catch (const Type& e) {                                                                     \
      act_thrown_ = true;                                                                         \
      act_msg_ = e.what();                                                                        \
    } catch (const std::exception& e) {                                                           \
      act_msg_ = std::string("wrong exception type: ") + e.what();                                \
    }                                                                                             \
    const bool act_ok_ = act_thrown_ && act_msg_.find(text) != std::string::npos;                 \
    ::act::test::report(act_ok_, __FILE__, __LINE__,                                              \
                        std::string(#expr " should throw " #Type " containing \"") + (text) +     \
                            "\"; got: " + (act_thrown_ ? act_msg_ : "no " #Type " (" + act_msg_ + ")")); \
  } while (0)
