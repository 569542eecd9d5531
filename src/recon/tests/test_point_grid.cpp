#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "recon/point_grid.h"
#include "synthetic.h"

namespace orslam::recon {
namespace {

// A clustered cloud (a plane patch on the lattice of the cell sizes below, a blob, a few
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
    // 0.3 m at 1 cm cells lies beyond the block search: the cells-by-distance path.
    for (const float max_distance : {0.0f, 0.01f, 0.05f, 0.3f, std::numeric_limits<float>::infinity()}) {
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

TEST(PointGrid, KnnMatchesBruteForceNearAndFar) {
  const Points points = clustered_cloud();
  for (const float cell : {0.01f, 0.2f}) {
    const PointGrid grid(points, cell);
    for (const std::size_t k : {std::size_t{1}, std::size_t{7}, std::size_t{101}}) {
      std::vector<std::uint32_t> ids(k);
      std::vector<float> d2(k);
      for (const Eigen::Vector3f& q : queries()) {
        const std::vector<float> expected = sorted_squared_distances(points, q);
        ASSERT_EQ(grid.knn(q, k, ids.data(), d2.data()), k);
        for (std::size_t i = 0; i < k; ++i) {
          EXPECT_FLOAT_EQ(d2[i], expected[i]) << "cell " << cell << " k " << k << " rank " << i;
          EXPECT_FLOAT_EQ((points[ids[i]] - q).squaredNorm(), d2[i]);
        }
      }
    }
  }
}

TEST(PointGrid, SmallAndEmptyClouds) {
  const Points three = {Eigen::Vector3f(0.0f, 0.0f, 0.0f), Eigen::Vector3f(1.0f, 0.0f, 0.0f), Eigen::Vector3f(0.0f, 2.0f, 0.0f)};
  const PointGrid grid(three, 0.1f);
  std::vector<std::uint32_t> ids(5);
  std::vector<float> d2(5);
  ASSERT_EQ(grid.knn(Eigen::Vector3f(0.9f, 0.0f, 0.0f), 5, ids.data(), d2.data()), 3u);
  EXPECT_EQ(ids[0], 1u);
  EXPECT_EQ(ids[1], 0u);
  EXPECT_EQ(ids[2], 2u);

  const PointGrid empty(Points{}, 0.1f);
  std::uint32_t index = 0;
  float squared = 0.0f;
  EXPECT_FALSE(empty.nearest(Eigen::Vector3f::Zero(), 1.0f, index, squared));
  EXPECT_EQ(empty.knn(Eigen::Vector3f::Zero(), 3, ids.data(), d2.data()), 0u);
}

}  // namespace
}  // namespace orslam::recon
