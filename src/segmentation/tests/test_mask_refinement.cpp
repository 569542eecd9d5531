#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "segmentation/mask_refinement.h"

namespace orslam {
namespace {

TEST(MaskRefinement, RemovesSpecksAndThinLinesKeepsBlobs) {
  cv::Mat labels = cv::Mat::zeros(120, 160, CV_8UC1);
  cv::rectangle(labels, cv::Rect(20, 20, 60, 50), cv::Scalar(1), cv::FILLED);  // table blob
  cv::circle(labels, cv::Point(130, 90), 3, cv::Scalar(2), cv::FILLED);        // speck of "human"
  cv::line(labels, cv::Point(100, 10), cv::Point(150, 10), cv::Scalar(2), 5);  // thin human line
  const cv::Mat refined = refine_mask(labels, {});
  EXPECT_EQ(refined.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(refined == 2), 0);  // both thinner than the 21 px disc
  // A 60x50 rectangle opened by a disc keeps its interior and loses only corner pixels.
  EXPECT_EQ(refined.at<uchar>(45, 50), 1);
  EXPECT_EQ(refined.at<uchar>(21, 50), 1);
  EXPECT_EQ(refined.at<uchar>(20, 20), 0);  // corner rounded off -> background
  const int kept = cv::countNonZero(refined == 1);
  EXPECT_GT(kept, 60 * 50 - 4 * 30);
  EXPECT_LT(kept, 60 * 50);
  // Nothing outside the class's own pixels.
  EXPECT_EQ(cv::countNonZero((refined == 1) & (labels != 1)), 0);
}

TEST(MaskRefinement, PerClassSoAThinClassBesideABlobIsRemovedNotRelabelled) {
  cv::Mat labels = cv::Mat::zeros(100, 100, CV_8UC1);
  cv::rectangle(labels, cv::Rect(10, 10, 80, 80), cv::Scalar(1), cv::FILLED);
  cv::rectangle(labels, cv::Rect(48, 10, 4, 80), cv::Scalar(2), cv::FILLED);  // 4 px stripe splits the table
  const cv::Mat refined = refine_mask(labels, {});
  EXPECT_EQ(cv::countNonZero(refined == 2), 0);
  EXPECT_EQ(refined.at<uchar>(50, 50), 0);  // stripe pixels become background
  EXPECT_EQ(refined.at<uchar>(50, 30), 1);
}

TEST(MaskRefinement, RadiusIsConfigurable) {
  cv::Mat labels = cv::Mat::zeros(60, 60, CV_8UC1);
  cv::rectangle(labels, cv::Rect(20, 20, 9, 9), cv::Scalar(3), cv::FILLED);
  MaskRefinementOptions small;
  small.disc_radius_px = 3;
  EXPECT_GT(cv::countNonZero(refine_mask(labels, small) == 3), 40);
  EXPECT_EQ(cv::countNonZero(refine_mask(labels, {}) == 3), 0);
  MaskRefinementOptions none;
  none.disc_radius_px = 0;
  EXPECT_EQ(cv::countNonZero(refine_mask(labels, none) != labels), 0);
}

TEST(MaskRefinement, ObjectCutByTheImageBorderKeepsItsEdgePixels) {
  cv::Mat labels = cv::Mat::zeros(80, 80, CV_8UC1);
  cv::rectangle(labels, cv::Rect(0, 0, 40, 80), cv::Scalar(1), cv::FILLED);
  const cv::Mat refined = refine_mask(labels, {});
  EXPECT_EQ(refined.at<uchar>(0, 0), 1);
  EXPECT_EQ(refined.at<uchar>(79, 0), 1);
  EXPECT_EQ(cv::countNonZero(refined == 1), 40 * 80);
}

TEST(MaskRefinement, RejectsNegativeRadiusAndWrongType) {
  MaskRefinementOptions bad;
  bad.disc_radius_px = -1;
  EXPECT_THROW(bad.validate(), ConfigError);
  bad.disc_radius_px = 100000;  // a 40 GB disc
  EXPECT_THROW(bad.validate(), ConfigError);
  EXPECT_THROW(refine_mask(cv::Mat::zeros(4, 4, CV_16UC1), {}), ConfigError);
}

}  // namespace
}  // namespace orslam
