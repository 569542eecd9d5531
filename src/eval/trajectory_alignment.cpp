#include "eval/trajectory_alignment.h"

#include "io/association.h"

namespace orslam {

std::vector<PosePair> associate_trajectories(const Trajectory& gt, const Trajectory& est, double max_difference,
                                             double offset) {
  std::vector<double> gt_t, est_t;
  gt_t.reserve(gt.size());
  est_t.reserve(est.size());
  for (const auto& p : gt) gt_t.push_back(p.timestamp);
  for (const auto& p : est) est_t.push_back(p.timestamp);
  const std::vector<IndexPair> matches = associate_timestamps(gt_t, est_t, max_difference, offset);
  std::vector<PosePair> pairs;
  pairs.reserve(matches.size());
  for (const IndexPair& m : matches) {
    pairs.push_back({gt[m.a].timestamp, est[m.b].timestamp, gt[m.a].pose, est[m.b].pose});
  }
  return pairs;
}

}  // namespace orslam
