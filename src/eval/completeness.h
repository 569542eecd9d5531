#pragma once
// Reconstruction completeness over a run, the paper's Fig. 6: after each keyframe, the
// points of every camera's cloud and of the fused cloud as fractions of the final fused
// cloud (orslam run's metrics.json `completeness`), as a table and a plot.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace orslam {

struct CompletenessStep {
  double timestamp = 0.0;
  std::string keyframe_of;       // the camera whose keyframe this is
  std::vector<double> cameras;   // per CompletenessCurve::cameras
  double fused = 0.0;
};

struct CompletenessCurve {
  std::vector<std::string> cameras;
  std::vector<CompletenessStep> steps;  // in time order
  std::size_t final_fused_points = 0;
};

// InputError naming the file when it is no run's metrics.json (no `completeness`, or
// entries without the fields above).
CompletenessCurve read_completeness(const std::filesystem::path& metrics_json);
// The same from metrics.json parsed already (metrics_json: the file, for the errors).
CompletenessCurve completeness_from_json(const nlohmann::json& metrics, const std::filesystem::path& metrics_json);

// Step lines over the time since the first keyframe, one per camera and the fused one.
// SVG or PNG by the extension; Error when gnuplot is missing or fails.
void write_completeness_plot(const std::filesystem::path& output, const CompletenessCurve& curve, const std::string& title);

}  // namespace orslam
