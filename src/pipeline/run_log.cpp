#include "pipeline/run_log.h"

#include <cstdio>

#include <algorithm>

#include <fmt/format.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include "core/error.h"

namespace orslam::pipeline {

namespace {

class RunLogSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit RunLogSink(RunLog& log) : log_(log) {}

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    const auto level = spdlog::level::to_string_view(msg.level);
    log_.record(msg.level == spdlog::level::warn ? "warning" : std::string(level.data(), level.size()),
                std::string(msg.payload.data(), msg.payload.size()));
  }
  void flush_() override {}

 private:
  RunLog& log_;
};

}  // namespace

LibraryLogCapture::LibraryLogCapture(RunLog& log) : sink_(std::make_shared<RunLogSink>(log)) {
  sink_->set_level(spdlog::level::info);
  spdlog::default_logger()->sinks().push_back(sink_);
}

LibraryLogCapture::~LibraryLogCapture() {
  auto& sinks = spdlog::default_logger()->sinks();
  sinks.erase(std::remove(sinks.begin(), sinks.end(), sink_), sinks.end());
}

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
