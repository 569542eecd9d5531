#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <random>

#include "core/error.h"
#include "recon/knn_grid.h"
#include "recon/normals.h"
#include "recon/outlier_removal.h"
#include "synthetic.h"

namespace orslam::recon {
namespace {

// PCL's StatisticalOutlierRemoval written out by brute force.
std::vector<std::uint8_t> brute_force_inliers(const Points& points, std::size_t k, double std_ratio) {
  const std::size_t n = points.size();
  std::vector<double> mean(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<float> d2;
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i) d2.push_back((points[j] - points[i]).squaredNorm());
    }
    std::partial_sort(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(k), d2.end());
    double sum = 0.0;
    for (std::size_t q = 0; q < k; ++q) sum += std::sqrt(d2[q]);
    mean[i] = sum / static_cast<double>(k);
  }
  double s = 0.0, s2 = 0.0;
  for (double d : mean) s += d, s2 += d * d;
  const double mu = s / static_cast<double>(n);
  const double sigma = std::sqrt((s2 - s * s / static_cast<double>(n)) / static_cast<double>(n - 1));
  std::vector<std::uint8_t> inlier(n);
  for (std::size_t i = 0; i < n; ++i) inlier[i] = mean[i] <= mu + std_ratio * sigma;
  return inlier;
}

// A noisy plane patch with a sprinkle of far outliers and a dense blob.
Points plane_with_outliers(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 0.6f);
  std::normal_distribution<float> noise(0.0f, 0.002f);
  Points points;
  for (int i = 0; i < 3000; ++i) points.emplace_back(u(rng), u(rng), noise(rng));
  std::uniform_real_distribution<float> wide(-0.5f, 1.2f);
  for (int i = 0; i < 60; ++i) points.emplace_back(wide(rng), wide(rng), wide(rng));
  for (int i = 0; i < 300; ++i) points.emplace_back(0.3f + noise(rng), 0.3f + noise(rng), 0.2f + noise(rng));
  return points;
}

TEST(OutlierRemoval, IdenticalInlierSetsToBruteForce) {
  for (unsigned seed : {1u, 2u}) {
    const Points clouds[] = {testing::random_cloud(2500, seed), plane_with_outliers(seed)};
    for (const Points& points : clouds) {
      for (int k : {10, 100}) {
        const OutlierRemovalResult result = statistical_outliers(points, {.k = k, .std_ratio = 3.0});
        const auto expected = brute_force_inliers(points, static_cast<std::size_t>(k), 3.0);
        ASSERT_EQ(result.inlier.size(), expected.size());
        std::size_t expected_inliers = 0;
        for (std::size_t i = 0; i < expected.size(); ++i) {
          EXPECT_EQ(result.inlier[i], expected[i]) << "point " << i << " k " << k;
          expected_inliers += expected[i];
        }
        EXPECT_EQ(result.num_inliers, expected_inliers);
        EXPECT_LT(expected_inliers, points.size());  // the test removes something
      }
    }
  }
}

TEST(OutlierRemoval, RemovesFarOutliersOfAPlane) {
  const Points points = plane_with_outliers(5);
  const Points kept = remove_statistical_outliers(points, {.k = 30, .std_ratio = 1.0});
  std::size_t far = 0;
  for (const auto& p : kept) far += std::abs(p.z()) > 0.15f && (p - Eigen::Vector3f(0.3f, 0.3f, 0.2f)).norm() > 0.15f;
  EXPECT_EQ(far, 0u);
  EXPECT_GT(kept.size(), 3000u);
}

