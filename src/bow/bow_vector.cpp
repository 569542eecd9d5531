#include "bow/bow_vector.h"

#include <algorithm>

namespace orslam::bow {

double score(const BowVector& a, const BowVector& b) {
  // |a_w| + |b_w| - |a_w - b_w| = 2 min(a_w, b_w) for non-negative weights, and
  // words in only one vector contribute to |a - b|_1 only: 1 - 0.5 |a - b|_1 = sum min.
  double sum = 0.0;
  auto ia = a.begin();
  auto ib = b.begin();
  while (ia != a.end() && ib != b.end()) {
    if (ia->first < ib->first) {
      ++ia;
    } else if (ib->first < ia->first) {
      ++ib;
    } else {
      sum += std::min(ia->second, ib->second);
      ++ia;
      ++ib;
    }
  }
  return std::clamp(sum, 0.0, 1.0);
}

}  // namespace orslam::bow
