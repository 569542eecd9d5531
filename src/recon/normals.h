#pragma once
// Surface normals by PCA of each point's neighbourhood (the point and its k nearest
// neighbours; eigenvector of the smallest covariance eigenvalue), as PCL's
// NormalEstimation and Open3D's EstimateNormals with a kNN search.
#include <cstdint>
#include <optional>
#include <span>

#include "recon/point_cloud.h"

namespace orslam::recon {

struct NormalOptions {
  int k = 20;
  // When set, normals are flipped to face this point (e.g. the camera centre).
  std::optional<Eigen::Vector3f> viewpoint;
  void validate() const;
};

// Unit normal of the neighbourhood (centre + neighbours), from the 3x3 covariance.
Eigen::Vector3f neighbourhood_normal(const Points& points, std::uint32_t centre, std::span<const std::uint32_t> neighbours);

Normals estimate_normals(const Points& points, const NormalOptions& options = {});

}  // namespace orslam::recon
