#include "command.h"

#include <cmath>
#include <cstdlib>

#include <fmt/format.h>
#include <spdlog/sinks/sink.h>
#include <spdlog/spdlog.h>

#include "core/stop_request.h"

namespace orslam::cli {

std::vector<CommandInfo>& command_registry() {
  static std::vector<CommandInfo> registry;
  return registry;
}

CommandRegistration::CommandRegistration(std::string name, std::string description, CommandSetup setup) {
  command_registry().push_back({std::move(name), std::move(description), std::move(setup)});
}

namespace {

CLI::Validator number_check(bool zero_allowed, const char* wanted) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        const bool number = !text.empty() && end == text.c_str() + text.size() && std::isfinite(value);
        if (number && (value > 0.0 || (zero_allowed && value == 0.0))) return {};
        return fmt::format("{} must be {}", text, wanted);
      },
      zero_allowed ? "NONNEGATIVE" : "POSITIVE");
}

}  // namespace

CLI::Validator positive_number() { return number_check(false, "a positive number"); }
CLI::Validator non_negative_number() { return number_check(true, "a number of at least 0"); }

void quiet_library_log_on_stderr() {
  for (const auto& sink : spdlog::default_logger()->sinks()) sink->set_level(spdlog::level::err);
}

std::function<bool()> stop_early_on_ctrl_c() {
  stop_early_on_interrupt(
      "\norslam: stopping early: the run finishes with the frames read so far (Ctrl-C again ends it at once)\n");
  return stop_requested;
}

}  // namespace orslam::cli
