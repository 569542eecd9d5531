#include "report/metrics_values.h"

#include <fmt/format.h>

namespace orslam::report {

const nlohmann::json* number_at(const nlohmann::json& j, const std::vector<std::string>& path) {
  const nlohmann::json* at = &j;
  for (const std::string& key : path) {
    if (!at->is_object() || !at->contains(key)) return nullptr;
    at = &(*at)[key];
  }
  return at->is_number() ? at : nullptr;
}

std::optional<double> camera_mean(const nlohmann::json& metrics, const std::vector<std::string>& path) {
  if (!metrics.contains("cameras")) return std::nullopt;
  double sum = 0.0;
  int n = 0;
  for (const auto& [name, c] : metrics.at("cameras").items()) {
    if (const nlohmann::json* at = number_at(c, path)) sum += at->get<double>(), ++n;
  }
  return n > 0 ? std::optional(sum / n) : std::nullopt;
}

std::string format_or_dash(const std::optional<double>& value, double scale, const char* format) {
  return value ? fmt::format(fmt::runtime(format), *value * scale) : std::string("-");
}

}  // namespace orslam::report
