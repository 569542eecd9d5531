#include "report/paper_results.h"

#include <fmt/format.h>

#include "report/metrics_values.h"

namespace orslam::report {

std::vector<PaperRow> paper_comparison(const nlohmann::json& metrics) {
  const auto ours = [&](const std::vector<std::string>& path, double scale, const char* format) {
    return format_or_dash(camera_mean(metrics, path), scale, format);
  };
  return {
      {1, "ATE (mm)", fmt::format("{:.1f} ± {:.1f}", kPaperAteMm, kPaperAteStdMm),
       ours({"ate", "rmse"}, 1000.0, "{:.1f}") + " ± " + ours({"ate", "std"}, 1000.0, "{:.1f}")},
      {1, "RPE (deg/s)", fmt::format("{:.2f} ± {:.2f}", kPaperRpeDegS, kPaperRpeStdDegS),
       ours({"rpe", "rot_rmse_deg"}, 1.0, "{:.2f}") + " (rmse)"},
      {2, "single frame (network)", fmt::format("{:.3f}", kPaperDiceNetwork), ours({"dice", "network", "mean"}, 1.0, "{:.3f}")},
      {2, "one camera's SLAM", fmt::format("{:.3f}", kPaperDiceSlam), ours({"dice", "slam", "mean"}, 1.0, "{:.3f}")},
      {2, "fused cameras", fmt::format("{:.3f}", kPaperDiceFused), ours({"dice", "fused", "mean"}, 1.0, "{:.3f}")},
  };
}

}  // namespace orslam::report
