#pragma once
// Sequences simulated once per test binary run, shared by the tests.
#include <filesystem>
#include <set>
#include <string>

#include "core/testing/process_scratch.h"
#include "sim/simulate.h"

namespace orslam::sim::testing {

inline SimOptions small_options(const std::string& preset, int frames, int width, int height) {
  SimOptions o;
  o.preset = preset;
  o.frames = frames;
  o.width = width;
  o.height = height;
  o.seed = 7;
  o.quiet = true;
  o.texture_dir = std::filesystem::path(ORSLAM_SHARED_DATA) / "textures";
  return o;
}

// Simulates the first time it is asked for in this process, into a folder of this
// process's own (core/testing/process_scratch.h).
inline const std::filesystem::path& simulated(const std::string& name, const SimOptions& options) {
  static std::set<std::string> done;
  const std::filesystem::path& dir = test::process_scratch("sim/" + name);
  if (done.insert(name).second) simulate(options, dir);
  return dir;
}

}  // namespace orslam::sim::testing
