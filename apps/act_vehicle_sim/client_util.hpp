// apps/act_vehicle_sim/client_util.hpp: what the app's CTest clients share: start
// act_vehicle_sim as a child process, wait for it, record checks.
#pragma once

#include <sys/types.h>
#include <sys/wait.h>
#include <csignal>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace act_vehicle_sim::client {

inline int& failures() {
  static int n = 0;
  return n;
}
inline void check(bool ok, const std::string& what) {
  std::cout << (ok ? "ok   " : "FAIL ") << what << "\n";
  if (!ok) ++failures();
}
inline int finish() {
  std::cout << (failures() == 0 ? "PASSED" : "FAILED") << "\n";
  return failures() == 0 ? 0 : 1;
}

/// Starts `sim args...`; returns the child's pid (or -1).
inline pid_t spawn(const std::string& sim, const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(sim.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(sim.c_str(), argv.data());
  std::perror("execv");
  _exit(127);
}

/// Whether the child has exited (exit_code set then); never blocks.
inline bool exited(pid_t pid, int& exit_code) {
  int status = 0;
  if (waitpid(pid, &status, WNOHANG) != pid) return false;
  exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return true;
}
inline void kill_child(pid_t pid) {
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

inline std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace act_vehicle_sim::client
