#include "eval/ate.h"

#include <fmt/format.h>

#include "core/error.h"

namespace orslam {

void AteOptions::validate() const {
  if (!(max_difference > 0.0)) throw ConfigError(fmt::format("max-diff must be positive, got {}", max_difference));
}

AteResult compute_ate(const Trajectory& gt, const Trajectory& est, const AteOptions& options) {
  options.validate();
  AteResult result;
  result.pairs = associate_trajectories(gt, est, options.max_difference, options.offset);
  const std::size_t n = result.pairs.size();
  if (n < 3) {
    throw DegenerateInputError(fmt::format(
        "only {} of {} estimated poses have a ground-truth pose within {} s (need 3); check timestamps and --offset", n,
        est.size(), options.max_difference));
  }
  Eigen::Matrix3Xd est_xyz(3, static_cast<Eigen::Index>(n)), gt_xyz(3, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    est_xyz.col(static_cast<Eigen::Index>(i)) = result.pairs[i].est.translation();
    gt_xyz.col(static_cast<Eigen::Index>(i)) = result.pairs[i].gt.translation();
  }
  result.gt_from_est = align_umeyama(est_xyz, gt_xyz, options.estimate_scale);
  result.aligned_positions.reserve(n);
  result.residuals.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d aligned = result.gt_from_est * Eigen::Vector3d(est_xyz.col(static_cast<Eigen::Index>(i)));
    result.aligned_positions.push_back(aligned);
    result.residuals.push_back((aligned - gt_xyz.col(static_cast<Eigen::Index>(i))).norm());
  }
  result.error = compute_statistics(result.residuals);
  return result;
}

}  // namespace orslam
