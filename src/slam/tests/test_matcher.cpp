// Projection and descriptor matching on synthetic geometry with known correspondences.
#include <gtest/gtest.h>

#include "slam/matcher.h"
#include "synthetic_scene.h"

namespace orslam::slam {
namespace {

using test::camera_at;
using test::SyntheticView;

struct Score {
  int made = 0, correct = 0, possible = 0;
  double precision() const { return made == 0 ? 0.0 : static_cast<double>(correct) / made; }
  double recall() const { return possible == 0 ? 0.0 : static_cast<double>(correct) / possible; }
};

// Matches in `frame` against the truth: the landmark of a feature must be the one made for its point.
Score score_frame(const Frame& frame, const SyntheticView& view, const std::vector<LandmarkId>& lm_of,
                  const std::vector<char>& matchable) {
  Score s;
  for (std::size_t f = 0; f < frame.landmarks.size(); ++f) {
    const int p = view.point_of[f];
    if (p >= 0 && matchable[static_cast<std::size_t>(p)]) ++s.possible;
    if (frame.landmarks[f] == kNoId) continue;
    ++s.made;
    if (p >= 0 && lm_of[static_cast<std::size_t>(p)] == frame.landmarks[f]) ++s.correct;
  }
  return s;
}

std::vector<char> points_in(const SyntheticView& v, std::size_t n) {
  std::vector<char> in(n, 0);
  for (int p : v.point_of) {
    if (p >= 0) in[static_cast<std::size_t>(p)] = 1;
  }
  return in;
}

// A small perturbation of a pose (the error of a prediction).
Pose perturbed(const Pose& cam_from_world, double metres, double radians) {
  Vector6d xi;
  xi << metres, -0.5 * metres, 0.7 * metres, radians, -0.6 * radians, 0.3 * radians;
  return se3_exp(xi) * cam_from_world;
}

class MatcherTest : public ::testing::Test {
 protected:
  const FrameGeometry g = test::synthetic_geometry();
  const test::SyntheticScene scene = test::make_scene(1500, 3);
};

TEST_F(MatcherTest, SearchLastFrameFindsTheLastFramesLandmarksAtThePrediction) {
  const Pose kf_pose = camera_at({0, 0, 0}, 0, 0, 0).inverse();
  const Pose last_pose = camera_at({0.03, 0.01, 0.02}, 0.01, -0.02, 0.0).inverse();
  const Pose current_pose = camera_at({0.06, 0.015, 0.05}, 0.02, -0.04, 0.01).inverse();
  const SyntheticView kf_view = test::observe(scene, kf_pose, g, {.seed = 11});
  const SyntheticView last_view = test::observe(scene, last_pose, g, {.seed = 12});
  const SyntheticView current_view = test::observe(scene, current_pose, g, {.seed = 13});
  Map map;
  const KeyframeId kf = test::add_keyframe(map, kf_view, kf_pose, true);
  const std::vector<LandmarkId> lm_of = test::add_landmarks(map, scene, {{kf, &kf_view}}, g);

  Frame last = test::make_frame(last_view, last_pose);
  for (std::size_t f = 0; f < last.landmarks.size(); ++f) {
    const int p = last_view.point_of[f];
    if (p >= 0) last.landmarks[f] = lm_of[static_cast<std::size_t>(p)];
  }
  std::vector<char> matchable = points_in(last_view, scene.points.size());
  for (std::size_t p = 0; p < matchable.size(); ++p) matchable[p] = matchable[p] && lm_of[p] != kNoId;

  // Constant-velocity prediction a little off the truth.
  Frame current = test::make_frame(current_view, perturbed(current_pose, 0.01, 0.005));
  const int n = search_last_frame(current, last, map, g, 15.0);
  const Score s = score_frame(current, current_view, lm_of, matchable);
  EXPECT_EQ(n, s.made);
  EXPECT_GT(s.possible, 800);
  EXPECT_GE(s.precision(), 0.95) << s.correct << " / " << s.made;
  EXPECT_GE(s.recall(), 0.90) << s.correct << " / " << s.possible;

  // A prediction 8 degrees off puts every window in the wrong place.
  Frame wrong = test::make_frame(current_view, perturbed(current_pose, 0.0, 0.14));
  search_last_frame(wrong, last, map, g, 15.0);
  const Score w = score_frame(wrong, current_view, lm_of, matchable);
  EXPECT_LT(w.correct, s.possible / 20);
}

TEST_F(MatcherTest, ProjectIntoFrameAppliesTheFrustumScaleAndViewingAngleTests) {
  const Pose kf_pose = camera_at({0, 0, 0}, 0, 0, 0).inverse();
  const SyntheticView kf_view = test::observe(scene, kf_pose, g, {.clutter = 0, .seed = 21});
  Map map;
  const KeyframeId kf = test::add_keyframe(map, kf_view, kf_pose, true);
  const std::vector<LandmarkId> lm_of = test::add_landmarks(map, scene, {{kf, &kf_view}}, g);
  const std::size_t p = static_cast<std::size_t>(kf_view.point_of[0]);
  const Landmark& lm = map.landmark(lm_of[p]);

  ProjectedLandmark out;
  ASSERT_TRUE(project_into_frame(lm, kf_pose, g, out));
  EXPECT_EQ(out.id, lm.id);
  EXPECT_LT((out.pixel - g.camera.project(kf_pose * lm.position)).norm(), 1e-9);
  const Eigen::Vector3d ray = lm.position.normalized();  // the keyframe is at the origin
  // 5% farther than the keyframe along the same ray: the level of the observation.
  ASSERT_TRUE(project_into_frame(lm, camera_at(-0.05 * lm.position, 0, 0, 0).inverse(), g, out));
  EXPECT_EQ(out.level, scene.levels[p]);
  // Behind the camera: turned around at the same place.
  EXPECT_FALSE(project_into_frame(lm, camera_at({0, 0, 0}, 0, M_PI, 0).inverse(), g, out));
  // Beyond the scale-invariance range along the viewing ray (so it stays in the image).
  EXPECT_FALSE(project_into_frame(lm, camera_at(lm.position - 3.0 * lm.max_distance * ray, 0, 0, 0).inverse(), g, out));
  // Looking at the landmark from the same distance, rotated about it by `angle` about y:
  // accepted at 20 degrees from the mean viewing direction, rejected at 75 (> 60).
  const double distance = lm.position.norm();
  const auto looking_at_from = [&](double angle) {
    const Eigen::Vector3d dir = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()) * ray;
    const Eigen::Vector3d center = lm.position - distance * dir;
    const double yaw = std::atan2(dir.x(), dir.z());
    const double pitch = -std::asin(dir.y());
    return camera_at(center, pitch, yaw, 0).inverse();
  };
  ASSERT_TRUE(project_into_frame(lm, looking_at_from(20.0 * M_PI / 180.0), g, out));
  EXPECT_LT((out.pixel - Eigen::Vector2d(g.camera.cx, g.camera.cy)).norm(), 1.0);  // the camera looks at it
  EXPECT_FALSE(project_into_frame(lm, looking_at_from(75.0 * M_PI / 180.0), g, out));
}

TEST_F(MatcherTest, SearchLocalLandmarksMatchesProjectedMapPoints) {
  const Pose kf1_pose = camera_at({0, 0, 0}, 0, 0, 0).inverse();
  const Pose kf2_pose = camera_at({0.15, 0.0, 0.05}, 0.0, -0.05, 0.0).inverse();
  const Pose current_pose = camera_at({0.25, -0.05, 0.1}, 0.03, -0.08, 0.02).inverse();
  const SyntheticView v1 = test::observe(scene, kf1_pose, g, {.seed = 31});
  const SyntheticView v2 = test::observe(scene, kf2_pose, g, {.seed = 32});
  const SyntheticView vc = test::observe(scene, current_pose, g, {.seed = 33});
  Map map;
  const KeyframeId kf1 = test::add_keyframe(map, v1, kf1_pose, true);
  const KeyframeId kf2 = test::add_keyframe(map, v2, kf2_pose, false);
  const std::vector<LandmarkId> lm_of = test::add_landmarks(map, scene, {{kf1, &v1}, {kf2, &v2}}, g);

  // Pose after tracking the last frame: a few millimetres off.
  Frame current = test::make_frame(vc, perturbed(current_pose, 0.003, 0.001));
  std::vector<ProjectedLandmark> projected;
  for (const auto& [id, lm] : map.landmarks()) {
    ProjectedLandmark p;
    if (project_into_frame(lm, current.cam_from_world, g, p)) projected.push_back(p);
  }
  std::vector<char> matchable(scene.points.size(), 0);
  for (std::size_t p = 0; p < matchable.size(); ++p) matchable[p] = lm_of[p] != kNoId;
  const int n = search_local_landmarks(current, projected, map, g, 3.0);
  const Score s = score_frame(current, vc, lm_of, matchable);
  EXPECT_EQ(n, s.made);
  EXPECT_GT(s.possible, 800);
  EXPECT_GE(s.precision(), 0.95) << s.correct << " / " << s.made;
  EXPECT_GE(s.recall(), 0.90) << s.correct << " / " << s.possible;
}

TEST_F(MatcherTest, MatchKeyframeUsesDescriptorsAndRejectsInconsistentRotations) {
  // The camera rolls by 18 degrees between the keyframe and the frame: keypoint
  // orientations shift by the same amount for every true match (mid-bin of the
  // 12-degree rotation histogram, so the angle noise stays in one bin).
  const Pose kf_pose = camera_at({0, 0, 0}, 0, 0, 0).inverse();
  const Pose current_pose = camera_at({0.1, 0.02, 0.05}, 0.02, -0.05, 18.0 * M_PI / 180.0).inverse();
  const SyntheticView kf_view = test::observe(scene, kf_pose, g, {.seed = 41});
  // A fifth of the points are missing from the frame; impostors copy their descriptors
  // at random positions with random orientations.
  std::vector<char> missing(scene.points.size(), 0);
  for (std::size_t p = 0; p < missing.size(); p += 5) missing[p] = 1;
  SyntheticView vc = test::observe(scene, current_pose, g, {.angle_offset = -18.0f, .seed = 42}, missing);
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> ux(10, 630), uy(10, 470), angle(0, 360);
  std::vector<char> in_kf = points_in(kf_view, scene.points.size());
  int impostors = 0;
  for (std::size_t p = 0; p < missing.size(); ++p) {
    if (!missing[p] || !in_kf[p]) continue;
    test::push_feature(vc, {ux(rng), uy(rng)}, scene.levels[p], static_cast<float>(angle(rng)),
                       test::flip_bits(scene.descriptors[p], 6, rng), -1.0, -2 - static_cast<int>(p), g);
    ++impostors;
  }
  assign_to_grid(vc.features, g);
  Map map;
  const KeyframeId kf = test::add_keyframe(map, kf_view, kf_pose, true);
  const std::vector<LandmarkId> lm_of = test::add_landmarks(map, scene, {{kf, &kf_view}}, g);

  Frame current = test::make_frame(vc, Pose::Identity());  // no pose needed
  std::vector<char> matchable = in_kf;
  for (std::size_t p = 0; p < matchable.size(); ++p) matchable[p] = matchable[p] && !missing[p];
  const int n = match_keyframe(current, map.keyframe(kf), map, 0.7);
  const Score s = score_frame(current, vc, lm_of, matchable);
  int impostor_matches = 0;
  for (std::size_t f = 0; f < current.landmarks.size(); ++f) {
    if (current.landmarks[f] != kNoId && vc.point_of[f] <= -2) ++impostor_matches;
  }
  EXPECT_EQ(n, s.made);
  EXPECT_GT(s.possible, 500);
  EXPECT_GT(impostors, 100);
  EXPECT_GE(s.precision(), 0.95) << s.correct << " / " << s.made;
  EXPECT_GE(s.recall(), 0.90) << s.correct << " / " << s.possible;
  // Only impostors whose random orientation happens to agree with the roll survive (about 1 in 30).
  EXPECT_LT(impostor_matches, impostors / 8) << impostor_matches << " of " << impostors;
}

TEST_F(MatcherTest, SearchForTriangulationPairsUnmatchedFeaturesOnTheEpipolarLine) {
  const Pose a_pose = camera_at({0, 0, 0}, 0, 0, 0).inverse();
  const Pose b_pose = camera_at({0.3, 0.05, 0.0}, 0.0, -0.06, 0.01).inverse();
  const SyntheticView va = test::observe(scene, a_pose, g, {.seed = 51});
  // Impostors in b: copies of the descriptors of points missing from b, off their epipolar line.
  std::vector<char> missing(scene.points.size(), 0);
  for (std::size_t p = 0; p < missing.size(); p += 7) missing[p] = 1;
  SyntheticView vb = test::observe(scene, b_pose, g, {.seed = 52}, missing);
  std::mt19937 rng(53);
  std::uniform_real_distribution<double> ux(10, 630), uy(10, 470);
  const std::vector<char> in_a = points_in(va, scene.points.size());
  int impostors = 0;
  for (std::size_t p = 0; p < missing.size(); ++p) {
    if (!missing[p] || !in_a[p]) continue;
    test::push_feature(vb, {ux(rng), uy(rng)}, scene.levels[p], scene.angles[p], test::flip_bits(scene.descriptors[p], 6, rng),
                       -1.0, -2 - static_cast<int>(p), g);
    ++impostors;
  }
  assign_to_grid(vb.features, g);
  Map map;
  const KeyframeId a = test::add_keyframe(map, va, a_pose, true);
  const KeyframeId b = test::add_keyframe(map, vb, b_pose, false);
  // Half of the points already are landmarks in both keyframes: their features must not be paired.
  std::vector<char> is_landmark(scene.points.size(), 0);
  for (std::size_t p = 0; p < is_landmark.size(); p += 2) is_landmark[p] = 1;
  for (const auto& [kf, view] : {std::pair<KeyframeId, const test::SyntheticView*>{a, &va}, {b, &vb}}) {
    for (std::size_t f = 0; f < view->point_of.size(); ++f) {
      const int p = view->point_of[f];
      if (p >= 0 && is_landmark[static_cast<std::size_t>(p)]) map.keyframe(kf).landmarks[f] = 1'000'000 + static_cast<LandmarkId>(p);
    }
  }
  const std::vector<char> in_b = points_in(vb, scene.points.size());
  int possible = 0;
  for (std::size_t p = 0; p < in_a.size(); ++p) possible += in_a[p] && in_b[p] && !is_landmark[p];

  const auto pairs = search_for_triangulation(map.keyframe(a), map.keyframe(b), g);
  int correct = 0, impostor_pairs = 0, on_landmarks = 0;
  for (const auto& [ia, ib] : pairs) {
    const int pa = va.point_of[static_cast<std::size_t>(ia)], pb = vb.point_of[static_cast<std::size_t>(ib)];
    if (pa >= 0 && pa == pb) ++correct;
    if (pb <= -2) ++impostor_pairs;
    if (map.keyframe(a).landmarks[static_cast<std::size_t>(ia)] != kNoId ||
        map.keyframe(b).landmarks[static_cast<std::size_t>(ib)] != kNoId) {
      ++on_landmarks;
    }
  }
  EXPECT_GT(possible, 400);
  EXPECT_GT(impostors, 100);
  EXPECT_EQ(on_landmarks, 0);
  EXPECT_GE(static_cast<double>(correct) / static_cast<double>(pairs.size()), 0.95) << correct << " / " << pairs.size();
  EXPECT_GE(static_cast<double>(correct) / possible, 0.90) << correct << " / " << possible;
  EXPECT_LT(impostor_pairs, impostors / 20) << impostor_pairs << " of " << impostors;
}

}  // namespace
}  // namespace orslam::slam
