#pragma once
// For tests only: runs the orslam CLI (ORSLAM_BINARY, defined for test targets by
// orslam_add_test), or a shell command line, and captures its exit code and output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace orslam::test {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// A shell command line (sh -c), e.g. one that signals an orslam it started.
inline CommandResult run_shell(const std::string& command) {
  CommandResult r;
  std::FILE* pipe = popen(("(" + command + ") 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) r.output += buffer.data();
  r.exit_code = WEXITSTATUS(pclose(pipe));
  return r;
}

inline CommandResult run_orslam(const std::string& args) { return run_shell(std::string(ORSLAM_BINARY) + " " + args); }

}  // namespace orslam::test
