#include "recon/voxel_hash.h"

#include <bit>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam::recon {
namespace {
constexpr int kAxisBits = 21;
constexpr std::int64_t kAxisLimit = std::int64_t{1} << (kAxisBits - 1);
constexpr VoxelKey kAxisMask = (VoxelKey{1} << kAxisBits) - 1;
}  // namespace

Eigen::Vector3i voxel_coordinates(const Eigen::Vector3f& p, float inverse_size) {
  Eigen::Vector3i voxel;
  for (int axis = 0; axis < 3; ++axis) {
    const float scaled = std::floor(p[axis] * inverse_size);
    if (!std::isfinite(scaled) || scaled < -static_cast<float>(kAxisLimit) || scaled >= static_cast<float>(kAxisLimit)) {
      throw DegenerateInputError(
          fmt::format("point ({}, {}, {}) is not finite or outside the voxel range", p.x(), p.y(), p.z()));
    }
    voxel[axis] = static_cast<int>(scaled);
  }
  return voxel;
}

VoxelKey pack_voxel(const Eigen::Vector3i& v) {
  return ((static_cast<VoxelKey>(v.x()) & kAxisMask) << (2 * kAxisBits)) |
         ((static_cast<VoxelKey>(v.y()) & kAxisMask) << kAxisBits) | (static_cast<VoxelKey>(v.z()) & kAxisMask);
}

VoxelIndex::VoxelIndex(std::size_t expected_size) { reserve(expected_size); }

std::size_t VoxelIndex::slot(VoxelKey key) const {
  // splitmix64 finalizer: spreads neighbouring voxels over the table.
  key ^= key >> 30;
  key *= 0xbf58476d1ce4e5b9ull;
  key ^= key >> 27;
  key *= 0x94d049bb133111ebull;
  key ^= key >> 31;
  return static_cast<std::size_t>(key) & mask_;
}

std::uint32_t VoxelIndex::find(VoxelKey key) const {
  if (keys_.empty()) return kNone;
  for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
    if (keys_[i] == key) return values_[i];
    if (keys_[i] == kEmpty) return kNone;
  }
}

std::uint32_t VoxelIndex::insert(VoxelKey key, std::uint32_t value_if_new) {
  if ((size_ + 1) * 2 > keys_.size()) rehash(std::max<std::size_t>(64, keys_.size() * 2));
  for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
    if (keys_[i] == key) return values_[i];
    if (keys_[i] == kEmpty) {
      keys_[i] = key;
      values_[i] = value_if_new;
      ++size_;
      return value_if_new;
    }
  }
}

void VoxelIndex::clear() {
  std::fill(keys_.begin(), keys_.end(), kEmpty);
  size_ = 0;
}

void VoxelIndex::reserve(std::size_t expected_size) {
  const std::size_t capacity = std::bit_ceil(std::max<std::size_t>(64, expected_size * 2));
  if (capacity > keys_.size()) rehash(capacity);
}

void VoxelIndex::rehash(std::size_t capacity) {
  std::vector<VoxelKey> old_keys(capacity, kEmpty);
  std::vector<std::uint32_t> old_values(capacity, kNone);
  old_keys.swap(keys_);
  old_values.swap(values_);
  mask_ = capacity - 1;
  size_ = 0;
  for (std::size_t i = 0; i < old_keys.size(); ++i) {
    if (old_keys[i] != kEmpty) insert(old_keys[i], old_values[i]);
  }
}

}  // namespace orslam::recon
