#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "dynamic/dynamic_labelling.h"
#include "dynamic/tests/synthetic_two_views.h"

namespace orslam::dynamic {
namespace {

using synthetic::make_two_views;
using synthetic::TwoViews;

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void expect_static_small_moving_large(const TwoViews& views, const std::vector<double>& gamma, double min_moving,
                                      double moving_fraction) {
  ASSERT_EQ(gamma.size(), views.reference.size());
  std::vector<double> static_gamma;
  int moving = 0, moving_large = 0;
  for (std::size_t i = 0; i < gamma.size(); ++i) {
    if (views.moving[i]) {
      ++moving;
      moving_large += gamma[i] > min_moving;
    } else {
      static_gamma.push_back(gamma[i]);
    }
  }
  EXPECT_LT(median(static_gamma), 0.4);  // noise 0.3 px per coordinate
  const auto static_large = std::count_if(static_gamma.begin(), static_gamma.end(), [](double g) { return g > 1.2; });
  EXPECT_LE(static_large, static_cast<long>(static_gamma.size() / 25));
  EXPECT_GE(moving_large, static_cast<int>(moving_fraction * moving));
}

TEST(EpipolarDistances, MovingPointsLeaveTheirEpipolarLines) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const TwoViews views = make_two_views(seed, 400, 60, true);
    expect_static_small_moving_large(views, epipolar_distances(views.reference, views.current), 2.0, 1.0);
  }
}

// As a Kinect frame gives them: 90 pairs, 0.8 px noise, 30% moving. Over 100 such views the
// static pairs beyond 2 px stay under 14% (USAC with MAGSAC++: 11.0%; OpenCV's classic
// FM_RANSAC, used before: 17.5%) and the moving ones beyond 2 px over 80% (83.7%).
TEST(EpipolarDistances, KinectLikeNoiseKeepsFewStaticPairsOffTheirLines) {
  int static_pairs = 0, static_off = 0, moving_pairs = 0, moving_off = 0;
  for (std::uint32_t seed = 1; seed <= 100; ++seed) {
    const TwoViews views = make_two_views(seed, 90, 27, false, 0.8);
    const std::vector<double> gamma = epipolar_distances(views.reference, views.current);
    ASSERT_EQ(gamma.size(), views.reference.size()) << "seed " << seed;
    for (std::size_t i = 0; i < gamma.size(); ++i) {
      (views.moving[i] ? moving_pairs : static_pairs) += 1;
      (views.moving[i] ? moving_off : static_off) += gamma[i] > 2.0;
    }
  }
  EXPECT_LT(static_off, 0.14 * static_pairs);
  EXPECT_GT(moving_off, 0.80 * moving_pairs);
}

TEST(EpipolarDistances, RandomMotionsMostlyLeaveTheirEpipolarLines) {
  const TwoViews views = make_two_views(4, 400, 60, false);
  expect_static_small_moving_large(views, epipolar_distances(views.reference, views.current), 1.5, 0.8);
}

TEST(EpipolarDistances, LmedsWorksToo) {
  EpipolarOptions options;
  options.method = EpipolarOptions::Method::lmeds;
  const TwoViews views = make_two_views(5, 300, 30, true);
  expect_static_small_moving_large(views, epipolar_distances(views.reference, views.current, options), 2.0, 1.0);
}

TEST(EpipolarDistances, NoiseFreeStaticPointsLieOnTheirLines) {
  const TwoViews views = make_two_views(6, 100, 10, true, 0.0);
  const std::vector<double> gamma = epipolar_distances(views.reference, views.current);
  ASSERT_EQ(gamma.size(), 100u);
  for (std::size_t i = 0; i < gamma.size(); ++i) {
    if (!views.moving[i]) {
      EXPECT_LT(gamma[i], 0.02) << i;  // float pixels in OpenCV
    }
  }
}

TEST(EpipolarDistances, TooFewPairsGiveNoCue) {
  const TwoViews views = make_two_views(7, 7, 0, true);
  EXPECT_TRUE(epipolar_distances(views.reference, views.current).empty());
  EXPECT_TRUE(epipolar_distances({}, {}).empty());
}

TEST(EpipolarDistances, DegenerateInputGivesNoCue) {
  // All pairs identical: no fundamental matrix.
  std::vector<Eigen::Vector2d> same(20, Eigen::Vector2d(100.0, 100.0));
  EXPECT_TRUE(epipolar_distances(same, same).empty());
}

TEST(EpipolarDistances, MismatchedSizesThrow) {
  const TwoViews views = make_two_views(8, 20, 0, true);
  std::span<const Eigen::Vector2d> fewer(views.current.data(), 19);
  EXPECT_THROW(epipolar_distances(views.reference, fewer), DegenerateInputError);
}

TEST(EpipolarOptions, BadValuesThrow) {
  EXPECT_NO_THROW(EpipolarOptions{}.validate());
  EpipolarOptions o;
  o.ransac_threshold_px = 0.0;
  EXPECT_THROW(o.validate(), ConfigError);
  o = {};
  o.confidence = 1.0;
  EXPECT_THROW(o.validate(), ConfigError);
  o = {};
  o.max_iterations = 0;
  EXPECT_THROW(o.validate(), ConfigError);
}

}  // namespace
}  // namespace orslam::dynamic
