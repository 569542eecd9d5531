#include "recon/voxel_hash.h"

#include <algorithm>
#include <bit>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam::recon {

namespace voxel_detail {
void throw_out_of_range(const Eigen::Vector3f& p) {
  throw DegenerateInputError(fmt::format("point ({}, {}, {}) is not finite or outside the voxel range", p.x(), p.y(), p.z()));
}
}  // namespace voxel_detail

VoxelIndex::VoxelIndex(std::size_t expected_size) { reserve(expected_size); }

void VoxelIndex::clear() {
  std::fill(slots_.begin(), slots_.end(), Slot{});
  size_ = 0;
}

void VoxelIndex::reserve(std::size_t expected_size) {
  const std::size_t capacity = std::bit_ceil(std::max<std::size_t>(64, expected_size * 2));
  if (capacity > slots_.size()) rehash(capacity);
}

void VoxelIndex::grow() { rehash(std::max<std::size_t>(64, slots_.size() * 2)); }

void VoxelIndex::rehash(std::size_t capacity) {
  std::vector<Slot> old(capacity);
  old.swap(slots_);
  mask_ = capacity - 1;
  size_ = 0;
  for (const Slot& s : old) {
    if (s.key != kEmpty) insert(s.key, s.value);
  }
}

}  // namespace orslam::recon
