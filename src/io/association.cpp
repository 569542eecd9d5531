#include "io/association.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace orslam {

std::vector<IndexPair> associate_timestamps(std::span<const double> a, std::span<const double> b,
                                            double max_difference, double offset) {
  struct Candidate {
    double difference;
    std::uint32_t a, b;
  };
  std::vector<Candidate> candidates;
  candidates.reserve(std::min(a.size(), b.size()) * 4);
  // b + offset is increasing, so the window of b for each a slides forward.
  std::size_t window_start = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    while (window_start < b.size() && a[i] - (b[window_start] + offset) >= max_difference) ++window_start;
    for (std::size_t j = window_start; j < b.size(); ++j) {
      const double d = a[i] - (b[j] + offset);
      if (-d >= max_difference) break;
      const double difference = std::abs(d);
      if (difference < max_difference) {
        candidates.push_back({difference, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
      }
    }
  }
  // Same order as Python's sort of (difference, a, b) tuples.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    if (x.difference != y.difference) return x.difference < y.difference;
    if (x.a != y.a) return x.a < y.a;
    return x.b < y.b;
  });
  std::vector<char> a_used(a.size(), 0), b_used(b.size(), 0);
  std::vector<IndexPair> matches;
  matches.reserve(std::min(a.size(), b.size()));
  for (const Candidate& c : candidates) {
    if (a_used[c.a] || b_used[c.b]) continue;
    a_used[c.a] = b_used[c.b] = 1;
    matches.push_back({c.a, c.b});
  }
  std::sort(matches.begin(), matches.end(), [](const IndexPair& x, const IndexPair& y) { return x.a < y.a; });
  return matches;
}

std::size_t closest_index(std::span<const double> values, double target) {
  if (values.empty()) return std::numeric_limits<std::size_t>::max();
  const auto it = std::lower_bound(values.begin(), values.end(), target);
  if (it == values.begin()) return 0;
  if (it == values.end()) return values.size() - 1;
  const std::size_t hi = static_cast<std::size_t>(it - values.begin());
  return (target - values[hi - 1] <= values[hi] - target) ? hi - 1 : hi;
}

}  // namespace orslam
