#include "recon/voxel_grid.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam::recon {

void VoxelGridOptions::validate() const {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size)) {
    throw ConfigError(fmt::format("voxel_size {} must be positive", voxel_size));
  }
}

Points voxel_downsample(const Points& points, const VoxelGridOptions& options) {
  VoxelAccumulator accumulator(options);
  accumulator.add(points);
  return accumulator.centroids();
}

VoxelAccumulator::VoxelAccumulator(const VoxelGridOptions& options)
    : options_(options), inverse_size_(0.0f) {
  options_.validate();
  inverse_size_ = static_cast<float>(1.0 / options_.voxel_size);
}

std::uint32_t VoxelAccumulator::add(const Eigen::Vector3f& point, double weight) {
  const VoxelKey key = pack_voxel(voxel_coordinates(point, inverse_size_));
  const auto next = static_cast<std::uint32_t>(sums_.size());
  const std::uint32_t voxel = index_.insert(key, next);
  if (voxel == next) {
    keys_.push_back(key);
    sums_.push_back(point.cast<double>() * weight);
    weights_.push_back(weight);
  } else {
    sums_[voxel] += point.cast<double>() * weight;
    weights_[voxel] += weight;
  }
  return voxel;
}

void VoxelAccumulator::add(const Points& points) {
  index_.reserve(index_.size() + points.size() / 2);
  for (const Eigen::Vector3f& p : points) {
    if (p.allFinite()) add(p);
  }
}

Points VoxelAccumulator::centroids() const {
  Points result;
  centroids(result);
  return result;
}

void VoxelAccumulator::centroids(Points& out) const {
  out.resize(sums_.size());
  for (std::size_t i = 0; i < sums_.size(); ++i) out[i] = centroid(i);
}

void VoxelAccumulator::keep(const std::vector<std::uint8_t>& flags) {
  if (flags.size() != sums_.size()) {
    throw DegenerateInputError(fmt::format("keep: {} flags for {} voxels", flags.size(), sums_.size()));
  }
  keep_flagged(keys_, flags);
  keep_flagged(sums_, flags);
  keep_flagged(weights_, flags);
  index_.clear();
  index_.reserve(keys_.size());
  for (std::size_t i = 0; i < keys_.size(); ++i) index_.insert(keys_[i], static_cast<std::uint32_t>(i));
}

void VoxelAccumulator::reserve(std::size_t voxels) {
  index_.reserve(voxels);
  keys_.reserve(voxels);
  sums_.reserve(voxels);
  weights_.reserve(voxels);
}

void VoxelAccumulator::clear() {
  index_.clear();
  keys_.clear();
  sums_.clear();
  weights_.clear();
}

}  // namespace orslam::recon
