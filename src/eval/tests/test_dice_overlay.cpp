#include <gtest/gtest.h>

#include "eval/dice_overlay.h"
#include "io/images.h"
#include "../../io/tests/test_util.h"

namespace orslam {
namespace {

// A 10x10 frame: the prediction covers columns 0-5, the truth columns 3-8 (of class 1).
struct Masks {
  cv::Mat predicted = cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), truth = predicted.clone();
  Masks() {
    predicted(cv::Rect(0, 0, 6, 10)).setTo(1);
    truth(cv::Rect(3, 0, 6, 10)).setTo(1);
  }
};

TEST(DiceOverlay, AgreementMissesAndFalsePositivesHaveTheirColours) {
  const Masks m;
  const cv::Mat overlay = dice_overlay(cv::Mat(10, 10, CV_8UC1, cv::Scalar(100)), m.predicted, m.truth, 1);
  ASSERT_EQ(overlay.type(), CV_8UC3);
  const auto dominant = [&](int column) {  // 0 blue, 1 green, 2 red, -1 grey
    const cv::Vec3b p = overlay.at<cv::Vec3b>(5, column);
    if (p[0] == p[1] && p[1] == p[2]) return -1;
    return static_cast<int>(std::max_element(&p[0], &p[0] + 3) - &p[0]);
  };
  EXPECT_EQ(dominant(1), 2);   // predicted only: red
  EXPECT_EQ(dominant(4), 1);   // both: green
  EXPECT_EQ(dominant(7), 0);   // missed: blue
  EXPECT_EQ(dominant(9), -1);  // neither: the image's grey
  EXPECT_EQ(overlay.at<cv::Vec3b>(5, 9), cv::Vec3b(100, 100, 100));
}

TEST(DiceOverlay, SixteenBitImagesAreStretchedOverWhatTheSceneUses) {
  cv::Mat ir(10, 10, CV_16UC1, cv::Scalar(0));
  for (int c = 0; c < 10; ++c) ir.col(c).setTo(1000 + 100 * c);  // 1000..1900; zeros would be no reading
  const cv::Mat grey = display_grey(ir, ir.size());
  EXPECT_EQ(grey.type(), CV_8UC1);
  EXPECT_LE(grey.at<std::uint8_t>(0, 0), 5);
  EXPECT_GE(grey.at<std::uint8_t>(0, 9), 250);
  EXPECT_EQ(display_grey(cv::Mat(), cv::Size(4, 3)).size(), cv::Size(4, 3));
}

TEST(DiceOverlay, FramesEveryFolderHasAreWrittenSideBySide) {
  const auto dir = test::scratch_dir("dice_overlay");
  const Masks m;
  write_png(dir / "gt" / "1.000000.png", m.truth);
  write_png(dir / "gt" / "2.000000.png", m.truth);
  write_png(dir / "network" / "1.000000.png", m.predicted);
  write_png(dir / "network" / "2.000000.png", m.predicted);
  write_png(dir / "fused" / "1.000000.png", m.truth);  // frame 2 has no fused mask: left out
  const std::size_t written = write_dice_overlays({dir / "network", dir / "fused/"}, dir / "gt", {}, 1, dir / "out");
  EXPECT_EQ(written, 1u);
  const cv::Mat picture = read_image(dir / "out" / "1.000000.png");
  EXPECT_EQ(picture.cols, 2 * 10 + 6);  // two panels and the gap
  EXPECT_GT(picture.rows, 10);          // and the captions above them
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "2.000000.png"));
  EXPECT_NE(test::input_error_of([&] { write_dice_overlays({dir / "network"}, dir / "gt", dir / "ir", 1, dir / "out"); })
                .find("ir: image folder not found"),
            std::string::npos);
}

}  // namespace
}  // namespace orslam
