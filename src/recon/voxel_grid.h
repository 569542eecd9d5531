#pragma once
// Voxel-grid downsampling (paper: 10 mm voxels): one point per occupied voxel, the
// centroid of the points inside it, like PCL's VoxelGrid and Open3D's
// VoxelDownSample. VoxelAccumulator keeps the running sums so a map can be merged
// and voxelized incrementally (each new point costs one hash look-up).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "recon/point_cloud.h"
#include "recon/voxel_hash.h"

namespace orslam::recon {

struct VoxelGridOptions {
  double voxel_size = 0.01;  // metres (paper: 10 mm)
  void validate() const;
};

// Centroid per occupied voxel, in order of each voxel's first point. Non-finite points are skipped.
Points voxel_downsample(const Points& points, const VoxelGridOptions& options = {});

class VoxelAccumulator {
 public:
  explicit VoxelAccumulator(const VoxelGridOptions& options = {});

  // Adds a point with a weight (the number of raw points it stands for); returns its voxel's index.
  std::uint32_t add(const Eigen::Vector3f& point, double weight = 1.0);
  void add(const Points& points);

  std::size_t size() const { return sums_.size(); }
  Eigen::Vector3f centroid(std::size_t voxel) const { return (sums_[voxel] / weights_[voxel]).cast<float>(); }
  double weight(std::size_t voxel) const { return weights_[voxel]; }
  Points centroids() const;
  void centroids(Points& out) const;  // into out (replaced), reusing its memory

  // Keeps the voxels whose flag is non-zero (flags.size() == size()), in order.
  void keep(const std::vector<std::uint8_t>& flags);
  void clear();  // keeps the memory: an accumulator reused per frame touches no fresh pages
  // Room for this many voxels without growing: a fresh accumulator filled with a known
  // number of points skips the hash's rehashes on the way (the fusion's: ~0.7% of a run).
  void reserve(std::size_t voxels);
  const VoxelGridOptions& options() const { return options_; }

 private:
  VoxelGridOptions options_;
  float inverse_size_;
  VoxelIndex index_;
  std::vector<VoxelKey> keys_;
  std::vector<Eigen::Vector3d> sums_;  // double: a voxel may sum thousands of observations
  std::vector<double> weights_;
};

}  // namespace orslam::recon
