// New landmarks by triangulation in local mapping, on synthetic geometry with known points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <unordered_set>

#include "slam/local_mapper.h"
#include "synthetic_scene.h"

namespace orslam::slam {
namespace {

using test::camera_at;

struct TriangulationOutcome {
  int possible = 0;    // new points seen by both keyframes
  int created = 0;     // new landmarks
  int associated = 0;  // of those, observations of one and the same point
  std::vector<double> errors;      // metres, for the correctly associated ones
  std::vector<double> normalized;  // error / expected depth error of two-view triangulation
};

// Two keyframes 0.4 m apart share `old_points` landmarks (for the covisibility) and see
// the other points as unmatched features; process_keyframe must triangulate those.
TriangulationOutcome triangulate_scene(double pixel_noise, double depth_fraction) {
  const FrameGeometry g = test::synthetic_geometry();
  const test::SyntheticScene scene = test::make_scene(1200, 9, 1.5, 3.0);
  const Pose pose1 = camera_at({0, 0, 0}, 0, 0, 0).inverse();
  const Pose pose2 = camera_at({0.4, 0.05, 0.0}, 0.01, -0.12, 0.02).inverse();
  const test::SyntheticView v1 = test::observe(scene, pose1, g, {.pixel_noise = pixel_noise, .depth_fraction = 0.0, .seed = 61});
  const test::SyntheticView v2 =
      test::observe(scene, pose2, g, {.pixel_noise = pixel_noise, .depth_fraction = depth_fraction, .seed = 62});
  Map map;
  const KeyframeId kf1 = test::add_keyframe(map, v1, pose1, true);
  const KeyframeId kf2 = test::add_keyframe(map, v2, pose2, false);
  // Every third point is an existing landmark seen by both.
  std::vector<char> old_point(scene.points.size(), 0);
  for (std::size_t p = 0; p < old_point.size(); p += 3) old_point[p] = 1;
  std::vector<LandmarkId> lm_of(scene.points.size(), kNoId);
  std::vector<std::vector<int>> feature_of(2, std::vector<int>(scene.points.size(), -1));
  for (const auto& [k, kf, view] : {std::tuple{0, kf1, &v1}, std::tuple{1, kf2, &v2}}) {
    for (std::size_t f = 0; f < view->point_of.size(); ++f) {
      const int p = view->point_of[f];
      if (p < 0) continue;
      feature_of[static_cast<std::size_t>(k)][static_cast<std::size_t>(p)] = static_cast<int>(f);
    }
  }
  TriangulationOutcome out;
  for (std::size_t p = 0; p < scene.points.size(); ++p) {
    if (feature_of[0][p] < 0 || feature_of[1][p] < 0) continue;
    if (!old_point[p]) {
      ++out.possible;
      continue;
    }
    lm_of[p] = map.add_landmark(scene.points[p], kf1);
    map.add_observation(lm_of[p], kf1, feature_of[0][p]);
    map.add_observation(lm_of[p], kf2, feature_of[1][p]);
    map.update_landmark(lm_of[p], g);
  }
  map.update_connections(kf2);
  std::unordered_set<LandmarkId> before;
  for (const auto& [id, lm] : map.landmarks()) before.insert(id);

  LocalMapper mapper(SlamOptions{}, g);
  mapper.process_keyframe(map, kf2);
  for (const auto& [id, lm] : map.landmarks()) {
    if (before.contains(id)) continue;
    ++out.created;
    if (lm.observations.size() != 2 || !lm.observations.contains(kf1) || !lm.observations.contains(kf2)) continue;
    const int p1 = v1.point_of[static_cast<std::size_t>(lm.observations.at(kf1))];
    const int p2 = v2.point_of[static_cast<std::size_t>(lm.observations.at(kf2))];
    if (p1 < 0 || p1 != p2) continue;
    ++out.associated;
    const auto p = static_cast<std::size_t>(p1);
    const double error = (lm.position - scene.points[p]).norm();
    out.errors.push_back(error);
    // Depth error of two views: z^2 / (f b) times the disparity noise (both pixels, level-scaled).
    const double z = (pose1 * scene.points[p]).z();
    const double baseline = (pose1.inverse().translation() - pose2.inverse().translation()).norm();
    const double sigma = z * z / (g.camera.fx * baseline) * std::sqrt(2.0) * pixel_noise *
                         g.scales[static_cast<std::size_t>(scene.levels[p])];
    if (sigma > 0) out.normalized.push_back(error / sigma);
  }
  std::sort(out.errors.begin(), out.errors.end());
  std::sort(out.normalized.begin(), out.normalized.end());
  return out;
}

TEST(Triangulation, ExactObservationsGiveTheTruePoints) {
  const TriangulationOutcome r = triangulate_scene(0.0, 0.0);
  ASSERT_GT(r.possible, 300);
  EXPECT_GE(static_cast<double>(r.created) / r.possible, 0.95) << r.created << " of " << r.possible;
  EXPECT_EQ(r.associated, r.created);
  ASSERT_FALSE(r.errors.empty());
  EXPECT_LT(r.errors.back(), 1e-6);
}

TEST(Triangulation, NoisyObservationsGiveErrorsOfTheExpectedSize) {
  // 0.5 px noise (level-scaled), 0.4 m baseline, points at 1.5-3 m: the error of each point
  // relative to the two-view depth error z^2 / (f b) * sqrt(2) * noise is about |N(0, 1)|
  // (median 0.67), and the points with a depth in one keyframe are triangulated too.
  for (double depth_fraction : {0.0, 0.5}) {
    const TriangulationOutcome r = triangulate_scene(0.5, depth_fraction);
    ASSERT_GT(r.possible, 300);
    EXPECT_GE(static_cast<double>(r.associated) / r.possible, 0.90) << r.associated << " of " << r.possible;
    EXPECT_GE(static_cast<double>(r.associated) / r.created, 0.97) << r.associated << " of " << r.created;
    ASSERT_FALSE(r.normalized.empty());
    const double median = r.normalized[r.normalized.size() / 2];
    const double p95 = r.normalized[r.normalized.size() * 95 / 100];
    EXPECT_LT(median, 1.0) << "depth fraction " << depth_fraction;
    EXPECT_LT(p95, 2.5) << "depth fraction " << depth_fraction;
    EXPECT_LT(r.errors[r.errors.size() / 2], 0.025) << "depth fraction " << depth_fraction;  // metres
  }
}

}  // namespace
}  // namespace orslam::slam
