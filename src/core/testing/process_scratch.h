#pragma once
// For tests only: a scratch folder of this test process's own under ORSLAM_TEST_TMP
// (defined for test targets by orslam_add_test). CTest runs each test in its own
// process, several at once with -j, so a folder shared by name is removed or rewritten
// under another process. The folder goes when the process exits with all its tests
// passed; after a failure it stays for a look.
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

namespace orslam::test {

// The same folder for the same name within a process, created empty on the first call.
inline const std::filesystem::path& process_scratch(const std::string& name) {
  // Destroyed at exit, before GoogleTest's UnitTest (created earlier, when the tests registered).
  struct Folders {
    std::map<std::string, std::filesystem::path> paths;
    ~Folders() {
      if (!::testing::UnitTest::GetInstance()->Passed()) return;
      std::error_code ignored;
      for (const auto& [unused, path] : paths) std::filesystem::remove_all(path, ignored);
    }
  };
  static Folders folders;
  auto it = folders.paths.find(name);
  if (it == folders.paths.end()) {
    const auto dir = std::filesystem::path(ORSLAM_TEST_TMP) / (name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    it = folders.paths.emplace(name, dir).first;
  }
  return it->second;
}

}  // namespace orslam::test
