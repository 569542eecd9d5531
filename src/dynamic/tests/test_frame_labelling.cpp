#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "core/error.h"
#include "dynamic/dynamic_labelling.h"
#include "dynamic/tests/synthetic_two_views.h"

namespace orslam::dynamic {
namespace {

constexpr int kHuman = 2;  // io/rig.h
const std::array<int, 1> kDynamicClasses = {kHuman};

// Landmarks at the current pixels of two synthetic views, with good long-term cues.
std::vector<LandmarkCues> landmarks_of(const synthetic::TwoViews& views) {
  std::vector<LandmarkCues> cues(views.current.size());
  for (std::size_t i = 0; i < cues.size(); ++i) {
    cues[i].pixel = views.current[i];
    cues[i].alpha = 1.0;
    cues[i].beta = 10;
  }
  return cues;
}

cv::Mat labels_with_person() {
  cv::Mat labels(480, 640, CV_8UC1, cv::Scalar(0));
  labels(cv::Rect(0, 0, 160, 480)).setTo(kHuman);
  return labels;
}

TEST(LabelFrame, NoneRejectsNothing) {
  const auto views = synthetic::make_two_views(1, 200, 20, true);
  auto cues = landmarks_of(views);
  const FrameLabelling out = label_frame(DynamicMode::none, cues, views.reference, labels_with_person(), kDynamicClasses);
  EXPECT_EQ(out.is_dynamic, std::vector<std::uint8_t>(cues.size(), 0));
  EXPECT_TRUE(out.static_probability.empty());
  EXPECT_EQ(out.crf_rejected + out.semantic_rejected, 0);
}

TEST(LabelFrame, SemanticRejectsTheFeaturesOnPeople) {
  const auto views = synthetic::make_two_views(2, 200, 0, true);
  auto cues = landmarks_of(views);
  const cv::Mat labels = labels_with_person();
  const FrameLabelling out = label_frame(DynamicMode::semantic, cues, {}, labels, kDynamicClasses);
  int expected = 0;
  for (std::size_t i = 0; i < cues.size(); ++i) {
    const long col = std::lround(cues[i].pixel.x()), row = std::lround(cues[i].pixel.y());
    const bool on_person = col >= 0 && col < 160 && row >= 0 && row < 480;
    expected += on_person;
    EXPECT_EQ(out.is_dynamic[i], on_person ? 1 : 0) << i;
  }
  EXPECT_GT(expected, 0);
  EXPECT_EQ(out.semantic_rejected, expected);
  EXPECT_EQ(out.crf_rejected, 0);
}

TEST(LabelFrame, SemanticRuleRemembersLabelsOnFramesWithout) {
  const auto views = synthetic::make_two_views(2, 200, 0, true);
  auto cues = landmarks_of(views);
  for (std::size_t i = 0; i < cues.size(); i += 3) cues[i].on_dynamic_class_before = true;
  // No labels for this frame: the landmarks' earlier labels decide.
  const FrameLabelling without = label_frame(DynamicMode::semantic, cues, {}, cv::Mat(), kDynamicClasses);
  for (std::size_t i = 0; i < cues.size(); ++i) EXPECT_EQ(without.is_dynamic[i], i % 3 == 0 ? 1 : 0) << i;
  EXPECT_EQ(without.semantic_rejected, static_cast<int>((cues.size() + 2) / 3));
  // With labels, the labels of this frame decide.
  const FrameLabelling with = label_frame(DynamicMode::semantic, cues, {}, labels_with_person(), kDynamicClasses);
  for (std::size_t i = 0; i < cues.size(); ++i) {
    const long col = std::lround(cues[i].pixel.x()), row = std::lround(cues[i].pixel.y());
    EXPECT_EQ(with.is_dynamic[i], col >= 0 && col < 160 && row >= 0 && row < 480 ? 1 : 0) << i;
  }
  // The CRF alone ignores them.
  const FrameLabelling crf = label_frame(DynamicMode::crf, cues, {}, cv::Mat(), kDynamicClasses);
  EXPECT_EQ(crf.semantic_rejected, 0);
}

TEST(LabelFrame, GammaIsInLevelZeroPixels) {
  const auto views = synthetic::make_two_views(3, 300, 0, true);
  auto level0 = landmarks_of(views);
  auto coarse = level0;
  for (LandmarkCues& c : coarse) c.scale = 2.0;
  label_frame(DynamicMode::crf, level0, views.reference, cv::Mat(), kDynamicClasses);
  label_frame(DynamicMode::crf, coarse, views.reference, cv::Mat(), kDynamicClasses);
  for (std::size_t i = 0; i < level0.size(); ++i) EXPECT_DOUBLE_EQ(coarse[i].gamma, level0[i].gamma / 2.0) << i;
}

TEST(LabelFrame, CrfGetsGammaForMatchedFeaturesOnly) {
  const auto views = synthetic::make_two_views(3, 300, 0, true);
  auto cues = landmarks_of(views);
  std::vector<Eigen::Vector2d> reference = views.reference;
  reference[5] = Eigen::Vector2d::Constant(std::nan(""));  // not matched in the reference frame
  const FrameLabelling out = label_frame(DynamicMode::crf, cues, reference, cv::Mat(), kDynamicClasses);
  EXPECT_LT(cues[5].gamma, 0.0);
  for (std::size_t i = 0; i < cues.size(); ++i) {
    if (i != 5) {
      EXPECT_GE(cues[i].gamma, 0.0) << i;
    }
  }
  const CrfResult direct = label_landmarks(cues);
  EXPECT_EQ(out.static_probability, direct.static_probability);
  EXPECT_EQ(out.is_dynamic, direct.is_dynamic);
  EXPECT_EQ(out.crf_rejected, 0);  // a static scene with good cues
}

TEST(LabelFrame, TooFewReferenceMatchesLeaveGammaUnknown) {
  const auto views = synthetic::make_two_views(4, 100, 0, true);
  auto cues = landmarks_of(views);
  for (LandmarkCues& c : cues) c.gamma = 5.0;  // stale values must not survive
  std::vector<Eigen::Vector2d> reference(cues.size(), Eigen::Vector2d::Constant(std::nan("")));
  for (std::size_t i = 0; i < 7; ++i) reference[i] = views.reference[i];
  label_frame(DynamicMode::crf, cues, reference, cv::Mat(), kDynamicClasses);
  for (const LandmarkCues& c : cues) EXPECT_LT(c.gamma, 0.0);
}

TEST(LabelFrame, CrfAndSemanticCombine) {
  // Moving points off their epipolar lines, spread over the image; and a person on the left.
  const auto views = synthetic::make_two_views(5, 400, 0, true);
  auto cues = landmarks_of(views);
  const cv::Mat labels = labels_with_person();
  const FrameLabelling both = label_frame(DynamicMode::crf_semantic, cues, views.reference, labels, kDynamicClasses);
  const FrameLabelling semantic = label_frame(DynamicMode::semantic, cues, views.reference, labels, kDynamicClasses);
  const FrameLabelling crf = label_frame(DynamicMode::crf, cues, views.reference, labels, kDynamicClasses);
  for (std::size_t i = 0; i < cues.size(); ++i) {
    EXPECT_EQ(both.is_dynamic[i], semantic.is_dynamic[i] || crf.is_dynamic[i] ? 1 : 0);
  }
  EXPECT_EQ(both.semantic_rejected, semantic.semantic_rejected);
  EXPECT_EQ(both.crf_rejected, crf.crf_rejected);
  EXPECT_FALSE(both.static_probability.empty());
}

TEST(LabelFrame, MismatchedReferenceThrows) {
  const auto views = synthetic::make_two_views(6, 50, 0, true);
  auto cues = landmarks_of(views);
  std::span<const Eigen::Vector2d> fewer(views.reference.data(), 49);
  EXPECT_THROW(label_frame(DynamicMode::crf, cues, fewer, cv::Mat(), kDynamicClasses), DegenerateInputError);
}

}  // namespace
}  // namespace orslam::dynamic
