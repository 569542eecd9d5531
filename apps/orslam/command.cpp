#include "command.h"

#include <spdlog/sinks/sink.h>
#include <spdlog/spdlog.h>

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

}  // namespace orslam::cli
