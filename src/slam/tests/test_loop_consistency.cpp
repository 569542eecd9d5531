// Covisibility consistency of loop candidates over consecutive keyframes.
#include <gtest/gtest.h>

#include "slam/loop_consistency.h"

namespace orslam::slam {
namespace {

// Keyframes 1..20; 1-2-3-4-5-6 is one place (a chain of covisible neighbours), 10-11 another.
Map make_map() {
  Map map;
  for (int k = 0; k < 20; ++k) map.add_keyframe(Keyframe{});
  const auto link = [&](KeyframeId a, KeyframeId b) {
    map.keyframe(a).covisibility[b] = 50;
    map.keyframe(b).covisibility[a] = 50;
  };
  for (KeyframeId k = 1; k < 6; ++k) link(k, k + 1);
  link(10, 11);
  return map;
}

TEST(LoopConsistency, ConfirmsACandidateAfterThresholdConsistentKeyframes) {
  const Map map = make_map();
  LoopConsistency c(3);
  EXPECT_TRUE(c.confirm(map, {2}).empty());
  EXPECT_TRUE(c.confirm(map, {3}).empty());
  EXPECT_TRUE(c.confirm(map, {4, 10}).empty());  // the stray candidate does not break the chain
  EXPECT_EQ(c.confirm(map, {5}), std::vector<KeyframeId>{5});
}

TEST(LoopConsistency, AKeyframeWithoutCandidatesOrAnUnrelatedCandidateBreaksTheChain) {
  const Map map = make_map();
  LoopConsistency c(3);
  c.confirm(map, {2});
  c.confirm(map, {3});
  c.confirm(map, {});
  EXPECT_TRUE(c.confirm(map, {4}).empty());
  EXPECT_TRUE(c.confirm(map, {5}).empty());
  c.confirm(map, {10});  // somewhere else
  EXPECT_TRUE(c.confirm(map, {4}).empty());
  EXPECT_TRUE(c.confirm(map, {5}).empty());
  EXPECT_TRUE(c.confirm(map, {6}).empty());
  EXPECT_EQ(c.confirm(map, {5}), std::vector<KeyframeId>{5});
  c.reset();
  EXPECT_TRUE(c.confirm(map, {6}).empty());
}

TEST(LoopConsistency, ThresholdZeroAcceptsEveryCandidate) {
  const Map map = make_map();
  LoopConsistency c(0);
  EXPECT_EQ(c.confirm(map, {2, 10}), (std::vector<KeyframeId>{2, 10}));
}

}  // namespace
}  // namespace orslam::slam
