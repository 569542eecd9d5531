// orslam config: the configuration `orslam run --config FILE` would use, as YAML with
// every key (the defaults, with FILE's keys over them). A template to edit, and a check
// of a file before a long run: unknown keys and bad values fail as they would in run.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "command.h"
#include "io/yaml_util.h"
#include "pipeline/pipeline_options.h"

namespace orslam::cli {
namespace {

struct ConfigArgs {
  std::string config, out;
};

const CommandRegistration kConfig{
    "config", "Print (or write) the full configuration of orslam run: the defaults, or a --config file over them",
    [](CLI::App& sub) {
      auto args = std::make_shared<ConfigArgs>();
      sub.add_option("--config", args->config, "pipeline YAML to check and complete with the defaults");
      sub.add_option("--out", args->out, "write the YAML here instead of printing it");
      return [args]() {
        const pipeline::PipelineOptions options =
            args->config.empty() ? pipeline::PipelineOptions{} : pipeline::read_pipeline_options(args->config);
        const YAML::Node yaml = pipeline::pipeline_options_to_yaml(options);
        if (args->out.empty()) {
          YAML::Emitter out;
          out << yaml;
          fmt::print("{}\n", out.c_str());
        } else {
          save_yaml_file(args->out, yaml);
          fmt::print("config: wrote {}\n", args->out);
        }
        return 0;
      };
    }};

}  // namespace
}  // namespace orslam::cli
