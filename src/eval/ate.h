#pragma once
// Absolute trajectory error (Sturm et al. 2012, TUM evaluate_ate.py): associate
// timestamps, align the estimate onto the ground truth (Horn/Umeyama, SE(3) or
// with --scale Sim(3)), statistics of the translational residuals in metres.
#include <vector>

#include "eval/statistics.h"
#include "eval/trajectory_alignment.h"
#include "geometry/alignment.h"
#include "io/trajectory.h"

namespace orslam {

struct AteOptions {
  double max_difference = 0.02;  // s
  double offset = 0.0;           // s, added to the estimate's timestamps
  bool estimate_scale = false;   // Sim(3) instead of SE(3)

  void validate() const;  // throws ConfigError
};

struct AteResult {
  ErrorStatistics error;  // translational residuals (m); error.count = associated pairs
  Sim3 gt_from_est;       // the alignment
  std::vector<PosePair> pairs;
  std::vector<Eigen::Vector3d> aligned_positions;  // gt_from_est * est position, per pair
  std::vector<double> residuals;                   // |aligned - gt| per pair (m)
};

// Throws DegenerateInputError when fewer than 3 poses associate.
AteResult compute_ate(const Trajectory& gt, const Trajectory& est, const AteOptions& options = {});

}  // namespace orslam
