// orslam: semantic RGB-D SLAM for surgical robots. One binary, one subcommand per job.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "command.h"
#include "core/error.h"
#include "core/heap_reserve.h"

int main(int argc, char** argv) {
  // Memory freed by one frame's buffers serves the next frame's: without this, glibc maps
  // large blocks afresh and hands freed memory back, and the page faults took 12% of
  // `orslam simulate` (perf; 100 frames x 2 cameras: 5.7-6.1 -> 3.5-3.9 s).
  orslam::keep_freed_heap_memory();
  CLI::App app{"orslam: semantic RGB-D SLAM for surgical robots in the operating room"};
  app.require_subcommand(1);
  auto& registry = orslam::cli::command_registry();
  std::sort(registry.begin(), registry.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::map<CLI::App*, orslam::cli::CommandAction> actions;
  for (const auto& command : registry) {
    CLI::App* sub = app.add_subcommand(command.name, command.description);
    actions[sub] = command.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help exits 0; every mistake on the command line 2, as bad input in a file does
    // (CLI11's own codes run from 104 to 109).
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const auto& [sub, action] : actions) {
      if (sub->parsed()) return action();
    }
  } catch (const orslam::Error& e) {
    fmt::print(stderr, "orslam: error: {}\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that cannot be made or written (a file where a folder goes,
    // no permission): their input, not ours.
    fmt::print(stderr, "orslam: error: {}: {}\n", e.path1().string(), e.code().message());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "orslam: internal error: {}\n", e.what());
    return 3;
  }
  return 1;
}
