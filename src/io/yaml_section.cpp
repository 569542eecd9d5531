#include "io/yaml_section.h"

#include <algorithm>
#include <string_view>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace orslam {
namespace {

std::size_t line_of(const YAML::Node& node) {
  return node.Mark().line >= 0 ? static_cast<std::size_t>(node.Mark().line + 1) : 0;
}

}  // namespace

YamlSection::YamlSection(const YAML::Node& node, std::filesystem::path path, std::string where)
    : path_(std::move(path)), where_(std::move(where)) {
  if (!node) return;  // an absent key's node is invalid: every use but this test throws
  node_ = node;
  if (!node_.IsMap() && !node_.IsNull()) {
    const std::string_view key = std::string_view(where_).substr(0, where_.empty() ? 0 : where_.size() - 1);  // no '.'
    throw InputError(path_, line_of(node_), key.empty() ? std::string("the file must be a mapping")
                                                        : fmt::format("'{}' must be a mapping", key));
  }
}

YAML::Node YamlSection::take(const std::string& key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return static_cast<const YAML::Node&>(node_)[key];
}

void YamlSection::reject_unknown_keys() const {
  if (!node_.IsMap()) return;
  for (const auto& entry : node_) {
    const auto key = entry.first.as<std::string>();
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    throw InputError(path_, line_of(entry.first),
                     fmt::format("unknown key '{}{}' (known here: {})", where_, key, fmt::join(known_, ", ")));
  }
}

InputError YamlSection::error_at(const std::string& key, const std::string& problem) const {
  if (!node_.IsMap()) return InputError(path_, line_of(node_), problem);
  const YAML::Node value = static_cast<const YAML::Node&>(node_)[key];
  return InputError(path_, value ? line_of(value) : line_of(node_), problem);
}

InputError YamlSection::bad_value(const std::string& key, const YAML::Node& value) const {
  return InputError(path_, line_of(value), fmt::format("bad value for '{}{}'", where_, key));
}

InputError YamlSection::not_finite(const std::string& key, const YAML::Node& value) const {
  return InputError(path_, line_of(value), fmt::format("'{}{}' must be a finite number", where_, key));
}

void read_thread_priority(YamlSection& section, const std::string& key, ThreadPriority& value) {
  section.read_parsed(key, value,
                      [&](const std::string& text) { return ThreadPriority::parse(text, section.where() + key); });
}

}  // namespace orslam
