// Keyframe culling (ORB-SLAM's KeyFrameCulling) on five keyframes seeing the same points
// from the same place: keyframes whose landmarks three others see go, but one still
// queued for mapping (threaded: tracking links a new keyframe into the covisibility graph
// at once) and one holding a loop edge must stay.
#include <gtest/gtest.h>

#include <algorithm>

#include "slam/local_mapper.h"
#include "synthetic_scene.h"

namespace orslam::slam {
namespace {

struct Scene {
  FrameGeometry g = test::synthetic_geometry();
  test::SyntheticScene points = test::make_scene(400, 31, 1.0, 2.0);  // close points (depth < close_depth)
  std::vector<test::SyntheticView> views;
  Map map;

  Scene() {
    const Pose pose = test::camera_at({0, 0, 0}, 0, 0, 0).inverse();
    std::vector<std::pair<KeyframeId, const test::SyntheticView*>> observed;
    views.reserve(5);
    for (int k = 0; k < 5; ++k) {
      const unsigned seed = 40u + static_cast<unsigned>(k);
      views.push_back(test::observe(points, pose, g, {.depth_fraction = 1.0, .clutter = 0, .seed = seed}));
      const KeyframeId id = test::add_keyframe(map, views.back(), pose, k == 0);
      if (k > 0) {
        map.keyframe(id).parent = id - 1;
        map.keyframe(id - 1).children.insert(id);
      }
      map.keyframe(id).mapped = true;
      observed.emplace_back(id, &views.back());
    }
    test::add_landmarks(map, points, observed, g);
    for (KeyframeId id = 1; id <= 5; ++id) map.update_connections(id);
  }
  std::vector<KeyframeId> cull() { return LocalMapper(SlamOptions{}, g).cull_keyframes(map, 5); }
};

TEST(KeyframeCulling, QueuedAndLoopKeyframesStay) {
  const std::vector<KeyframeId> culled = Scene().cull();
  ASSERT_FALSE(culled.empty());
  EXPECT_FALSE(std::ranges::count(culled, KeyframeId{1}));  // the anchor
  const KeyframeId first = culled.front();
  Scene queued;
  queued.map.keyframe(first).mapped = false;
  EXPECT_FALSE(std::ranges::count(queued.cull(), first));
  EXPECT_TRUE(queued.map.has_keyframe(first));
  Scene loop;
  loop.map.keyframe(first).loop_edges.insert(5);
  loop.map.keyframe(5).loop_edges.insert(first);
  EXPECT_FALSE(std::ranges::count(loop.cull(), first));
  EXPECT_TRUE(loop.map.has_keyframe(first));
}

}  // namespace
}  // namespace orslam::slam
