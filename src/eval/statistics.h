#pragma once
// Summary statistics of an error sample, with numpy's definitions (std with
// ddof = 0, median averaging the two middle values), as the TUM tools print them.
#include <cstddef>
#include <vector>

namespace orslam {

struct ErrorStatistics {
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};

// All zeros with count 0 for an empty sample.
ErrorStatistics compute_statistics(std::vector<double> values);

}  // namespace orslam
