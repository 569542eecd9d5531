#pragma once
// The run's log: every line goes to DIR/run.log with the time since the start;
// warnings also to stderr, information lines too unless quiet.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>

namespace orslam::pipeline {

class RunLog {
 public:
  RunLog(const std::filesystem::path& file, bool quiet);
  void info(const std::string& line);
  void warn(const std::string& line);

 private:
  void write(const std::string& level, const std::string& line, bool to_stderr);

  std::mutex mutex_;
  std::ofstream file_;
  bool quiet_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace orslam::pipeline