// flat_corner_mean_distance against a square grid's brute-force d_i: the corner's lies
// near it, its edges' and inner points' below it; and it is the threshold's floor.
TEST(OutlierRemoval, FlatCornerMeanDistanceBoundsAGridsOutline) {
  Points grid;
  for (int x = 0; x < 40; ++x) {
    for (int y = 0; y < 40; ++y) grid.emplace_back(0.01f * static_cast<float>(x), 0.01f * static_cast<float>(y), 0.0f);
  }
  const auto mean_distance = [&](const Eigen::Vector3f& at) {
    std::vector<float> d;
    for (const Eigen::Vector3f& p : grid) {
      if (p != at) d.push_back((p - at).norm());
    }
    std::partial_sort(d.begin(), d.begin() + 100, d.end());
    double sum = 0.0;
    for (int q = 0; q < 100; ++q) sum += d[static_cast<std::size_t>(q)];
    return sum / 100.0;
  };
  const double floor = flat_corner_mean_distance(100, 0.01);
  EXPECT_NEAR(floor, 0.0752, 0.0001);
  EXPECT_NEAR(mean_distance(grid[0]), floor, 0.1 * floor);                  // a corner: 7.0 spacings
  EXPECT_LT(mean_distance(grid[20]), 0.75 * floor);                         // an edge: 5.1
  EXPECT_LT(mean_distance(grid[20 * 40 + 20]), 0.55 * floor);               // inside: 3.8
  EXPECT_DOUBLE_EQ(classify_outliers({0.01f, 0.02f}, 3.0, floor).threshold, floor);
  EXPECT_GT(classify_outliers({0.01f, 0.02f, 0.5f}, 3.0, floor).threshold, floor);
}

TEST(KnnGrid, NeighboursMatchBruteForceWithDuplicatesAndSmallClouds) {
  Points points = testing::random_cloud(400, 9, 0.1f);
  for (int i = 0; i < 20; ++i) points.push_back(points[static_cast<std::size_t>(i)]);  // exact duplicates
  points.emplace_back(5.0f, 5.0f, 5.0f);                                              // isolated far point
  for (std::size_t k : {1u, 7u, 50u}) {
    std::vector<float> kth(points.size(), -1.0f);
    for_each_knn(points, k, [&](std::uint32_t i, std::span<const std::uint32_t> nb, std::span<const float> d2) {
      ASSERT_EQ(nb.size(), k);
      for (std::uint32_t j : nb) ASSERT_NE(j, i);
      kth[i] = *std::max_element(d2.begin(), d2.end());
    });
    for (std::size_t i = 0; i < points.size(); ++i) {
      std::vector<float> d2;
      for (std::size_t j = 0; j < points.size(); ++j) {
        if (j != i) d2.push_back((points[j] - points[i]).squaredNorm());
      }
      std::nth_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(k - 1), d2.end());
      EXPECT_FLOAT_EQ(kth[i], d2[k - 1]);
    }
  }
  const Points three = testing::random_cloud(3, 1);
  std::atomic<std::size_t> visited = 0;  // the visitor runs on several threads
  for_each_knn(three, 100, [&](std::uint32_t, std::span<const std::uint32_t> nb, std::span<const float>) {
    EXPECT_EQ(nb.size(), 2u);
    ++visited;
  });
  EXPECT_EQ(visited.load(), 3u);
}

// A flat patch like a voxelized table top: a 1 cm grid of nx x ny points, each jittered by
// up to 3 mm on every axis.
Points voxelized_patch(int nx, int ny, unsigned seed) {
  Points points;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> jitter(-0.003f, 0.003f);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      points.emplace_back(0.01f * static_cast<float>(i) + jitter(rng), 0.01f * static_cast<float>(j) + jitter(rng), jitter(rng));
    }
  }
  return points;
}

// for_each_knn against brute force on every point: the k neighbours' squared distances,
// their distance sum and the k-th distance.
void expect_neighbours_match_brute_force(const Points& points, std::size_t k) {
  std::vector<float> kth(points.size(), -1.0f);
  std::vector<double> sum(points.size(), -1.0);
  for_each_knn(points, k, [&](std::uint32_t i, std::span<const std::uint32_t> nb, std::span<const float> d2) {
    ASSERT_EQ(nb.size(), k);
    sum[i] = 0.0;
    for (std::size_t q = 0; q < nb.size(); ++q) {
      ASSERT_NE(nb[q], i);
      ASSERT_FLOAT_EQ(d2[q], (points[nb[q]] - points[i]).squaredNorm());
      sum[i] += std::sqrt(d2[q]);
    }
    kth[i] = *std::max_element(d2.begin(), d2.end());
  });
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::vector<float> d2;
    for (std::size_t j = 0; j < points.size(); ++j) {
      if (j != i) d2.push_back((points[j] - points[i]).squaredNorm());
    }
    std::sort(d2.begin(), d2.end());
    double expected = 0.0;
    for (std::size_t q = 0; q < k; ++q) expected += std::sqrt(d2[q]);
    EXPECT_FLOAT_EQ(kth[i], d2[k - 1]) << "k " << k << ", point " << i;
    EXPECT_NEAR(sum[i], expected, 1e-5 * expected) << "k " << k << ", point " << i;
  }
}

