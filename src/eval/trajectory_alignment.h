#pragma once
// Pairs of ground-truth and estimated poses associated by timestamp, shared by
// ATE and RPE (TUM evaluate_ate.py semantics: offset added to the estimate's
// timestamps, greedy nearest association within max_difference).
#include <vector>

#include "io/trajectory.h"

namespace orslam {

struct PosePair {
  double gt_timestamp = 0.0;
  double est_timestamp = 0.0;
  Pose gt = Pose::Identity();
  Pose est = Pose::Identity();
};

std::vector<PosePair> associate_trajectories(const Trajectory& gt, const Trajectory& est, double max_difference,
                                             double offset);

}  // namespace orslam
