#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "features/descriptor_matching.h"

namespace orslam::features {
namespace {

TEST(DescriptorMatching, HammingDistance) {
  std::uint8_t a[32] = {}, b[32] = {};
  EXPECT_EQ(descriptor_distance(a, b), 0);
  b[0] = 0xFF;
  b[31] = 0x01;
  EXPECT_EQ(descriptor_distance(a, b), 9);
}

TEST(DescriptorMatching, BruteForceFindsAPermutationUnderNoise) {
  cv::RNG rng(3);
  cv::Mat train(200, 32, CV_8U);
  rng.fill(train, cv::RNG::UNIFORM, 0, 256);
  cv::Mat query(200, 32, CV_8U);
  for (int i = 0; i < 200; ++i) {
    const int source = (i * 37) % 200;
    train.row(source).copyTo(query.row(i));
    query.at<std::uint8_t>(i, i % 32) ^= 0x0F;  // 4 flipped bits
  }
  const auto matches = match_brute_force(query, train, kMatchThresholdLow, 0.8);
  ASSERT_EQ(matches.size(), 200u);
  for (const auto& m : matches) {
    EXPECT_EQ(m.train, (m.query * 37) % 200);
    EXPECT_EQ(m.distance, 4);
  }
  // Restricting the rows restricts the matches.
  const auto some = match_brute_force(query, train, kMatchThresholdLow, 0.8, {0, 1, 2}, {});
  EXPECT_EQ(some.size(), 3u);
}

TEST(DescriptorMatching, GroupsRestrictTheCandidatesAndTheRatioTest) {
  cv::RNG rng(5);
  cv::Mat train(4, 32, CV_8U);
  rng.fill(train, cv::RNG::UNIFORM, 0, 256);
  cv::Mat query(2, 32, CV_8U);
  // Query 0 is train 0 with 2 flipped bits and train 1 with 3: all pairs fail the
  // ratio test (2 >= 0.6 * 3), its group {0, 2} does not.
  train.row(0).copyTo(train.row(1));
  train.at<std::uint8_t>(1, 5) ^= 0x01;
  train.row(0).copyTo(query.row(0));
  query.at<std::uint8_t>(0, 0) ^= 0x03;
  // Query 1 is train 3 exactly, but its group only holds train 1 and 2: no match
  // within the threshold.
  train.row(3).copyTo(query.row(1));
  EXPECT_TRUE(match_brute_force(query, train, kMatchThresholdLow, 0.6, {0}, {}).empty());
  const auto matches = match_within_groups(query, train, kMatchThresholdLow, 0.6, {{{0}, {0, 2}}, {{1}, {1, 2}}});
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].query, 0);
  EXPECT_EQ(matches[0].train, 0);
  EXPECT_EQ(matches[0].distance, 2);
  // One group with every row is the brute force.
  const auto all = match_within_groups(query, train, kMatchThresholdLow, 0.8, {{{0, 1}, {0, 1, 2, 3}}});
  const auto brute = match_brute_force(query, train, kMatchThresholdLow, 0.8);
  ASSERT_EQ(all.size(), brute.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].train, brute[i].train);
}

TEST(DescriptorMatching, RotationHistogramRejectsOutliers) {
  std::vector<float> diffs(50, 10.0f);
  diffs.insert(diffs.end(), 20, 350.0f);
  diffs.push_back(180.0f);  // single outlier
  diffs.push_back(90.0f);
  diffs.push_back(95.0f);
  diffs.push_back(270.0f);
  const auto rejected = rotation_inconsistent(diffs);
  // Bins kept: 10 deg, 350 deg and one more of the singletons at most.
  EXPECT_GE(rejected.size(), 3u);
  for (int r : rejected) EXPECT_GE(r, 70);
}

TEST(DescriptorMatching, MostCentralDescriptor) {
  std::uint8_t d0[32] = {}, d1[32] = {}, d2[32] = {};
  d1[0] = 0x01;
  std::fill(d2, d2 + 32, 0xFF);
  EXPECT_EQ(most_central_descriptor({d2, d1, d0}), 1);
}

}  // namespace
}  // namespace orslam::features
