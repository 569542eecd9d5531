#pragma once
#include <filesystem>
#include <fstream>
#include <string>

#include "core/testing/process_scratch.h"

namespace orslam::test {

// A fresh scratch folder for one test (core/testing/process_scratch.h).
inline std::filesystem::path scratch_dir(const std::string& name) { return process_scratch(name); }

inline std::filesystem::path write_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path;
}

// Runs f and returns the InputError message, or "" when nothing was thrown.
template <typename F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace orslam::test
