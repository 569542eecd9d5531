#pragma once
// Quantiles of timing samples (the pipeline's and SLAM's per-frame medians and 95th
// percentiles use the same definition).
#include <vector>

namespace orslam {

// The q-quantile (q in [0, 1]) of a sample: the element at index round(q (n - 1)) of
// the sorted sample; 0 for an empty sample.
double percentile(std::vector<double> values, double q);

}  // namespace orslam
