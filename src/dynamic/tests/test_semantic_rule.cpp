#include <gtest/gtest.h>

#include <array>

#include "core/error.h"
#include "dynamic/dynamic_labelling.h"

namespace orslam::dynamic {
namespace {

constexpr int kTable = 1, kHuman = 2;  // io/rig.h label ids

TEST(SemanticRule, FeaturesOnHumanPixelsAreDynamic) {
  cv::Mat labels(480, 640, CV_8UC1, cv::Scalar(0));
  labels(cv::Rect(100, 50, 80, 200)).setTo(kHuman);  // columns 100..179, rows 50..249
  labels(cv::Rect(300, 300, 50, 50)).setTo(kTable);
  const std::array<int, 1> dynamic_classes = {kHuman};
  EXPECT_TRUE(on_dynamic_class(labels, {120.0, 100.0}, dynamic_classes));
  EXPECT_TRUE(on_dynamic_class(labels, {179.4, 249.4}, dynamic_classes));   // rounds into the last pixel
  EXPECT_FALSE(on_dynamic_class(labels, {179.6, 100.0}, dynamic_classes));  // rounds to column 180
  EXPECT_FALSE(on_dynamic_class(labels, {99.4, 100.0}, dynamic_classes));
  EXPECT_FALSE(on_dynamic_class(labels, {320.0, 320.0}, dynamic_classes));  // a table is static
  EXPECT_FALSE(on_dynamic_class(labels, {10.0, 10.0}, dynamic_classes));
  const std::array<int, 2> both = {kTable, kHuman};
  EXPECT_TRUE(on_dynamic_class(labels, {320.0, 320.0}, both));
  EXPECT_FALSE(on_dynamic_class(labels, {120.0, 100.0}, std::span<const int>{}));
}

TEST(SemanticRule, PixelsOutsideTheImageOrWithoutLabelsAreNotDynamic) {
  cv::Mat labels(10, 10, CV_8UC1, cv::Scalar(kHuman));
  const std::array<int, 1> dynamic_classes = {kHuman};
  EXPECT_TRUE(on_dynamic_class(labels, {0.0, 0.0}, dynamic_classes));
  EXPECT_FALSE(on_dynamic_class(labels, {-0.6, 0.0}, dynamic_classes));
  EXPECT_FALSE(on_dynamic_class(labels, {9.6, 5.0}, dynamic_classes));
  EXPECT_FALSE(on_dynamic_class(labels, {5.0, 10.0}, dynamic_classes));
  EXPECT_FALSE(on_dynamic_class(labels, {std::nan(""), 5.0}, dynamic_classes));
  EXPECT_FALSE(on_dynamic_class(cv::Mat(), {5.0, 5.0}, dynamic_classes));
}

TEST(SemanticRule, WrongLabelImageTypeThrows) {
  cv::Mat labels(10, 10, CV_16UC1, cv::Scalar(kHuman));
  const std::array<int, 1> dynamic_classes = {kHuman};
  EXPECT_THROW(on_dynamic_class(labels, {5.0, 5.0}, dynamic_classes), DegenerateInputError);
}

TEST(DynamicMode, ParsesAndPrintsEveryMode) {
  for (DynamicMode mode : {DynamicMode::none, DynamicMode::semantic, DynamicMode::crf, DynamicMode::crf_semantic}) {
    EXPECT_EQ(parse_dynamic_mode(to_string(mode)), mode);
  }
  EXPECT_EQ(parse_dynamic_mode("crf+semantic"), DynamicMode::crf_semantic);
  EXPECT_EQ(to_string(DynamicMode::crf_semantic), "crf+semantic");
  EXPECT_EQ(to_string(DynamicMode::none), "none");
  EXPECT_THROW(parse_dynamic_mode("CRF"), ConfigError);
  EXPECT_THROW(parse_dynamic_mode("crf_semantic"), ConfigError);
  EXPECT_THROW(parse_dynamic_mode(""), ConfigError);
}

TEST(DynamicMode, SaysWhichRulesApply) {
  EXPECT_FALSE(uses_crf(DynamicMode::none));
  EXPECT_FALSE(uses_semantic(DynamicMode::none));
  EXPECT_FALSE(uses_crf(DynamicMode::semantic));
  EXPECT_TRUE(uses_semantic(DynamicMode::semantic));
  EXPECT_TRUE(uses_crf(DynamicMode::crf));
  EXPECT_FALSE(uses_semantic(DynamicMode::crf));
  EXPECT_TRUE(uses_crf(DynamicMode::crf_semantic));
  EXPECT_TRUE(uses_semantic(DynamicMode::crf_semantic));
}

}  // namespace
}  // namespace orslam::dynamic