// A voxelized surface like the table's: interior points find their k nearest within the
// first radius, edge and corner points (k-th 1.4-2x farther) need the wider one or the
// coarse pass. k = 101 searches the fine block, k = 10 (the ICP's source normals) the coarse one.
TEST(KnnGrid, SurfaceNeighboursMatchBruteForceInsideAndAtTheEdges) {
  Points points = voxelized_patch(50, 40, 3);
  for (int i = 0; i < 30; ++i) points.emplace_back(0.6f + 0.02f * static_cast<float>(i), 0.2f, 0.1f);  // a sparse line
  for (const std::size_t k : {std::size_t{101}, std::size_t{10}}) expect_neighbours_match_brute_force(points, k);
}

// Fragments apart from a surface, at every distance the searches reach: a patch 12 cm
// off (the blocks' ring growth), clusters 0.5 and 1.5 m off (the coarse pass) and lone
// points 3 and 8 m off (the coarse grid's cells in order of distance).
Points surface_with_fragments() {
  Points points = voxelized_patch(60, 40, 11);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) points.emplace_back(0.2f + 0.01f * static_cast<float>(i), 0.1f + 0.01f * static_cast<float>(j), 0.12f);
  }
  const Points blob = testing::random_cloud(40, 12, 0.02f);
  for (const Eigen::Vector3f& p : blob) points.push_back(p + Eigen::Vector3f(1.1f, 0.2f, 0.3f));
  for (const Eigen::Vector3f& p : blob) points.push_back(p + Eigen::Vector3f(0.3f, -1.5f, 0.1f));
  points.emplace_back(3.0f, 0.5f, 0.2f);
  points.emplace_back(-4.0f, 6.0f, 3.0f);
  return points;
}

TEST(KnnGrid, FragmentsFarFromTheSurfaceMatchBruteForce) {
  const Points points = surface_with_fragments();
  for (const std::size_t k : {std::size_t{101}, std::size_t{10}}) expect_neighbours_match_brute_force(points, k);
}

// Only the flagged points are visited, the sparse ones (coarse pass) included.
TEST(KnnGrid, VisitsOnlyTheFlaggedPoints) {
  const Points points = surface_with_fragments();
  std::vector<std::uint8_t> flagged(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); i += 7) flagged[i] = 1;
  flagged.back() = 1;  // a lone point 8 m off
  std::vector<std::atomic<int>> visits(points.size());  // the visitor runs on several threads
  for_each_knn_summary(points, 101, 0, [&](std::uint32_t i, const KnnSummary& summary) {
    EXPECT_EQ(summary.count, 101u);
    ++visits[i];
  }, &flagged);
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_EQ(visits[i].load(), flagged[i]) << "point " << i;
}

TEST(KnnGrid, NearestFirstPutsTheNearestNeighboursAhead) {
  Points points = testing::random_cloud(3000, 4, 0.2f);
  for (int i = 0; i < 30; ++i) points.push_back(points[static_cast<std::size_t>(i)]);  // ties at distance 0
  points.emplace_back(3.0f, 3.0f, 3.0f);                                              // a sparse point
  for (const auto& [k, first] : {std::pair<std::size_t, std::size_t>{101, 20}, {50, 1}, {30, 29}}) {
    std::vector<std::uint8_t> ordered(points.size(), 0);
    for_each_knn(
        points, k,
        [&](std::uint32_t i, std::span<const std::uint32_t> nb, std::span<const float> d2) {
          ASSERT_EQ(nb.size(), k);
          const float nearest_max = *std::max_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(first));
          const float rest_min = *std::min_element(d2.begin() + static_cast<std::ptrdiff_t>(first), d2.end());
          ordered[i] = nearest_max <= rest_min;
        },
        nullptr, 0.0f, first);
    EXPECT_EQ(std::count(ordered.begin(), ordered.end(), 1), static_cast<std::ptrdiff_t>(points.size())) << k << " " << first;
  }
}

