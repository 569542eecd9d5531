#include "recon/point_cloud.h"

namespace orslam::recon {

Points transform_points(const Pose& a_from_b, const Points& points_b) {
  const Eigen::Matrix3f rotation = a_from_b.rotation().cast<float>();
  const Eigen::Vector3f translation = a_from_b.translation().cast<float>();
  Points points_a;
  points_a.reserve(points_b.size());
  for (const Eigen::Vector3f& p : points_b) points_a.push_back(rotation * p + translation);
  return points_a;
}

Normals transform_normals(const Pose& a_from_b, const Normals& normals_b) {
  const Eigen::Matrix3f rotation = a_from_b.rotation().cast<float>();
  Normals normals_a;
  normals_a.reserve(normals_b.size());
  for (const Eigen::Vector3f& n : normals_b) normals_a.push_back(rotation * n);
  return normals_a;
}

}  // namespace orslam::recon
