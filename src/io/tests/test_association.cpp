#include <random>

#include <gtest/gtest.h>

#include "io/association.h"

namespace orslam {
namespace {

// The associate.py algorithm written the slow, obvious way.
std::vector<IndexPair> brute_force(const std::vector<double>& a, const std::vector<double>& b, double max_diff,
                                   double offset) {
  struct C {
    double d;
    std::size_t i, j;
  };
  std::vector<C> c;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double d = std::abs(a[i] - (b[j] + offset));
      if (d < max_diff) c.push_back({d, i, j});
    }
  }
  std::sort(c.begin(), c.end(), [](const C& x, const C& y) {
    return std::tie(x.d, x.i, x.j) < std::tie(y.d, y.i, y.j);
  });
  std::vector<bool> ua(a.size()), ub(b.size());
  std::vector<IndexPair> m;
  for (const C& x : c) {
    if (ua[x.i] || ub[x.j]) continue;
    ua[x.i] = ub[x.j] = true;
    m.push_back({x.i, x.j});
  }
  std::sort(m.begin(), m.end(), [](const IndexPair& x, const IndexPair& y) { return x.a < y.a; });
  return m;
}

TEST(Association, MatchesBruteForceOnRandomStreams) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    std::uniform_real_distribution<double> jitter(0.0, 0.05);
    std::vector<double> a, b;
    double ta = 100.0, tb = 100.0 + jitter(rng);
    for (int i = 0; i < 200; ++i) a.push_back(ta += 0.01 + jitter(rng));  // ~30 Hz with gaps
    for (int i = 0; i < 400; ++i) b.push_back(tb += 0.005 + 0.5 * jitter(rng));
    const double offset = trial % 3 == 0 ? 0.013 : 0.0;
    const auto fast = associate_timestamps(a, b, 0.02, offset);
    const auto slow = brute_force(a, b, 0.02, offset);
    ASSERT_EQ(fast.size(), slow.size());
    for (std::size_t k = 0; k < fast.size(); ++k) {
      EXPECT_EQ(fast[k].a, slow[k].a);
      EXPECT_EQ(fast[k].b, slow[k].b);
    }
  }
}

TEST(Association, OneToOneGreedyBySmallestDifference) {
  // b[0] is nearest to both; a[1] is closer to it (0.001 vs 0.009) and wins, a[0] is
  // then left without a partner because b[1] is 0.025 away (not < 0.02).
  const std::vector<double> a = {1.000, 1.010};
  const std::vector<double> b = {1.009, 1.025};
  const auto m = associate_timestamps(a, b, 0.02);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].a, 1u);
  EXPECT_EQ(m[0].b, 0u);
  // Duplicated timestamps in b: each is used once.
  const auto d = associate_timestamps(std::vector<double>{1.0, 1.001}, std::vector<double>{1.0005, 1.0005}, 0.02);
  EXPECT_EQ(d.size(), 2u);
}

TEST(Association, RespectsMaxDifferenceAndOffset) {
  const std::vector<double> a = {1.0, 2.0, 3.0};
  const std::vector<double> b = {1.5, 2.019, 2.5};
  auto m = associate_timestamps(a, b, 0.02);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].a, 1u);
  EXPECT_EQ(m[0].b, 1u);
  // With offset 0.5, b + 0.5 = {2.0, 2.519, 3.0}: a[1]<->b[0] and a[2]<->b[2].
  m = associate_timestamps(a, b, 0.02, 0.5);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].b, 0u);
  EXPECT_EQ(m[1].b, 2u);
  EXPECT_TRUE(associate_timestamps(a, {}, 0.02).empty());
}

TEST(Association, ClosestIndex) {
  const std::vector<double> v = {1.0, 2.0, 4.0};
  EXPECT_EQ(closest_index(v, 0.0), 0u);
  EXPECT_EQ(closest_index(v, 2.9), 1u);
  EXPECT_EQ(closest_index(v, 3.0), 1u);  // tie -> earlier
  EXPECT_EQ(closest_index(v, 3.1), 2u);
  EXPECT_EQ(closest_index(v, 9.0), 2u);
}

}  // namespace
}  // namespace orslam