// The summary of a neighbourhood against brute force: a voxelized surface (interior,
// edges, a sparse line for the coarse pass), exact duplicates (ties), and clouds with fewer
// points than k.
TEST(KnnGrid, SummaryMatchesBruteForce) {
  Points surface = voxelized_patch(45, 35, 8);
  for (int i = 0; i < 20; ++i) surface.emplace_back(0.5f + 0.03f * static_cast<float>(i), 0.1f, 0.2f);
  Points duplicates = testing::random_cloud(600, 2, 0.1f);
  for (int i = 0; i < 40; ++i) duplicates.push_back(duplicates[static_cast<std::size_t>(i)]);
  const Points clouds[] = {surface, duplicates, testing::random_cloud(5, 3)};
  for (const Points& points : clouds) {
    for (const auto& [k, first] : {std::pair<std::size_t, std::size_t>{101, 20}, {100, 0}, {40, 40}, {7, 3}}) {
      std::vector<KnnSummary> summaries(points.size());
      std::vector<std::vector<std::uint32_t>> nearest(points.size());
      std::vector<int> visits(points.size(), 0);
      for_each_knn_summary(points, k, first, [&](std::uint32_t i, const KnnSummary& summary) {
        summaries[i] = summary;
        nearest[i].assign(summary.nearest.begin(), summary.nearest.end());  // the span lives only during the visit
        ++visits[i];
      });
      for (std::size_t i = 0; i < points.size(); ++i) {
        ASSERT_EQ(visits[i], 1);
        std::vector<float> d2;
        for (std::size_t j = 0; j < points.size(); ++j) {
          if (j != i) d2.push_back((points[j] - points[i]).squaredNorm());
        }
        std::sort(d2.begin(), d2.end());
        const std::size_t count = std::min(k, d2.size());
        ASSERT_EQ(summaries[i].count, count) << "k " << k << ", point " << i;
        double expected_sum = 0.0;
        for (std::size_t q = 0; q < count; ++q) expected_sum += std::sqrt(d2[q]);
        EXPECT_NEAR(summaries[i].distance_sum, expected_sum, 1e-5 * expected_sum + 1e-9) << "k " << k << ", point " << i;
        EXPECT_FLOAT_EQ(summaries[i].farthest_squared, d2[count - 1]) << "k " << k << ", point " << i;
        ASSERT_EQ(nearest[i].size(), std::min(first, count));
        std::vector<std::uint32_t> unique = nearest[i];
        std::sort(unique.begin(), unique.end());
        EXPECT_EQ(std::unique(unique.begin(), unique.end()), unique.end());
        for (std::uint32_t j : nearest[i]) {
          ASSERT_NE(j, i);
          // Among the nearest: no farther than the first-th distance.
          EXPECT_LE((points[j] - points[i]).squaredNorm(), d2[nearest[i].size() - 1]) << "k " << k << ", point " << i;
        }
      }
    }
  }
}

TEST(Normals, PlaneNormalsFaceTheViewpoint) {
  Points points;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) points.emplace_back(0.01f * static_cast<float>(i), 0.01f * static_cast<float>(j), 0.5f);
  }
  const Normals normals = estimate_normals(points, {.k = 12, .viewpoint = Eigen::Vector3f(0.2f, 0.2f, 2.0f)});
  for (const auto& n : normals) EXPECT_GT(n.z(), 0.999f);
}

TEST(OutlierRemoval, RejectsBadOptions) {
  EXPECT_THROW(statistical_outliers({}, {.k = 0}), ConfigError);
  EXPECT_THROW(statistical_outliers({}, {.k = 5, .std_ratio = -1.0}), ConfigError);
  EXPECT_TRUE(statistical_outliers({}, {}).inlier.empty());
}

}  // namespace
}  // namespace orslam::recon
