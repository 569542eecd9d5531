#include <gtest/gtest.h>

#include "core/percentile.h"

namespace orslam {
namespace {

// Index round(q (n - 1)) of the sorted sample, whatever the input order.
TEST(Percentile, PicksTheRoundedRankOfTheSortedSample) {
  const std::vector<double> values = {9, 1, 8, 2, 7, 3, 6, 4, 5, 0};  // 0..9
  EXPECT_EQ(percentile(values, 0.0), 0.0);
  EXPECT_EQ(percentile(values, 0.5), 5.0);   // round(4.5) = 5
  EXPECT_EQ(percentile(values, 0.95), 9.0);  // round(8.55) = 9
  EXPECT_EQ(percentile(values, 1.0), 9.0);
  EXPECT_EQ(percentile({}, 0.5), 0.0);
}

}  // namespace
}  // namespace orslam
