#include <filesystem>

#include <gtest/gtest.h>

#include "core/error.h"
#include "io/frame_list.h"
#include "io/images.h"
#include "segmentation/label_segmenters.h"
#include "core/testing/process_scratch.h"

namespace orslam {
namespace {

std::filesystem::path fresh_dir(const std::string& name) { return test::process_scratch("segmentation/" + name); }

TEST(LabelFileSegmenter, ReadsByTimestampExactOrNearest) {
  const auto dir = fresh_dir("labels_dir");
  write_png(dir / timestamp_file_name(10.0), cv::Mat(6, 8, CV_8UC1, cv::Scalar(1)));
  write_png(dir / timestamp_file_name(10.5), cv::Mat(6, 8, CV_8UC1, cv::Scalar(2)));
  LabelFileSegmenter segmenter(dir);
  SegmenterInput input;
  input.color_size = cv::Size(8, 6);
  input.timestamp = 10.5;
  EXPECT_EQ(segmenter.segment(input).at<uchar>(0, 0), 2);
  input.timestamp = 10.01;  // nearest within 0.02 s
  EXPECT_EQ(segmenter.segment(input).at<uchar>(0, 0), 1);
  input.timestamp = 10.2;
  EXPECT_THROW(segmenter.segment(input), InputError);
  input.timestamp = 10.0;
  input.color_size = cv::Size(16, 12);  // wrong size for the colour image
  EXPECT_THROW(segmenter.segment(input), InputError);
}

TEST(LabelFileSegmenter, MissingOrEmptyFolderIsAnInputError) {
  EXPECT_THROW(LabelFileSegmenter(fresh_dir("x") / "absent"), InputError);
  EXPECT_THROW(LabelFileSegmenter(fresh_dir("empty_labels")), InputError);
}

TEST(GroundTruthSegmenter, ReturnsTheFramesLabelsOrThrows) {
  GroundTruthSegmenter segmenter;
  EXPECT_TRUE(segmenter.needs().labels);
  SegmenterInput input;
  input.timestamp = 3.0;
  EXPECT_THROW(segmenter.segment(input), ConfigError);
  input.labels = cv::Mat(4, 4, CV_8UC1, cv::Scalar(2));
  EXPECT_EQ(segmenter.segment(input).at<uchar>(3, 3), 2);
}

}  // namespace
}  // namespace orslam
