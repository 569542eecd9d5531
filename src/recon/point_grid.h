#pragma once
// A hashed grid of cubic cells over a point vector, the points sorted by cell (CSR) with
// their coordinates copied in that order: the search structure of the kNN grid
// (knn_grid.h), of ICP correspondences (icp.h) and of the evaluation's search for the
// nearest true surface point (pipeline/evaluation.h). Built in one pass
// over the points (a tenth of a k-d tree's build on the maps), read-only and thread-safe
// afterwards.
#include <cstdint>
#include <vector>

#include "recon/point_cloud.h"
#include "recon/voxel_hash.h"

namespace orslam::recon {

struct PointGrid {
  // Throws DegenerateInputError for a non-finite point or one beyond the voxel range.
  PointGrid(const Points& points, float cell_size);

  // The nearest point within max_distance of query (exact): index into the points and
  // squared distance; false when none lies that near. Visits the cells that reach within
  // max_distance, the query's own first, skipping those farther than the best so far:
  // with cells about max_distance wide, a query near the cloud reads one or two cells and
  // one far from it 27 empty hash slots. Throws DegenerateInputError when max_distance
  // spans more than 8 cells.
  bool nearest(const Eigen::Vector3f& query, float max_distance, std::uint32_t& index, float& squared_distance) const;

  std::size_t size() const { return order.size(); }

  // Slack, as a fraction of a cell, for bounds from a cell's box: a point on the box's
  // border may lie a rounding error outside it, and a lower bound must never exceed the
  // true distance.
  static constexpr float kBorderPad = 1e-3f;

  float cell_size = 0.0f;
  VoxelIndex index;                    // packed cell coordinates -> cell id
  std::vector<Eigen::Vector3i> cells;  // cell coordinates per cell id
  std::vector<std::uint32_t> begin;    // CSR offsets into order, size cells + 1
  std::vector<std::uint32_t> order;    // point ids sorted by cell
  std::vector<float> xs, ys, zs;       // coordinates in `order`
};

}  // namespace orslam::recon
