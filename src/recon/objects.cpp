#include "recon/objects.h"

#include <algorithm>

#include "recon/voxel_hash.h"

namespace orslam::recon {

std::vector<std::uint8_t> object_sizes_at_least(const Points& points, double gap, double min_fraction) {
  const auto inverse = static_cast<float>(1.0 / gap);
  VoxelIndex index(points.size() / 4);
  std::vector<Eigen::Vector3i> cells;
  std::vector<std::uint32_t> cell_of(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3i c = voxel_coordinates(points[i], inverse);
    const auto next = static_cast<std::uint32_t>(cells.size());
    cell_of[i] = index.insert(pack_voxel(c), next);
    if (cell_of[i] == next) cells.push_back(c);
  }
  // Union-find over occupied cells and their 26 neighbours.
  std::vector<std::uint32_t> parent(cells.size());
  for (std::uint32_t c = 0; c < parent.size(); ++c) parent[c] = c;
  const auto root = [&](std::uint32_t c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  for (std::uint32_t c = 0; c < cells.size(); ++c) {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint32_t other = index.find(pack_voxel(cells[c] + Eigen::Vector3i(dx, dy, dz)));
          if (other != VoxelIndex::kNone) parent[root(other)] = root(c);
        }
      }
    }
  }
  std::vector<std::size_t> size(cells.size(), 0);  // points per object, at its root cell
  for (std::uint32_t i = 0; i < points.size(); ++i) ++size[root(cell_of[i])];
  const std::size_t largest = size.empty() ? 0 : *std::max_element(size.begin(), size.end());
  std::vector<std::uint8_t> keep(points.size(), 0);
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    keep[i] = static_cast<double>(size[root(cell_of[i])]) >= min_fraction * static_cast<double>(largest) ? 1 : 0;
  }
  return keep;
}

Points largest_object(const Points& points, double gap) {
  return select(points, object_sizes_at_least(points, gap, 1.0));
}

}  // namespace orslam::recon
