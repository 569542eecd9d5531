#pragma once
// Timestamp association as the TUM RGB-D benchmark's associate.py and
// evaluate_ate.py do it: every pair (a, b) with |a - (b + offset)| < max_difference
// is a candidate; candidates are taken greedily by smallest difference, each
// timestamp at most once; the result is sorted by a. Runs in O(n log n) for
// timestamps that are sorted (candidates per element are bounded by the window).
#include <cstddef>
#include <span>
#include <vector>

namespace orslam {

struct IndexPair {
  std::size_t a = 0;  // index into the first list
  std::size_t b = 0;  // index into the second list
};

// Both lists must be sorted ascending.
std::vector<IndexPair> associate_timestamps(std::span<const double> a, std::span<const double> b,
                                            double max_difference, double offset = 0.0);

// Index of the element of sorted `values` closest to `target` (ties: the earlier); npos if empty.
std::size_t closest_index(std::span<const double> values, double target);

}  // namespace orslam
