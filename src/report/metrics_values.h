#pragma once
// Numbers out of an orslam run's metrics.json (pipeline/run_outputs.h writes it), for the
// demo's tables and the report.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace orslam::report {

// The number at the path of keys below j, or null (a key missing, or not a number).
const nlohmann::json* number_at(const nlohmann::json& j, const std::vector<std::string>& path);
// The mean over metrics["cameras"] of the number at the path below each camera, over the
// cameras that have it (nullopt: none has).
std::optional<double> camera_mean(const nlohmann::json& metrics, const std::vector<std::string>& path);
// The value times scale in the fmt format, "-" for none.
std::string format_or_dash(const std::optional<double>& value, double scale, const char* format);

}  // namespace orslam::report
