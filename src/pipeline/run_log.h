#pragma once
// The run's log: every line goes to DIR/run.log with the time since the start;
// warnings also to stderr, information lines too unless quiet.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>

#include <spdlog/sinks/sink.h>

namespace orslam::pipeline {

class RunLog {
 public:
  RunLog(const std::filesystem::path& file, bool quiet);
  void info(const std::string& line);
  void warn(const std::string& line);
  bool quiet() const { return quiet_; }
  // To the file only (lines the libraries already printed through spdlog).
  void record(const std::string& level, const std::string& line) { write(level, line, false); }

 private:
  void write(const std::string& level, const std::string& line, bool to_stderr);

  std::mutex mutex_;
  std::ofstream file_;
  bool quiet_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// While it lives, what the libraries log through spdlog's default logger at info level
// and above (SLAM's per-frame warnings: a frame lost, a file it could not read) goes to
// the run log as well. Made before the run's threads start, destroyed after they end.
class LibraryLogCapture {
 public:
  explicit LibraryLogCapture(RunLog& log);
  ~LibraryLogCapture();
  LibraryLogCapture(const LibraryLogCapture&) = delete;
  LibraryLogCapture& operator=(const LibraryLogCapture&) = delete;

 private:
  std::shared_ptr<spdlog::sinks::sink> sink_;
};

}  // namespace orslam::pipeline
