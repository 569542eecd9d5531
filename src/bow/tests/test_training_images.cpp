#include <gtest/gtest.h>

#include <fstream>

#include "bow/training_images.h"
#include "core/error.h"
#include "texture_data.h"
#include "core/testing/process_scratch.h"

namespace orslam::bow {
namespace {

TEST(TrainingImages, ListsImageFilesSortedAndRejectsEmptyFolders) {
  const auto paths = list_images(testing::texture_folder());
  EXPECT_EQ(paths.size(), 12u);
  EXPECT_TRUE(std::is_sorted(paths.begin(), paths.end()));
  const std::filesystem::path& empty = test::process_scratch("bow/no_images");
  std::ofstream(empty / "notes.txt") << "not an image\n";
  EXPECT_THROW(list_images(empty), InputError);
  EXPECT_THROW(list_images(empty / "missing"), InputError);
}

TEST(TrainingImages, EvenlySpacedSubset) {
  std::vector<std::filesystem::path> paths;
  for (int i = 0; i < 10; ++i) paths.emplace_back(std::to_string(i));
  const auto four = evenly_spaced(paths, 4);
  ASSERT_EQ(four.size(), 4u);
  EXPECT_EQ(four[0], "0");
  EXPECT_EQ(four[1], "2");
  EXPECT_EQ(four[3], "7");
  EXPECT_EQ(evenly_spaced(paths, 0).size(), 10u);
  EXPECT_EQ(evenly_spaced(paths, 20).size(), 10u);
}

TEST(TrainingImages, AugmentedViewsAreDeterministicVariedAndOfTheViewSize) {
  const cv::Mat& image = testing::texture_images().at(2);
  AugmentOptions options;
  options.views = 3;
  const auto a = augmented_views(image, options, 9);
  const auto b = augmented_views(image, options, 9);
  const auto c = augmented_views(image, options, 10);
  ASSERT_EQ(a.size(), 4u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].size(), cv::Size(640, 480));
    EXPECT_EQ(a[i].type(), CV_8UC1);
    EXPECT_EQ(cv::norm(a[i], b[i], cv::NORM_L1), 0.0);
  }
  EXPECT_EQ(cv::norm(a[0], c[0], cv::NORM_L1), 0.0);  // the fitted image does not depend on the seed
  EXPECT_GT(cv::norm(a[1], c[1], cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(a[1], a[2], cv::NORM_L1), 0.0);
  options.views = -1;
  EXPECT_THROW(augmented_views(image, options, 1), ConfigError);
}

TEST(TrainingImages, OrbDescriptorsAreBinaryRowsOfTheRequestedCount) {
  OrbOptions orb;
  orb.features = 300;
  const cv::Mat d = orb_descriptors(testing::texture_images().at(0), orb);
  EXPECT_EQ(d.cols, 32);
  EXPECT_EQ(d.type(), CV_8UC1);
  EXPECT_GT(d.rows, 200);
  EXPECT_LE(d.rows, 300);
  orb.scale_factor = 1.0f;
  EXPECT_THROW(orb_descriptors(testing::texture_images().at(0), orb), ConfigError);
}

}  // namespace
}  // namespace orslam::bow
