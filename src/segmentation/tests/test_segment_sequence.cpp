#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/frame_list.h"
#include "io/images.h"
#include "segmentation/label_segmenters.h"
#include "segmentation/segment_sequence.h"
#include "core/testing/process_scratch.h"

namespace orslam {
namespace {

// Two frames whose ground truth has a 40x40 table; the "network" (label files)
// predicts it shifted by 10 px plus a speck the opening removes.
TEST(SegmentSequence, WritesRawAndRefinedAndScoresDice) {
  const std::filesystem::path& dir = test::process_scratch("segmentation/sequence");
  RigCameraStream stream;
  stream.camera.name = "base";
  stream.camera.intrinsics.camera.width = 100;
  stream.camera.intrinsics.camera.height = 80;
  cv::Mat truth = cv::Mat::zeros(80, 100, CV_8UC1);
  truth(cv::Rect(20, 20, 40, 40)).setTo(kOrTable);
  cv::Mat predicted = cv::Mat::zeros(80, 100, CV_8UC1);
  predicted(cv::Rect(30, 20, 40, 40)).setTo(kOrTable);
  predicted(cv::Rect(85, 5, 3, 3)).setTo(kHuman);
  for (double t : {1.0, 2.0}) {
    RgbdFrame frame;
    frame.timestamp = t;
    frame.labels = dir / "gt" / timestamp_file_name(t);
    write_png(frame.labels, truth);
    write_png(dir / "net" / timestamp_file_name(t), predicted);
    stream.frames.push_back(frame);
  }
  LabelFileSegmenter segmenter(dir / "net");
  const auto result = segment_sequence(stream, segmenter, {}, default_classes(), dir / "out", true);
  EXPECT_EQ(result.segment_ms.size(), 2u);
  EXPECT_TRUE(result.skipped.empty());
  EXPECT_EQ(result.frames_with_ground_truth, 2u);
  const cv::Mat raw = read_label_image(dir / "out" / "raw" / timestamp_file_name(2.0), 100, 80);
  const cv::Mat refined = read_label_image(dir / "out" / "refined" / timestamp_file_name(2.0), 100, 80);
  EXPECT_EQ(raw.at<uchar>(6, 86), kHuman);
  EXPECT_EQ(refined.at<uchar>(6, 86), kBackground);
  // Raw table DICE = 2 * 30*40 / (2 * 40*40) = 0.75 in both frames.
  ASSERT_EQ(result.dice_raw.at(kOrTable).size(), 2u);
  EXPECT_NEAR(*result.dice_raw.at(kOrTable)[0].dice, 0.75, 1e-12);
  EXPECT_NEAR(*result.dice_raw.at(kHuman)[1].dice, 0.0, 1e-12);  // speck, no human in truth
  EXPECT_FALSE(result.dice_refined.at(kHuman)[1].dice);             // removed: absent from both
}

TEST(SegmentSequence, UnreadableFrameIsSkippedNotFatal) {
  const std::filesystem::path& dir = test::process_scratch("segmentation/sequence_skip");
  RigCameraStream stream;
  stream.camera.intrinsics.camera.width = 10;
  stream.camera.intrinsics.camera.height = 10;
  write_png(dir / "net" / timestamp_file_name(1.0), cv::Mat::zeros(10, 10, CV_8UC1));
  for (double t : {1.0, 5.0}) {  // no label file for 5.0
    RgbdFrame frame;
    frame.timestamp = t;
    stream.frames.push_back(frame);
  }
  LabelFileSegmenter segmenter(dir / "net");
  const auto result = segment_sequence(stream, segmenter, {}, default_classes(), dir / "out", true);
  EXPECT_EQ(result.segment_ms.size(), 1u);
  ASSERT_EQ(result.skipped.size(), 1u);
  EXPECT_NE(result.skipped[0].find("5.000000"), std::string::npos);
}

}  // namespace
}  // namespace orslam
