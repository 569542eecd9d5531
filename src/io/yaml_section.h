#pragma once
// One mapping of a config file, read key by key. Every read marks its key as known, and
// reject_unknown_keys() fails on any other key, so a misspelt option is an error that
// names the file, the line and the key instead of a setting quietly left at its default.
#include <cmath>
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "core/thread_priority.h"
#include "io/yaml_util.h"

namespace orslam {

class YamlSection {
 public:
  // `where` prefixes keys in messages ("semantic_map."). An absent node is an empty
  // section; InputError when the node is there but not a mapping.
  YamlSection(const YAML::Node& node, std::filesystem::path path, std::string where = "");

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  // value = node[key] as T when the key is there (true); InputError on a value that is
  // not a T, or for numbers, .nan or .inf (YAML reads them; no setting means them).
  template <typename T>
  bool read(const std::string& key, T& value) {
    const YAML::Node v = take(key);
    if (!v) return false;
    try {
      value = v.as<T>();
    } catch (const YAML::Exception&) {
      throw bad_value(key, v);
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) throw not_finite(key, v);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      for (double x : value) {
        if (!std::isfinite(x)) throw not_finite(key, v);
      }
    }
    return true;
  }

  // read(), with InputError "missing key" when the key is absent.
  template <typename T>
  void read_required(const std::string& key, T& value) {
    if (!read(key, value)) throw error_at(key, fmt::format("missing key '{}{}'", where_, key));
  }

  // section[key], a text, through parse (which throws ConfigError for a bad one) into value
  // when the key is there (true); the ConfigError becomes an InputError at the key's line.
  template <typename T, typename Parse>
  bool read_parsed(const std::string& key, T& value, Parse&& parse) {
    std::string text;
    if (!read(key, text)) return false;
    try {
      value = parse(text);
    } catch (const ConfigError& e) {
      throw error_at(key, e.what());
    }
    return true;
  }

  // The node at key, for a reader that parses it itself (null when absent).
  YAML::Node take(const std::string& key);
  // The mapping at key as a section of its own.
  YamlSection section(const std::string& key) { return {take(key), path_, where_ + key + "."}; }

  // InputError naming the first key no read asked for, and the keys the section takes.
  void reject_unknown_keys() const;

  // InputError(path, line of key, "<problem>") for a value the reader found wrong.
  InputError error_at(const std::string& key, const std::string& problem) const;
  InputError bad_value(const std::string& key, const YAML::Node& value) const;
  InputError not_finite(const std::string& key, const YAML::Node& value) const;
  const std::filesystem::path& path() const { return path_; }
  const std::string& where() const { return where_; }

 private:
  YAML::Node node_;
  std::filesystem::path path_;
  std::string where_;
  std::vector<std::string> known_;
};

// Visitors for field tables (`v("key", field)` for each option of a section), so that one
// table serves the reader and the writer: yaml_reader(section) reads each key that is
// there, yaml_writer(node) writes every field.
inline auto yaml_reader(YamlSection& section) {
  return [&section](const char* key, auto& field) { section.read(key, field); };
}
inline auto yaml_writer(YAML::Node& node) {
  return [&node](const char* key, const auto& field) {
    if constexpr (std::is_same_v<std::decay_t<decltype(field)>, double>) {
      node[key] = yaml_number(field);  // 0.03, not 0.029999999999999999
    } else {
      node[key] = field;
    }
  };
}

// section[key] as a thread priority ("idle" or a nice value 0..19) into value when the key
// is there; InputError naming file, line and key for anything else.
void read_thread_priority(YamlSection& section, const std::string& key, ThreadPriority& value);

}  // namespace orslam
