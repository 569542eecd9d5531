#include "command.h"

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

void quiet_library_log_on_stderr() {
  for (const auto& sink : spdlog::default_logger()->sinks()) sink->set_level(spdlog::level::err);
}

std::function<bool()> stop_early_on_ctrl_c() {
  stop_early_on_interrupt(
      "\norslam: stopping early: the run finishes with the frames read so far (Ctrl-C again ends it at once)\n");
  return stop_requested;
}

}  // namespace orslam::cli
