// `orslam simulate`: synthetic OR rig sequences with ground truth (issue 3).
#include <fmt/format.h>

#include "command.h"
#include "sim/simulate.h"

namespace {

struct SimulateArgs {
  std::string out;
  std::string preset;
  int frames = 0;
  std::uint64_t seed = 0;
  int width = 0, height = 0, people = 0, base_cameras = 0, op_cameras = 0;
  std::string config;
  bool quiet = false;
};

const orslam::cli::CommandRegistration kSimulate{
    "simulate", "Write a synthetic OR rig sequence with ground truth", [](CLI::App& sub) {
      auto args = std::make_shared<SimulateArgs>();
      sub.add_option("--out", args->out, "output folder of the rig sequence")->required();
      auto* preset = sub.add_option("--preset", args->preset, "static (default: no people) | dynamic | lowlight | calibration");
      auto* frames = sub.add_option("--frames", args->frames, "frames per camera (default 300; calibration: 10)");
      auto* seed = sub.add_option("--seed", args->seed, "random seed (default 1)");
      auto* width = sub.add_option("--width", args->width, "image width (default 1280)");
      auto* height = sub.add_option("--height", args->height, "image height (default 720)");
      auto* people = sub.add_option("--people", args->people, "people in the room (preset default: 0 or 3)");
      auto* base_cameras = sub.add_option("--base-cameras", args->base_cameras, "cameras on the robot base, 1 or 2 (default 1)");
      auto* op_cameras = sub.add_option("--op-cameras", args->op_cameras, "cameras on the OP link, 1 or 2 (default 1)");
      sub.add_option("--config", args->config, "YAML file overriding any option by field name");
      sub.add_flag("--quiet", args->quiet, "no progress output");
      return [args, preset, frames, seed, width, height, people, base_cameras, op_cameras]() {
        orslam::sim::SimOptions options;
        // Defaults, then the config file, then flags given on the command line.
        if (!args->config.empty()) orslam::sim::apply_options_yaml(options, args->config);
        if (preset->count()) options.preset = args->preset;
        if (frames->count()) options.frames = args->frames;
        if (seed->count()) options.seed = args->seed;
        if (width->count()) options.width = args->width;
        if (height->count()) options.height = args->height;
        if (people->count()) options.people = args->people;
        if (base_cameras->count()) options.base_cameras = args->base_cameras;
        if (op_cameras->count()) options.op_cameras = args->op_cameras;
        if (args->quiet) options.quiet = true;
        const orslam::sim::SimSummary s = orslam::sim::simulate(options, args->out);
        if (!options.quiet) {
          fmt::print(stderr, "simulate: {} frames x {} cameras{} -> {} in {:.1f} s\n", s.frames, s.cameras,
                     s.captures ? fmt::format(", {} calibration captures ({} seen by base)", s.captures, s.base_captures) : "",
                     args->out, s.seconds);
        }
        return 0;
      };
    }};

}  // namespace
