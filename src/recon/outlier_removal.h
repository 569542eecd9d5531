#pragma once
// Statistical outlier removal (paper: k = 100 neighbours, mean + 3 sigma), with the
// semantics of PCL's StatisticalOutlierRemoval: d_i = mean Euclidean distance of
// point i to its k nearest other points; threshold = mean(d) + std_ratio *
// stddev(d) (sample deviation, n - 1); point i is an outlier when d_i > threshold.
#include <cstdint>
#include <vector>

#include "recon/knn_grid.h"
#include "recon/point_cloud.h"

namespace orslam::recon {

struct OutlierRemovalOptions {
  int k = 100;             // neighbours (paper: 100)
  double std_ratio = 3.0;  // paper: 3 sigma
  void validate() const;
};

struct OutlierRemovalResult {
  std::vector<std::uint8_t> inlier;  // 1 = kept, one per input point
  std::vector<float> mean_distances;  // d_i
  std::size_t num_inliers = 0;
  double threshold = 0.0;
};

// d_i of one point from its k nearest's summary (0 when there are none).
float mean_neighbour_distance(const KnnSummary& neighbourhood);

// mean_distances must hold d_i of every point; returns the inlier flags and threshold,
// mean + std_ratio sigma or min_threshold, whichever is larger.
OutlierRemovalResult classify_outliers(std::vector<float> mean_distances, double std_ratio, double min_threshold = 0.0);

// Ours: d_i of a corner point of a flat surface sampled on a square grid of this spacing.
// Its k nearest fill a quarter disc of radius sqrt(4k / pi) spacing, at 2/3 of that on
// average: (4/3) sqrt(k / pi) spacing, 7.5 spacings for k = 100 (an edge point's is 5.1, an
// inner point's 3.8). On a voxelized cloud whose surfaces are clean, mean + 3 sigma falls
// below its own edges' d_i (the demo's camera maps with exact labels: 42-47 mm at 10 mm
// voxels), so a floor of this under the threshold keeps a surface's outline; isolated
// junk scores far above it.
double flat_corner_mean_distance(int k, double spacing);
// The floor a map or the fusion puts under its threshold (their outlier_corner_floor):
// the corner's d_i at the voxel size when enabled, else 0 (the paper's mean + 3 sigma alone).
double outlier_threshold_floor(bool corner_floor, int k, double voxel_size);

OutlierRemovalResult statistical_outliers(const Points& points, const OutlierRemovalOptions& options = {});
// The inliers, in input order.
Points remove_statistical_outliers(const Points& points, const OutlierRemovalOptions& options = {});

}  // namespace orslam::recon
