#include "eval/completeness.h"

#include <algorithm>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "eval/gnuplot.h"

namespace orslam {

CompletenessCurve read_completeness(const std::filesystem::path& metrics_json) {
  std::ifstream in(metrics_json);
  if (!in) throw InputError(metrics_json, "cannot be read");
  const nlohmann::json metrics = nlohmann::json::parse(in, nullptr, false);
  if (metrics.is_discarded()) throw InputError(metrics_json, "is not JSON");
  return completeness_from_json(metrics, metrics_json);
}

CompletenessCurve completeness_from_json(const nlohmann::json& metrics, const std::filesystem::path& metrics_json) {
  if (!metrics.contains("completeness") || !metrics["completeness"].contains("per_keyframe")) {
    throw InputError(metrics_json, "has no completeness.per_keyframe (an orslam run metrics.json has)");
  }
  CompletenessCurve curve;
  try {
    const nlohmann::json& completeness = metrics["completeness"];
    curve.final_fused_points = completeness.at("final_fused_points").get<std::size_t>();
    for (const nlohmann::json& row : completeness["per_keyframe"]) {
      if (curve.cameras.empty()) {
        for (const auto& [name, unused] : row.at("cameras").items()) curve.cameras.push_back(name);
      }
      CompletenessStep step;
      step.timestamp = row.at("timestamp").get<double>();
      step.keyframe_of = row.at("keyframe_of").get<std::string>();
      step.fused = row.at("fused").get<double>();
      for (const std::string& name : curve.cameras) step.cameras.push_back(row.at("cameras").at(name).get<double>());
      curve.steps.push_back(std::move(step));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(metrics_json, fmt::format("completeness: {}", e.what()));
  }
  if (curve.steps.empty()) throw InputError(metrics_json, "completeness.per_keyframe is empty (no keyframe was made)");
  return curve;
}

void write_completeness_plot(const std::filesystem::path& output, const CompletenessCurve& curve, const std::string& title) {
  const std::string terminal = gnuplot_terminal(output, 900, 520);
  if (curve.steps.empty()) throw DegenerateInputError("completeness plot: no keyframes");
  if (output.has_parent_path()) std::filesystem::create_directories(output.parent_path());
  // The data inline (a datablock): columns time, fused, then one per camera, in percent.
  std::string data = "$completeness << EOD\n";
  const double t0 = curve.steps.front().timestamp;
  for (const CompletenessStep& s : curve.steps) {
    data += fmt::format("{} {}", s.timestamp - t0, 100.0 * s.fused);
    for (double c : s.cameras) data += fmt::format(" {}", 100.0 * c);
    data += "\n";
  }
  data += "EOD\n";
  std::string plot = "plot $completeness using 1:2 with steps lw 2.5 lc rgb '#222222' title 'fused'";
  for (std::size_t c = 0; c < curve.cameras.size(); ++c) {
    plot += fmt::format(", '' using 1:{} with steps lw 1.5 title {}", c + 3, gnuplot_quoted(curve.cameras[c]));
  }
  const std::string script = fmt::format(
      "set terminal {}\nset output {}\n{}set title {}\n"
      "set xlabel 'time since the first keyframe [s]'\nset ylabel 'points, % of the final fused cloud'\n"
      "set yrange [0:*]\nset grid\nset key bottom right\n{}\n",
      terminal, gnuplot_quoted(output), data,
      gnuplot_quoted(fmt::format("{} (final fused cloud: {} points)", title, curve.final_fused_points)), plot);
  run_gnuplot(script, output);
}

}  // namespace orslam
