#pragma once
// Relative pose error (Sturm et al. 2012). For every associated pose i, the
// associated pose j whose timestamp (unit s), index (f) or travelled ground-truth
// distance (m) is closest to i's plus delta; i is skipped when none lies within half
// the median step between poses (for f: unless j = i + delta), so every pair spans
// delta to within a step, at the trajectory's end and across tracking gaps too. Error
//   E = (G_i^-1 G_j)^-1 (P_i^-1 P_j),
// translation |t_E| (m) and rotation angle of E (degrees). With unit s and delta 1
// the rotation figures are deg/s, as the paper reports them.
#include <string>
#include <vector>

#include "eval/trajectory_alignment.h"
#include "io/trajectory.h"

namespace orslam {

enum class RpeUnit { seconds, frames, metres };

struct RpeOptions {
  double delta = 1.0;
  RpeUnit unit = RpeUnit::seconds;
  double max_difference = 0.02;
  double offset = 0.0;

  void validate() const;  // throws ConfigError
};

RpeUnit parse_rpe_unit(const std::string& text);  // "s", "f", "m"
std::string to_string(RpeUnit unit);

struct RpeResult {
  double trans_rmse = 0.0, trans_mean = 0.0;      // m
  double rot_rmse_deg = 0.0, rot_mean_deg = 0.0;  // degrees
  std::size_t pairs = 0;
  std::vector<double> trans_errors, rot_errors_deg;
  std::vector<std::pair<std::size_t, std::size_t>> index_pairs;  // (i, j) into the associated poses
};

// Throws DegenerateInputError when fewer than 2 poses associate or no pair (i, j) exists.
RpeResult compute_rpe(const Trajectory& gt, const Trajectory& est, const RpeOptions& options = {});

}  // namespace orslam
