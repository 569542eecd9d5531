#include <gtest/gtest.h>

#include <map>
#include <random>
#include <tuple>

#include "core/error.h"
#include "recon/voxel_grid.h"
#include "recon/voxel_hash.h"
#include "synthetic.h"

namespace orslam::recon {
namespace {

TEST(VoxelGrid, CentroidsOfKnownClustersAreExact) {
  // Four points around each centre of a 5x5x5 grid of 10 mm voxels, placed
  // symmetrically so the centroid is the centre.
  Points points;
  std::map<std::tuple<int, int, int>, Eigen::Vector3f> expected;
  for (int i = -2; i <= 2; ++i) {
    for (int j = -2; j <= 2; ++j) {
      for (int k = -2; k <= 2; ++k) {
        const Eigen::Vector3f centre(0.01f * static_cast<float>(i) + 0.005f, 0.01f * static_cast<float>(j) + 0.004f,
                                     0.01f * static_cast<float>(k) + 0.006f);
        const Eigen::Vector3f offset(0.002f, -0.001f, 0.003f);
        points.push_back(centre + offset);
        points.push_back(centre - offset);
        points.push_back(centre + Eigen::Vector3f(-0.003f, 0.002f, 0.001f));
        points.push_back(centre - Eigen::Vector3f(-0.003f, 0.002f, 0.001f));
        expected[{i, j, k}] = centre;
      }
    }
  }
  const Points centroids = voxel_downsample(points, {.voxel_size = 0.01});
  ASSERT_EQ(centroids.size(), expected.size());
  for (const Eigen::Vector3f& c : centroids) {
    const Eigen::Vector3i v = voxel_coordinates(c, 100.0f);
    const Eigen::Vector3f& want = expected.at({v.x(), v.y(), v.z()});
    EXPECT_LT((c - want).norm(), 1e-6f);
  }
}

TEST(VoxelGrid, MatchesBruteForceGroupingOnRandomCloud) {
  const Points points = testing::random_cloud(20000, 7, 0.3f);
  std::map<std::tuple<int, int, int>, std::pair<Eigen::Vector3d, int>> groups;
  for (const auto& p : points) {
    const Eigen::Vector3i v = voxel_coordinates(p, 50.0f);
    auto& g = groups.try_emplace({v.x(), v.y(), v.z()}, Eigen::Vector3d::Zero(), 0).first->second;
    g.first += p.cast<double>();
    g.second += 1;
  }
  const Points centroids = voxel_downsample(points, {.voxel_size = 0.02});
  ASSERT_EQ(centroids.size(), groups.size());
  for (const auto& c : centroids) {
    const Eigen::Vector3i v = voxel_coordinates(c, 50.0f);
    const auto& g = groups.at({v.x(), v.y(), v.z()});
    EXPECT_LT((c.cast<double>() - g.first / g.second).norm(), 1e-6);
  }
}

TEST(VoxelGrid, AccumulatorMergesIncrementallyAndKeeps) {
  VoxelAccumulator acc({.voxel_size = 0.01});
  acc.add(Eigen::Vector3f(0.001f, 0.001f, 0.001f));
  acc.add(Eigen::Vector3f(0.003f, 0.003f, 0.003f), 3.0);
  acc.add(Eigen::Vector3f(0.015f, 0.0f, 0.0f));
  ASSERT_EQ(acc.size(), 2u);
  EXPECT_NEAR(acc.centroid(0).x(), 0.0025f, 1e-7f);
  EXPECT_DOUBLE_EQ(acc.weight(0), 4.0);
  acc.keep({0, 1});
  ASSERT_EQ(acc.size(), 1u);
  EXPECT_NEAR(acc.centroid(0).x(), 0.015f, 1e-7f);
  acc.add(Eigen::Vector3f(0.001f, 0.0f, 0.0f));  // the removed voxel starts afresh
  EXPECT_EQ(acc.size(), 2u);
  EXPECT_NEAR(acc.centroid(1).x(), 0.001f, 1e-7f);
}

TEST(VoxelGrid, RejectsBadInput) {
  EXPECT_THROW(voxel_downsample({}, {.voxel_size = 0.0}), ConfigError);
  EXPECT_THROW(voxel_coordinates(Eigen::Vector3f(1e9f, 0.0f, 0.0f), 100.0f), DegenerateInputError);
  const Points with_nan{Eigen::Vector3f(NAN, 0.0f, 0.0f), Eigen::Vector3f(0.0f, 0.0f, 0.0f)};
  EXPECT_EQ(voxel_downsample(with_nan).size(), 1u);  // non-finite points are skipped
}

TEST(VoxelIndex, FindsEveryInsertedKeyAcrossRehashes) {
  VoxelIndex index;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> u(-100000, 100000);
  std::map<VoxelKey, std::uint32_t> reference;
  for (std::uint32_t i = 0; i < 5000; ++i) {
    const VoxelKey key = pack_voxel(Eigen::Vector3i(u(rng), u(rng), u(rng)));
    const std::uint32_t got = index.insert(key, i);
    const auto [it, inserted] = reference.emplace(key, i);
    EXPECT_EQ(got, it->second);
  }
  EXPECT_EQ(index.size(), reference.size());
  for (const auto& [key, value] : reference) EXPECT_EQ(index.find(key), value);
  EXPECT_EQ(index.find(pack_voxel(Eigen::Vector3i(500000, 500000, 500000))), VoxelIndex::kNone);
}

}  // namespace
}  // namespace orslam::recon
