#include <gtest/gtest.h>

#include "core/error.h"
#include "eval/dice.h"
#include "eval/eval_json.h"
#include "io/images.h"
#include "../../io/tests/test_util.h"

namespace orslam {
namespace {

TEST(Dice, HandComputedOverlap) {
  cv::Mat a(10, 10, CV_8UC1, cv::Scalar(0)), b(10, 10, CV_8UC1, cv::Scalar(0));
  a(cv::Rect(0, 0, 4, 5)).setTo(1);  // 20 px
  b(cv::Rect(2, 0, 4, 5)).setTo(1);  // 20 px, 10 shared
  EXPECT_DOUBLE_EQ(*dice_coefficient(a, b, 1), 2.0 * 10 / 40);
  EXPECT_DOUBLE_EQ(*dice_coefficient(a, a, 1), 1.0);
  EXPECT_FALSE(dice_coefficient(a, b, 2).has_value());
  b.setTo(2);
  EXPECT_DOUBLE_EQ(*dice_coefficient(a, b, 1), 0.0);
}

TEST(Dice, FoldersMatchedByNameWithEmptyFramesLeftOut) {
  const auto dir = test::scratch_dir("dice");
  cv::Mat gt(8, 8, CV_8UC1, cv::Scalar(0)), pred = gt.clone();
  gt(cv::Rect(0, 0, 4, 4)).setTo(1);
  pred(cv::Rect(0, 0, 4, 2)).setTo(1);
  write_png(dir / "gt" / "1.000000.png", gt);
  write_png(dir / "pred" / "1.000000.png", pred);  // dice 2*8/(16+8)
  write_png(dir / "gt" / "2.000000.png", gt);
  write_png(dir / "pred" / "2.000000.png", gt);  // 1
  const cv::Mat empty(8, 8, CV_8UC1, cv::Scalar(0));
  write_png(dir / "gt" / "3.000000.png", empty);
  write_png(dir / "pred" / "3.000000.png", empty);  // both empty
  write_png(dir / "gt" / "4.000000.png", gt);       // no prediction
  const DiceSummary s = evaluate_dice_folders(dir / "pred", dir / "gt", 1);
  EXPECT_EQ(s.frames, 2u);
  EXPECT_EQ(s.frames_both_empty, 1u);
  EXPECT_EQ(s.frames_missing_prediction, 1u);
  EXPECT_NEAR(s.mean, (16.0 / 24.0 + 1.0) / 2.0, 1e-12);
  EXPECT_THROW(evaluate_dice_folders(dir / "nope", dir / "gt", 1), InputError);
  write_png(dir / "bad" / "1.000000.png", cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)));
  EXPECT_THROW(evaluate_dice_folders(dir / "bad", dir / "gt", 1), InputError);  // wrong size
}

}  // namespace
}  // namespace orslam

namespace orslam {
namespace {

// metrics.json's DICE object, per frame included, reads back as it was written.
TEST(Dice, JsonWithItsFramesReadsBack) {
  const DiceSummary dice = summarize_dice({{"1.0.png", 0.9}, {"2.0.png", std::nullopt}, {"3.0.png", 0.7}});
  nlohmann::json j = dice_to_json(dice);
  j["per_frame"] = dice_per_frame_json(dice);
  EXPECT_EQ(j["per_frame"]["2.0.png"], nullptr);
  const DiceSummary back = dice_from_json(j);
  EXPECT_DOUBLE_EQ(back.mean, dice.mean);
  EXPECT_DOUBLE_EQ(back.median, dice.median);
  EXPECT_EQ(back.frames, 2u);
  EXPECT_EQ(back.frames_both_empty, 1u);
  ASSERT_EQ(back.per_frame.size(), 3u);
  EXPECT_EQ(back.per_frame[0].frame, "1.0.png");
  EXPECT_FALSE(back.per_frame[1].dice.has_value());
  EXPECT_DOUBLE_EQ(*back.per_frame[2].dice, 0.7);
}

// No frame scored (the class in neither mask anywhere, a wrong --class): no DICE, rather
// than a mean of 0 that reads as total failure.
TEST(Dice, OverNoFrameTheFiguresAreNull) {
  const DiceSummary none = summarize_dice({{"1.0.png", std::nullopt}});
  const nlohmann::json j = dice_to_json(none);
  EXPECT_EQ(j["frames"], 0);
  EXPECT_TRUE(j["mean"].is_null());
  EXPECT_TRUE(j["median"].is_null());
  EXPECT_EQ(dice_from_json(j).frames, 0u);
}

}  // namespace
}  // namespace orslam
