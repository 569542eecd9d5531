#pragma once
// YAML files: loading with the syntax error's line, poses, numbers written exactly, saving.
// Reading a mapping key by key, unknown keys rejected: io/yaml_section.h.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "geometry/se3.h"

namespace orslam {

// Loads a YAML file; InputError with the parser's line on a syntax error.
YAML::Node load_yaml_file(const std::filesystem::path& path);

// A pose written as [tx, ty, tz, qx, qy, qz, qw].
Pose yaml_pose(const YAML::Node& node, const std::filesystem::path& path, const std::string& key);
YAML::Node pose_to_yaml(const Pose& pose);
// A number written with the shortest text that reads back exactly (e.g. 0.3, not 0.29999999999999999).
YAML::Node yaml_number(double value);
// A flow-style list of numbers.
YAML::Node yaml_number_list(const std::vector<double>& values);
// A flow-style list of integers, like the number lists: [256, 256].
YAML::Node yaml_flow_list(const std::vector<int>& values);

// Writes with a flow-style sequence for pose lists; creates parent folders.
void save_yaml_file(const std::filesystem::path& path, const YAML::Node& node);

}  // namespace orslam
