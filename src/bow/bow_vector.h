#pragma once
// Bag-of-words image representations, as in DBoW2 (Galvez-Lopez and Tardos 2012).
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace orslam::bow {

// (word id, weight) sorted by word id; TF-IDF weights normalized to sum 1 (L1).
using BowVector = std::vector<std::pair<std::uint32_t, double>>;

// Vocabulary node id (at `levels_up` above the leaves) -> indices of the
// descriptors that fall under it: DBoW2's direct index, for guided matching
// (only descriptors under the same node are compared).
using FeatureVector = std::map<std::uint32_t, std::vector<std::uint32_t>>;

// DBoW2's L1 score s(a, b) = 1 - 0.5 |a - b|_1 of two L1-normalized vectors, in [0, 1]:
// 1 for equal vectors, 0 for vectors without a common word. For non-negative
// weights it equals the sum over common words of min(a_w, b_w).
double score(const BowVector& a, const BowVector& b);

}  // namespace orslam::bow
