#pragma once
// k-d tree over a point vector (nanoflann), for nearest-neighbour queries from
// many threads at once (queries are const and thread-safe).
#include <cstdint>
#include <memory>
#include <vector>

#include "recon/point_cloud.h"

namespace orslam::recon {

class KdTree {
 public:
  // Keeps a reference to points: they must outlive the tree and stay unchanged.
  explicit KdTree(const Points& points);
  ~KdTree();
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  // Nearest point to query: index and squared distance; false when the cloud is empty.
  bool nearest(const Eigen::Vector3f& query, std::uint32_t& index, float& squared_distance) const;
  // The k nearest points (fewer when the cloud is smaller), sorted by distance.
  // Returns the count written to indices/squared_distances (each of size >= k).
  std::size_t knn(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* indices, float* squared_distances) const;

  std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace orslam::recon
