// Loop correction on a synthetic map: keyframes along an out-and-back path whose estimate
// drifted, the revisit's landmarks duplicated at drifted positions; close_loop must find
// the correction from the duplicated landmarks, fuse them and spread it over the path.
#include <gtest/gtest.h>

#include <algorithm>

#include "slam/loop_closer.h"
#include "synthetic_scene.h"

namespace orslam::slam {
namespace {

using test::camera_at;

constexpr int kKeyframes = 16;

// True world_from_cam of keyframe k (1-based): out along x by up to 1 m and back.
Pose true_world_from_cam(int k) {
  const double s = static_cast<double>(k - 1) / (kKeyframes - 1);
  const double x = 1.0 * std::sin(M_PI * s);
  return camera_at({x, 0.1 * std::sin(2 * M_PI * s), 0.2 * std::sin(M_PI * s)}, 0.0, -0.2 * std::sin(M_PI * s), 0.0);
}

// Drift of the estimate (world_est_from_world_true): grows linearly along the path; the
// revisit keyframes 14-16 and their landmarks share one drift (they were tracked together).
Pose drift(int k) {
  Vector6d xi;
  xi << 0.08, -0.04, 0.03, 0.01, 0.03, -0.02;
  return se3_exp(xi * (static_cast<double>(std::min(k, 15) - 1) / (kKeyframes - 1)));
}

double position_error(const Map& map, KeyframeId id) {
  return (map.keyframe(id).center() - true_world_from_cam(static_cast<int>(id)).translation()).norm();
}

TEST(LoopCloser, CorrectsADriftedRevisitAndSpreadsTheCorrection) {
  const FrameGeometry g = test::synthetic_geometry();
  const test::SyntheticScene scene = test::make_scene(900, 17);
  Map map;
  std::vector<test::SyntheticView> views;
  views.reserve(kKeyframes);
  for (int k = 1; k <= kKeyframes; ++k) {
    const Pose truth = true_world_from_cam(k);
    views.push_back(test::observe(scene, truth.inverse(), g, {.seed = 100u + static_cast<unsigned>(k)}));
    const KeyframeId id = test::add_keyframe(map, views.back(), (drift(k) * truth).inverse(), k == 1);
    if (k > 1) {
      map.keyframe(id).parent = id - 1;
      map.keyframe(id - 1).children.insert(id);
    }
  }
  // The start is mapped by keyframes 1-3 at the true positions; the revisit by 14-16 with
  // their own landmarks where the drifted keyframes put them.
  test::add_landmarks(map, scene, {{1, &views[0]}, {2, &views[1]}, {3, &views[2]}}, g);
  const std::vector<LandmarkId> revisit =
      test::add_landmarks(map, scene, {{14, &views[13]}, {15, &views[14]}, {16, &views[15]}}, g);
  for (std::size_t p = 0; p < revisit.size(); ++p) {
    if (revisit[p] == kNoId) continue;
    map.landmark(revisit[p]).position = drift(15) * scene.points[p];
  }
  // Some revisit landmarks seen by 14 or 16 but not by 15 also have their reference in keyframe
  // 13, outside the current keyframe's (15) covisible group: the group's correction moves
  // them, and the pose graph must not move them again with keyframe 13.
  std::vector<std::size_t> also_seen_by_13;
  for (std::size_t f = 0; f < views[12].point_of.size(); ++f) {
    const int p = views[12].point_of[f];
    if (p < 0 || revisit[static_cast<std::size_t>(p)] == kNoId) continue;
    const auto seen = [&](int k) { return std::ranges::count(views[static_cast<std::size_t>(k - 1)].point_of, p) > 0; };
    if (!(seen(14) || seen(16)) || seen(15)) continue;
    const LandmarkId id = revisit[static_cast<std::size_t>(p)];
    map.add_observation(id, 13, static_cast<int>(f));
    map.landmark(id).reference = 13;
    also_seen_by_13.push_back(static_cast<std::size_t>(p));
  }
  ASSERT_GE(also_seen_by_13.size(), 5u);
  for (KeyframeId id : {1, 2, 3, 13, 14, 15, 16}) map.update_connections(id);
  for (KeyframeId id = 4; id <= 13; ++id) {  // odometry links of the middle of the path
    map.keyframe(id).covisibility[id - 1] = map.keyframe(id - 1).covisibility[id] = 200;
  }
  map.keyframe(14).covisibility[13] = map.keyframe(13).covisibility[14] = 200;
  const std::size_t landmarks_before = map.landmark_count();
  const double error_end_before = position_error(map, 15), error_middle_before = position_error(map, 8);
  ASSERT_GT(error_end_before, 0.08);

  const LoopClosure r = close_loop(map, 15, 2, g, LoopOptions{});
  ASSERT_TRUE(r.closed);
  EXPECT_EQ(r.loop_keyframe, 2u);
  EXPECT_GT(r.inliers, 300);
  EXPECT_TRUE(map.keyframe(15).loop_edges.contains(2));
  // Duplicates fused into the old landmarks.
  EXPECT_LT(map.landmark_count(), landmarks_before - 300);
  // The revisit is back near the truth (the pose graph leaves it a share of the last
  // odometry step's error), the middle of the path much closer to it.
  for (KeyframeId id : {14, 15, 16}) EXPECT_LT(position_error(map, id), 0.1 * error_end_before) << "keyframe " << id;
  ASSERT_FALSE(map.keyframe(15).covisibility.contains(13));  // outside the group
  for (const std::size_t p : also_seen_by_13) {
    const LandmarkId id = revisit[p];
    if (!map.has_landmark(id)) continue;  // fused into an old one
    EXPECT_LT((map.landmark(id).position - scene.points[p]).norm(), 0.1 * error_end_before) << "point " << p;
  }
  EXPECT_LT(position_error(map, 8), 0.5 * error_middle_before);
  EXPECT_LT(position_error(map, 1), 1e-12);  // the fixed keyframe stays
}

TEST(LoopCloser, RejectsACandidateWithoutEnoughCommonLandmarks) {
  const FrameGeometry g = test::synthetic_geometry();
  const test::SyntheticScene a = test::make_scene(600, 18), b = test::make_scene(600, 19);
  Map map;
  const Pose pose = camera_at({0, 0, 0}, 0, 0, 0).inverse();
  const test::SyntheticView va = test::observe(a, pose, g, {.seed = 1}), vb = test::observe(b, pose, g, {.seed = 2});
  const KeyframeId ka = test::add_keyframe(map, va, pose, true), kb = test::add_keyframe(map, vb, pose, false);
  map.keyframe(kb).parent = ka;
  test::add_landmarks(map, a, {{ka, &va}}, g);
  test::add_landmarks(map, b, {{kb, &vb}}, g);
  const Pose kb_before = map.keyframe(kb).cam_from_world;
  const LoopClosure r = close_loop(map, kb, ka, g, LoopOptions{});  // different places: no common landmarks
  EXPECT_FALSE(r.closed);
  EXPECT_TRUE(map.keyframe(kb).cam_from_world.isApprox(kb_before));
}

}  // namespace
}  // namespace orslam::slam
