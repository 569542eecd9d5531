#include <cmath>

#include <gtest/gtest.h>

#include "eval/statistics.h"

namespace orslam {
namespace {

TEST(Statistics, MatchesHandComputedValues) {
  const ErrorStatistics s = compute_statistics({3.0, 1.0, 4.0, 2.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);  // even count: mean of the middle two
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population std (numpy ddof = 0)
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(compute_statistics({5.0, 1.0, 3.0}).median, 3.0);
  EXPECT_EQ(compute_statistics({}).count, 0u);
}

}  // namespace
}  // namespace orslam
