#pragma once
// Voxel hashing: integer voxel coordinates packed into 63 bits (21 per axis,
// +-2^20 voxels, i.e. +-10 km at 10 mm) and an open-addressing hash table from
// packed key to a dense index. Faster than std::unordered_map by avoiding a node
// allocation per voxel; used by the voxel grid, the kNN grid and the semantic map.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace orslam::recon {

using VoxelKey = std::uint64_t;

// Voxel of p for cells of size 1/inverse_size. Throws DegenerateInputError for a
// non-finite point or one outside the +-2^20 voxel range.
Eigen::Vector3i voxel_coordinates(const Eigen::Vector3f& p, float inverse_size);
VoxelKey pack_voxel(const Eigen::Vector3i& voxel);

class VoxelIndex {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  explicit VoxelIndex(std::size_t expected_size = 0);

  // Index stored for key, or kNone.
  std::uint32_t find(VoxelKey key) const;
  // Index for key; when absent stores value_if_new and returns it.
  std::uint32_t insert(VoxelKey key, std::uint32_t value_if_new);

  std::size_t size() const { return size_; }
  void clear();
  void reserve(std::size_t expected_size);

 private:
  static constexpr VoxelKey kEmpty = ~VoxelKey{0};  // never produced by pack_voxel (bit 63 unused)
  std::size_t slot(VoxelKey key) const;
  void rehash(std::size_t capacity);

  std::vector<VoxelKey> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t size_ = 0;
  std::size_t mask_ = 0;
};

}  // namespace orslam::recon
