#pragma once
// Subcommand registry. Each cmd_<name>.cpp defines a static CommandRegistration:
//
//   static const CommandRegistration kEval{"eval", "Evaluate trajectories and masks",
//       [](CLI::App& sub) { ...add options...; return [=] { ...run...; return 0; }; }};
//
// The setup function adds options to its subcommand and returns the action that
// runs when the subcommand is chosen; the action returns the process exit code.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace orslam::cli {

using CommandAction = std::function<int()>;
using CommandSetup = std::function<CommandAction(CLI::App&)>;

struct CommandInfo {
  std::string name;
  std::string description;
  CommandSetup setup;
};

std::vector<CommandInfo>& command_registry();

struct CommandRegistration {
  CommandRegistration(std::string name, std::string description, CommandSetup setup);
};

// Option checks: CLI11's PositiveNumber and NonNegativeNumber name their range up to
// DBL_MAX in full; these say in a few words what the option wants.
CLI::Validator positive_number();
CLI::Validator non_negative_number();

// For --quiet runs: the libraries' spdlog lines below error level no longer reach
// stderr, while other sinks (a run's run.log, pipeline/run_log.h) still get them.
void quiet_library_log_on_stderr();

// For `orslam run`, the demo's run and `orslam slam`, from the call on: the first Ctrl-C
// makes the run finish early with the frames read so far, the second ends it at once.
// Returns whether the first came (what RunRequest::stop_early takes).
std::function<bool()> stop_early_on_ctrl_c();
// The exit status of a run stopped early, its outputs written: the shells' status for
// Ctrl-C (128 + SIGINT), so that a script does not take the run for a whole one.
constexpr int kStoppedEarlyStatus = 130;

}  // namespace orslam::cli
