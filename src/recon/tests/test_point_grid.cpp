#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "core/error.h"
#include "recon/point_grid.h"
#include "synthetic.h"

namespace orslam::recon {
namespace {

// A clustered cloud (a plane patch on the lattice of the cell sizes below, a blob, two
// isolated points) and queries near it, on cell borders and far from it.
Points clustered_cloud() {
  Points points;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 30; ++j) points.emplace_back(0.01f * static_cast<float>(i), 0.01f * static_cast<float>(j), 0.0f);
  }
  for (const Eigen::Vector3f& p : testing::random_cloud(300, 5, 0.05f)) points.push_back(p + Eigen::Vector3f(0.2f, 0.1f, 0.3f));
  points.emplace_back(1.0f, -0.5f, 0.2f);
  points.emplace_back(-0.7f, 0.9f, -0.4f);
  return points;
}

Points queries() {
  Points result = testing::random_cloud(400, 9, 0.6f);
  for (const Eigen::Vector3f& p : testing::random_cloud(200, 10, 0.02f)) result.push_back(p + Eigen::Vector3f(0.15f, 0.1f, 0.0f));
  for (int i = 0; i < 20; ++i) result.emplace_back(0.05f * static_cast<float>(i), 0.1f, 0.0f);  // on cell borders
  result.emplace_back(3.0f, 3.0f, 3.0f);
  return result;
}

std::vector<float> sorted_squared_distances(const Points& points, const Eigen::Vector3f& query) {
  std::vector<float> d2;
  for (const Eigen::Vector3f& p : points) d2.push_back((p - query).squaredNorm());
  std::sort(d2.begin(), d2.end());
  return d2;
}

TEST(PointGrid, NearestWithinADistanceMatchesBruteForce) {
  const Points points = clustered_cloud();
  for (const float cell : {0.01f, 0.05f, 0.2f}) {
    const PointGrid grid(points, cell);
    ASSERT_EQ(grid.size(), points.size());
    for (const float max_distance : {0.0f, 0.6f * cell, cell, 2.5f * cell, 8.0f * cell}) {
      for (const Eigen::Vector3f& q : queries()) {
        const float best = sorted_squared_distances(points, q).front();
        std::uint32_t index = 0;
        float d2 = -1.0f;
        const bool found = grid.nearest(q, max_distance, index, d2);
        ASSERT_EQ(found, best <= max_distance * max_distance) << "cell " << cell << " max " << max_distance;
        if (!found) continue;
        ASSERT_LT(index, points.size());
        EXPECT_FLOAT_EQ(d2, best);
        EXPECT_FLOAT_EQ((points[index] - q).squaredNorm(), best);
      }
    }
  }
}

TEST(PointGrid, EmptyCloudsAndTooWideSearches) {
  const PointGrid empty(Points{}, 0.1f);
  std::uint32_t index = 0;
  float squared = 0.0f;
  EXPECT_FALSE(empty.nearest(Eigen::Vector3f::Zero(), 0.5f, index, squared));
  const PointGrid grid(clustered_cloud(), 0.01f);
  EXPECT_THROW(grid.nearest(Eigen::Vector3f::Zero(), 0.2f, index, squared), DegenerateInputError);
  EXPECT_THROW(grid.nearest(Eigen::Vector3f::Zero(), std::numeric_limits<float>::infinity(), index, squared),
               DegenerateInputError);
}

}  // namespace
}  // namespace orslam::recon
