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

// mean_distances must hold d_i of every point; returns the inlier flags and threshold.
OutlierRemovalResult classify_outliers(std::vector<float> mean_distances, double std_ratio);

OutlierRemovalResult statistical_outliers(const Points& points, const OutlierRemovalOptions& options = {});
// The inliers, in input order.
Points remove_statistical_outliers(const Points& points, const OutlierRemovalOptions& options = {});

}  // namespace orslam::recon
