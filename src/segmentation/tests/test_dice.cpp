#include <gtest/gtest.h>

#include "core/error.h"
#include "segmentation/dice.h"

namespace orslam {
namespace {

TEST(Dice, TwoOverlappingRectangles) {
  cv::Mat a = cv::Mat::zeros(10, 10, CV_8UC1);
  cv::Mat b = cv::Mat::zeros(10, 10, CV_8UC1);
  a(cv::Rect(0, 0, 4, 5)).setTo(1);  // 20 px
  b(cv::Rect(2, 0, 4, 5)).setTo(1);  // 20 px, 10 shared
  const DiceCounts counts = dice_counts(a, b, 1);
  EXPECT_EQ(counts.intersection, 10);
  ASSERT_TRUE(counts.dice());
  EXPECT_DOUBLE_EQ(*counts.dice(), 0.5);
  EXPECT_FALSE(dice_counts(a, b, 2).dice());  // absent from both
  DiceCounts total = counts;
  total.add(dice_counts(a, a, 1));
  EXPECT_DOUBLE_EQ(*total.dice(), 2.0 * 30 / 80);
  EXPECT_THROW(dice_counts(a, cv::Mat::zeros(5, 5, CV_8UC1), 1), ConfigError);
}

}  // namespace
}  // namespace orslam
