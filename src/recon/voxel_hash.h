#pragma once
// Voxel hashing: integer voxel coordinates packed into 63 bits (21 per axis,
// +-2^20 voxels, i.e. +-10 km at 10 mm) and an open-addressing hash table from
// packed key to a dense index. Faster than std::unordered_map by avoiding a node
// allocation per voxel; used by the voxel grid, the kNN grid and the semantic map.
// The look-ups are inline: a camera keyframe's update makes about a million of them
// (the kNN grid's blocks, the change bound's cells, ICP correspondences).
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace orslam::recon {

using VoxelKey = std::uint64_t;

namespace voxel_detail {
constexpr int kAxisBits = 21;
constexpr float kAxisLimit = static_cast<float>(std::int64_t{1} << (kAxisBits - 1));
constexpr VoxelKey kAxisMask = (VoxelKey{1} << kAxisBits) - 1;
[[noreturn]] void throw_out_of_range(const Eigen::Vector3f& p);
}  // namespace voxel_detail

// Voxel of p for cells of size 1/inverse_size. Throws DegenerateInputError for a
// non-finite point or one outside the +-2^20 voxel range.
inline Eigen::Vector3i voxel_coordinates(const Eigen::Vector3f& p, float inverse_size) {
  Eigen::Vector3i voxel;
  for (int axis = 0; axis < 3; ++axis) {
    const float scaled = std::floor(p[axis] * inverse_size);
    // Also false for NaN.
    if (!(scaled >= -voxel_detail::kAxisLimit && scaled < voxel_detail::kAxisLimit)) voxel_detail::throw_out_of_range(p);
    voxel[axis] = static_cast<int>(scaled);
  }
  return voxel;
}

inline VoxelKey pack_voxel(const Eigen::Vector3i& v) {
  using voxel_detail::kAxisBits, voxel_detail::kAxisMask;
  return ((static_cast<VoxelKey>(v.x()) & kAxisMask) << (2 * kAxisBits)) |
         ((static_cast<VoxelKey>(v.y()) & kAxisMask) << kAxisBits) | (static_cast<VoxelKey>(v.z()) & kAxisMask);
}

class VoxelIndex {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  explicit VoxelIndex(std::size_t expected_size = 0);

  // Index stored for key, or kNone.
  std::uint32_t find(VoxelKey key) const {
    if (slots_.empty()) return kNone;
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      if (slots_[i].key == key) return slots_[i].value;
      if (slots_[i].key == kEmpty) return kNone;
    }
  }
  // Index for key; when absent stores value_if_new and returns it.
  std::uint32_t insert(VoxelKey key, std::uint32_t value_if_new) {
    if ((size_ + 1) * 2 > slots_.size()) grow();
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      if (slots_[i].key == key) return slots_[i].value;
      if (slots_[i].key == kEmpty) {
        slots_[i] = {key, value_if_new};
        ++size_;
        return value_if_new;
      }
    }
  }

  std::size_t size() const { return size_; }
  void clear();
  void reserve(std::size_t expected_size);

 private:
  static constexpr VoxelKey kEmpty = ~VoxelKey{0};  // never produced by pack_voxel (bit 63 unused)
  // Key and value side by side: a look-up reads one cache line.
  struct Slot {
    VoxelKey key = kEmpty;
    std::uint32_t value = kNone;
  };
  std::size_t slot(VoxelKey key) const {
    // splitmix64 finalizer: spreads neighbouring voxels over the table.
    key ^= key >> 30;
    key *= 0xbf58476d1ce4e5b9ull;
    key ^= key >> 27;
    key *= 0x94d049bb133111ebull;
    key ^= key >> 31;
    return static_cast<std::size_t>(key) & mask_;
  }
  void grow();
  void rehash(std::size_t capacity);

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
  std::size_t mask_ = 0;
};

}  // namespace orslam::recon
