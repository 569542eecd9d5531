#include "recon/objects.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/error.h"
#include "recon/voxel_hash.h"

namespace orslam::recon {
namespace {

struct Linking {
  std::vector<std::uint32_t> object_of;  // per point, its object's root cell
  std::vector<std::size_t> size;         // points per object, at its root cell
  std::uint32_t largest = 0;             // root cell of the largest object
};

// Points in cells of size `cell` at most `reach` cells apart along each axis are linked.
Linking link_objects(const Points& points, double cell, int reach) {
  const auto inverse = static_cast<float>(1.0 / cell);
  VoxelIndex index(points.size() / 4);
  std::vector<Eigen::Vector3i> cells;
  std::vector<std::uint32_t> cell_of(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3i c = voxel_coordinates(points[i], inverse);
    const auto next = static_cast<std::uint32_t>(cells.size());
    cell_of[i] = index.insert(pack_voxel(c), next);
    if (cell_of[i] == next) cells.push_back(c);
  }
  // Union-find over occupied cells and their neighbours.
  std::vector<std::uint32_t> parent(cells.size());
  for (std::uint32_t c = 0; c < parent.size(); ++c) parent[c] = c;
  const auto root = [&](std::uint32_t c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  for (std::uint32_t c = 0; c < cells.size(); ++c) {
    for (int dx = -reach; dx <= reach; ++dx) {
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dz = -reach; dz <= reach; ++dz) {
          const std::uint32_t other = index.find(pack_voxel(cells[c] + Eigen::Vector3i(dx, dy, dz)));
          if (other != VoxelIndex::kNone) parent[root(other)] = root(c);
        }
      }
    }
  }
  Linking linking;
  linking.object_of.resize(points.size());
  linking.size.assign(cells.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    linking.object_of[i] = root(cell_of[i]);
    ++linking.size[linking.object_of[i]];
  }
  if (!cells.empty()) {
    linking.largest = static_cast<std::uint32_t>(std::max_element(linking.size.begin(), linking.size.end()) -
                                                 linking.size.begin());
  }
  return linking;
}

}  // namespace

void ObjectRule::validate(std::string_view owner, std::string_view key_prefix) const {
  for (const auto& [name, value] : {std::pair{"object_gap", gap}, std::pair{"far_object_gap", far_gap}}) {
    if (!(value > 0.0)) throw ConfigError(fmt::format("{} {}{} = {} must be positive", owner, key_prefix, name, value));
  }
  for (const auto& [name, value] :
       {std::pair{"min_object_fraction", min_fraction}, std::pair{"far_min_object_fraction", far_min_fraction}}) {
    if (!(value >= 0.0 && value <= 1.0)) {
      throw ConfigError(fmt::format("{} {}{} = {} must lie in [0, 1]", owner, key_prefix, name, value));
    }
  }
}

std::vector<std::uint8_t> kept_objects(const Points& points, const ObjectRule& rule) {
  std::vector<std::uint8_t> keep(points.size(), 0);
  if (points.empty()) return keep;
  const Linking near = link_objects(points, rule.gap, 1);
  const auto largest = static_cast<double>(near.size[near.largest]);
  const bool far_rule = rule.far_min_fraction > rule.min_fraction;
  Linking far;
  std::uint32_t far_of_largest = 0;
  if (far_rule) {
    // Half-size cells and two neighbours each way: points under far_gap apart are always
    // linked, those over 2.6 far_gap apart (3 cells along each axis) never.
    far = link_objects(points, 0.5 * rule.far_gap, 2);
    const auto in_largest = std::find(near.object_of.begin(), near.object_of.end(), near.largest);
    far_of_largest = far.object_of[static_cast<std::size_t>(in_largest - near.object_of.begin())];
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool apart = far_rule && far.object_of[i] != far_of_largest;
    const double fraction = apart ? rule.far_min_fraction : rule.min_fraction;
    keep[i] = static_cast<double>(near.size[near.object_of[i]]) >= fraction * largest ? 1 : 0;
  }
  return keep;
}

Points largest_object(const Points& points, double gap) {
  if (points.empty()) return {};
  const Linking linking = link_objects(points, gap, 1);
  const std::size_t largest = linking.size[linking.largest];
  std::vector<std::uint8_t> keep(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) keep[i] = linking.size[linking.object_of[i]] == largest ? 1 : 0;
  return select(points, keep);
}

}  // namespace orslam::recon
