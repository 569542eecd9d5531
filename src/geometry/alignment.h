#pragma once
// Least-squares alignment of corresponding point sets (Umeyama 1991; Horn 1987
// for the rotation): finds dst ≈ s * R * src + t.
#include <vector>

#include <Eigen/Core>

#include "geometry/se3.h"

namespace orslam {

struct Sim3 {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return scale * (rotation * p) + translation; }
  Pose rigid() const { return make_pose(rotation, translation); }
};

// dst_from_src. Points as columns (3 x N). With estimate_scale false, scale = 1 (SE(3)).
// Throws DegenerateInputError when fewer than 3 points are given or they are all equal.
Sim3 align_umeyama(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, bool estimate_scale);

}  // namespace orslam
