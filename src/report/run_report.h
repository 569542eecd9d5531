#pragma once
// `orslam report`: one HTML page of an `orslam run` (DESIGN.md's "report" output): the
// run's facts, its figures beside the paper's Tables I and II, each camera's, the table's
// pose and the fused cloud from above and the side, the timing, the paper's Fig. 6 and per camera its trajectory error, its DICE over
// the evaluated frames and a typical and the worst frame's masks against the truth, and
// the run's warnings. Read from the run's folder (metrics.json, run.log, trajectories,
// masks) and the sequence's ground truth; written to RUN/report.html with its figures
// in RUN/report/.
#include <filesystem>
#include <string>
#include <vector>

namespace orslam::report {

struct ReportResult {
  std::filesystem::path html;
  std::vector<std::string> left_out;  // figures the report could not draw, each with why
};

// rig: the run's sequence (empty: the one metrics.json names). InputError naming
// metrics.json when the folder holds no run.
ReportResult write_run_report(const std::filesystem::path& run_dir, const std::filesystem::path& rig = {});

}  // namespace orslam::report
