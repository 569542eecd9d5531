#include "io/yaml_util.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam {

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "file not found");
  try {
    return YAML::LoadFile(path.string());
  } catch (const YAML::ParserException& e) {
    throw InputError(path, static_cast<std::size_t>(e.mark.line + 1), "YAML syntax error: " + e.msg);
  } catch (const YAML::BadFile&) {
    throw InputError(path, "cannot be read");
  }
}

Pose yaml_pose(const YAML::Node& node, const std::filesystem::path& path, const std::string& key) {
  const std::size_t line = static_cast<std::size_t>(node.Mark().line + 1);
  if (!node.IsSequence() || node.size() != 7) {
    throw InputError(path, line, fmt::format("'{}' must be [tx, ty, tz, qx, qy, qz, qw]", key));
  }
  std::array<double, 7> v{};
  try {
    for (std::size_t i = 0; i < 7; ++i) v[i] = node[i].as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(path, line, fmt::format("'{}' has a non-numeric entry", key));
  }
  if (!std::ranges::all_of(v, [](double x) { return std::isfinite(x); })) {
    throw InputError(path, line, fmt::format("'{}' has an entry that is not a finite number", key));
  }
  if (Eigen::Vector4d(v[3], v[4], v[5], v[6]).norm() < 1e-9) {
    throw InputError(path, line, fmt::format("'{}' has a zero quaternion", key));
  }
  return pose_from_array(v);
}

YAML::Node yaml_number(double value) { return YAML::Node(fmt::format("{}", value)); }

YAML::Node yaml_flow_list(const std::vector<int>& values) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int v : values) n.push_back(v);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node yaml_number_list(const std::vector<double>& values) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double v : values) n.push_back(yaml_number(v));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node pose_to_yaml(const Pose& pose) {
  const auto tq = pose_to_tq(pose);
  return yaml_number_list(std::vector<double>(tq.begin(), tq.end()));
}

void save_yaml_file(const std::filesystem::path& path, const YAML::Node& node) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  YAML::Emitter emitter;
  emitter << node;
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot be written");
  out << emitter.c_str() << '\n';
}

}  // namespace orslam
