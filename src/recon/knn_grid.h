#pragma once
// Exact k nearest neighbours of every point of a cloud (the point itself excluded),
// in parallel. Points are bucketed in a hashed grid whose cell is about half the
// typical k-th neighbour distance (estimated by brute force on a few samples); all
// points of a cell share one candidate list (the 5x5x5 surrounding cells; for k < 32,
// cells twice as large and the 3x3x3 block), and a point's result is exact when its
// k-th distance lies inside the block it searched.
// Each point selects among the candidates within 1.25 typical k-th distances first
// (about half of those the block guarantees), widening only when fewer than k lie there;
// the cell's candidates within that radius of the cell are picked out once for all its points.
// Points whose k-th neighbour may lie outside the block (edges and corners of a
// surface) grow their cell's block ring by ring, up to 9x9x9 (5x5x5) cells; the few
// beyond that (fragments apart from the surfaces) are searched the same way on a grid 4
// times coarser, and the rest of them visit its cells in order of distance. No k-d
// tree: its build alone took 5-8 ms of a core on a 20-50k voxel camera map. Several
// times faster than one k-d tree query per point for the k = 100 of the paper.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "recon/point_cloud.h"

namespace orslam::recon {

// neighbours: the k nearest other points (fewer only when the cloud has fewer), in
// no particular order (but see nearest_first), with their squared distances. Called
// concurrently from several threads, once per visited point.
using KnnVisitor = std::function<void(std::uint32_t point, std::span<const std::uint32_t> neighbours,
                                      std::span<const float> squared_distances)>;

// Visits every point, or only those whose flag in `only` is non-zero.
// typical_kth: the median k-th neighbour distance when the caller knows it (0: it is
// estimated from a few points by brute force); it sizes the grid, results do not depend on it.
// nearest_first: the first nearest_first neighbours passed to visit are the nearest
// ones (in no particular order among themselves), e.g. for normals from a smaller
// neighbourhood; the selection reuses the histogram of the k-th distance's.
void for_each_knn(const Points& points, std::size_t k, const KnnVisitor& visit,
                  const std::vector<std::uint8_t>* only = nullptr, float typical_kth = 0.0f,
                  std::size_t nearest_first = 0);

// What the outlier removal and the normals need of a k = 100 neighbourhood, without
// the list of k ids (selecting that list costs more than the rest of the search).
struct KnnSummary {
  std::size_t count = 0;          // neighbours summarized: k, fewer only when the cloud has fewer others
  double distance_sum = 0.0;      // the sum of their distances
  float farthest_squared = 0.0f;  // the largest of their squared distances (the k-th's)
  // The min(nearest_first, count) nearest, in no particular order; valid during the visit.
  std::span<const std::uint32_t> nearest;
};
using KnnSummaryVisitor = std::function<void(std::uint32_t point, const KnnSummary& summary)>;

// The same search as for_each_knn, visiting each point with its neighbourhood's summary
// (concurrently from several threads).
void for_each_knn_summary(const Points& points, std::size_t k, std::size_t nearest_first, const KnnSummaryVisitor& visit,
                          const std::vector<std::uint8_t>* only = nullptr, float typical_kth = 0.0f);

}  // namespace orslam::recon
