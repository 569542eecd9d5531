#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/run_length_mask.h"

namespace orslam {
namespace {

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

TEST(RunLengthMask, UnpacksWhatItPacked) {
  cv::Mat table = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::fillConvexPoly(table, std::vector<cv::Point>{{40, 300}, {600, 280}, {630, 470}, {10, 479}}, cv::Scalar(1));
  cv::circle(table, {320, 380}, 30, cv::Scalar(0), cv::FILLED);  // a hole: a person's arm in front
  const RunLengthMask packed = RunLengthMask::pack(table);
  EXPECT_TRUE(same(packed.unpack(), table));
  EXPECT_EQ(packed.rows(), 480);
  EXPECT_EQ(packed.cols(), 640);
  EXPECT_LT(packed.bytes(), table.total() / 50);  // the reason it exists
}

TEST(RunLengthMask, KeepsEveryValueOfNoisyMasks) {
  cv::RNG rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    cv::Mat labels(1 + rng.uniform(0, 40), 1 + rng.uniform(0, 40), CV_8UC1);
    rng.fill(labels, cv::RNG::UNIFORM, 0, trial % 2 == 0 ? 3 : 256);
    EXPECT_TRUE(same(RunLengthMask::pack(labels).unpack(), labels)) << "trial " << trial;
  }
}

TEST(RunLengthMask, RunsCrossRowsAndViewsAreRead) {
  const cv::Mat ones(10, 20, CV_8UC1, cv::Scalar(1));
  EXPECT_EQ(RunLengthMask::pack(ones).runs(), 1u);
  cv::Mat big = cv::Mat::zeros(30, 40, CV_8UC1);
  big(cv::Rect(5, 5, 20, 10)).setTo(2);
  const cv::Mat view = big(cv::Rect(5, 5, 20, 10));  // not continuous
  EXPECT_TRUE(same(RunLengthMask::pack(view).unpack(), view));
  EXPECT_EQ(RunLengthMask::pack(view).runs(), 1u);
}

TEST(RunLengthMask, EmptyAndWrongTypes) {
  EXPECT_TRUE(RunLengthMask{}.empty());
  EXPECT_TRUE(RunLengthMask{}.unpack().empty());
  EXPECT_TRUE(RunLengthMask::pack(cv::Mat()).empty());
  EXPECT_THROW(RunLengthMask::pack(cv::Mat(4, 4, CV_16UC1, cv::Scalar(1))), DegenerateInputError);
  EXPECT_THROW(RunLengthMask::pack(cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3))), DegenerateInputError);
}

}  // namespace
}  // namespace orslam
