#include "pipeline/run_log.h"

#include <cstdio>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam::pipeline {

RunLog::RunLog(const std::filesystem::path& file, bool quiet) : file_(file), quiet_(quiet) {
  if (!file_) throw InputError(file, "cannot write the run log");
}

void RunLog::info(const std::string& line) { write("info", line, !quiet_); }
void RunLog::warn(const std::string& line) { write("warning", line, true); }

void RunLog::write(const std::string& level, const std::string& line, bool to_stderr) {
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::lock_guard lock(mutex_);
  file_ << fmt::format("[{:8.3f}] {}: {}\n", t, level, line) << std::flush;
  if (to_stderr) fmt::print(stderr, "run: {}{}\n", level == "warning" ? "warning: " : "", line);
}

}  // namespace orslam::pipeline
