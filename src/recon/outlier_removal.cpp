#include "recon/outlier_removal.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "recon/knn_grid.h"

namespace orslam::recon {

void OutlierRemovalOptions::validate() const {
  if (k < 1) throw ConfigError(fmt::format("outlier removal k = {} must be at least 1", k));
  if (!(std_ratio >= 0.0) || !std::isfinite(std_ratio)) {
    throw ConfigError(fmt::format("outlier removal std_ratio = {} must be non-negative", std_ratio));
  }
}

float mean_neighbour_distance(const KnnSummary& neighbourhood) {
  if (neighbourhood.count == 0) return 0.0f;
  return static_cast<float>(neighbourhood.distance_sum / static_cast<double>(neighbourhood.count));
}

OutlierRemovalResult classify_outliers(std::vector<float> mean_distances, double std_ratio, double min_threshold) {
  OutlierRemovalResult result;
  const std::size_t n = mean_distances.size();
  double sum = 0.0, squared_sum = 0.0;
  for (float d : mean_distances) {
    sum += d;
    squared_sum += static_cast<double>(d) * d;
  }
  const double mean = n > 0 ? sum / static_cast<double>(n) : 0.0;
  const double variance = n > 1 ? std::max(0.0, (squared_sum - sum * sum / static_cast<double>(n)) / static_cast<double>(n - 1)) : 0.0;
  result.threshold = std::max(mean + std_ratio * std::sqrt(variance), min_threshold);
  result.inlier.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    result.inlier[i] = mean_distances[i] <= result.threshold ? 1 : 0;
    result.num_inliers += result.inlier[i];
  }
  result.mean_distances = std::move(mean_distances);
  return result;
}

OutlierRemovalResult statistical_outliers(const Points& points, const OutlierRemovalOptions& options) {
  options.validate();
  std::vector<float> mean_distances(points.size(), 0.0f);
  for_each_knn_summary(points, static_cast<std::size_t>(options.k), 0, [&](std::uint32_t i, const KnnSummary& neighbourhood) {
    mean_distances[i] = mean_neighbour_distance(neighbourhood);
  });
  return classify_outliers(std::move(mean_distances), options.std_ratio);
}

double flat_corner_mean_distance(int k, double spacing) {
  return 4.0 / 3.0 * std::sqrt(static_cast<double>(k) / M_PI) * spacing;
}

double outlier_threshold_floor(bool corner_floor, int k, double voxel_size) {
  return corner_floor ? flat_corner_mean_distance(k, voxel_size) : 0.0;
}

Points remove_statistical_outliers(const Points& points, const OutlierRemovalOptions& options) {
  return select(points, statistical_outliers(points, options).inlier);
}

}  // namespace orslam::recon
