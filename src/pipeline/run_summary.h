#pragma once
// Human-readable summary of a run's metrics.json (printed by `orslam run` and `orslam demo`).
#include <string>

#include <nlohmann/json.hpp>

namespace orslam::pipeline {

std::string format_run_summary(const nlohmann::json& metrics);

}  // namespace orslam::pipeline
