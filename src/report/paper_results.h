#pragma once
// The paper's own figures (Gao, Rabindran, Mohareri): Table I (ATE, RPE) and Table II
// (table DICE), and a run's beside them, as the demo prints and the run report shows them.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace orslam::report {

constexpr double kPaperAteMm = 11.4, kPaperAteStdMm = 1.9;
constexpr double kPaperRpeDegS = 1.53, kPaperRpeStdDegS = 0.48;
constexpr double kPaperDiceNetwork = 0.814, kPaperDiceSlam = 0.858, kPaperDiceFused = 0.902;

struct PaperRow {
  int table = 1;      // the paper's Table I (trajectory) or II (table DICE)
  std::string label;  // "ATE (mm)", "RPE (deg/s)"; "single frame (network)", "one camera's SLAM", "fused cameras"
  std::string paper, ours;  // ours: the mean over the run's cameras, "-" where none has it
};

// The rows of both tables for a run's metrics.json, Table I's first.
std::vector<PaperRow> paper_comparison(const nlohmann::json& metrics);

}  // namespace orslam::report
