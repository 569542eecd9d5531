#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "bow/keyframe_database.h"

namespace orslam::bow {
namespace {

// Random L1-normalized vector over `words` words with about `size` entries.
BowVector random_bow(std::mt19937_64& rng, std::uint32_t words, std::size_t size) {
  std::map<std::uint32_t, double> entries;
  for (std::size_t i = 0; i < size; ++i) entries[static_cast<std::uint32_t>(rng() % words)] += 1.0 + rng() % 5;
  double total = 0.0;
  for (const auto& [w, x] : entries) total += x;
  BowVector bow;
  for (const auto& [w, x] : entries) bow.emplace_back(w, x / total);
  return bow;
}

TEST(KeyframeDatabase, QueryScoresEqualPairwiseScoresBestFirst) {
  std::mt19937_64 rng(11);
  KeyframeDatabase db;
  std::map<std::uint64_t, BowVector> keyframes;
  for (std::uint64_t id = 100; id < 400; ++id) {
    keyframes[id] = random_bow(rng, 2000, 150);
    db.add(id, keyframes[id]);
  }
  EXPECT_EQ(db.size(), 300u);
  for (int q = 0; q < 5; ++q) {
    const BowVector query = random_bow(rng, 2000, 150);
    const auto result = db.query(query, 1000);
    std::vector<std::pair<std::uint64_t, double>> expected;
    for (const auto& [id, bow] : keyframes) {
      const double s = score(query, bow);
      if (s > 0.0) expected.emplace_back(id, s);
    }
    std::sort(expected.begin(), expected.end(),
              [](const auto& a, const auto& b) { return a.second != b.second ? a.second > b.second : a.first < b.first; });
    ASSERT_EQ(result.size(), expected.size());
    for (std::size_t i = 0; i < result.size(); ++i) {
      EXPECT_EQ(result[i].first, expected[i].first);
      EXPECT_NEAR(result[i].second, expected[i].second, 1e-12);
    }
    const auto top = db.query(query, 7);
    ASSERT_EQ(top.size(), 7u);
    for (std::size_t i = 0; i < top.size(); ++i) EXPECT_EQ(top[i].first, expected[i].first);
  }
}

TEST(KeyframeDatabase, FindsTheKeyframeItselfWithScoreOne) {
  std::mt19937_64 rng(5);
  KeyframeDatabase db;
  std::vector<BowVector> bows;
  for (std::uint64_t id = 0; id < 50; ++id) {
    bows.push_back(random_bow(rng, 5000, 200));
    db.add(id, bows.back());
  }
  for (std::uint64_t id = 0; id < 50; id += 7) {
    const auto result = db.query(bows[id], 3);
    ASSERT_FALSE(result.empty());
    EXPECT_EQ(result[0].first, id);
    EXPECT_NEAR(result[0].second, 1.0, 1e-12);
  }
}

TEST(KeyframeDatabase, EraseAndReAdd) {
  KeyframeDatabase db;
  const BowVector a{{1, 0.5}, {2, 0.5}};
  const BowVector b{{2, 0.25}, {3, 0.75}};
  const BowVector c{{7, 1.0}};
  db.add(1, a);
  db.add(2, b);
  db.add(3, c);
  auto result = db.query(a, 10);
  ASSERT_EQ(result.size(), 2u);  // keyframe 3 shares no word
  EXPECT_EQ(result[0].first, 1u);
  EXPECT_EQ(result[1].first, 2u);
  EXPECT_DOUBLE_EQ(result[1].second, 0.25);

  const auto matches = db.query_matches(a, 10);
  EXPECT_EQ(matches[0].shared_words, 2u);
  EXPECT_EQ(matches[1].shared_words, 1u);

  db.erase(1);
  EXPECT_FALSE(db.contains(1));
  EXPECT_EQ(db.size(), 2u);
  result = db.query(a, 10);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].first, 2u);
  db.erase(1);  // unknown id: nothing happens
  EXPECT_EQ(db.size(), 2u);

  db.add(2, c);  // replaces keyframe 2's words
  EXPECT_TRUE(db.query(a, 10).empty());
  result = db.query(c, 10);
  ASSERT_EQ(result.size(), 2u);
  EXPECT_EQ(result[0].first, 2u);  // tie at score 1: lower id first
  EXPECT_EQ(result[1].first, 3u);

  db.add(9, a);  // reuses the freed slot
  result = db.query(a, 10);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].first, 9u);
  EXPECT_TRUE(db.query({}, 10).empty());
  EXPECT_TRUE(db.query(a, 0).empty());
  db.clear();
  EXPECT_EQ(db.size(), 0u);
  EXPECT_TRUE(db.query(c, 10).empty());
}

}  // namespace
}  // namespace orslam::bow
