#include "core/percentile.h"

#include <algorithm>
#include <cmath>

namespace orslam {

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const double last = static_cast<double>(values.size() - 1);
  const auto k = static_cast<std::ptrdiff_t>(std::clamp(std::floor(q * last + 0.5), 0.0, last));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<std::size_t>(k)];
}

}  // namespace orslam
