// The LC-CRF with its epipolar cue computed from two-view geometry: a person walks across the
// view of a moving camera in front of a wall; the features on the person must come out dynamic.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>

#include <Eigen/Geometry>

#include "dynamic/dynamic_labelling.h"
#include "dynamic/tests/synthetic_landmarks.h"

namespace orslam::dynamic {
namespace {

Eigen::Vector2d project(const Eigen::Vector3d& p_cam) {
  return {525.0 * p_cam.x() / p_cam.z() + 319.5, 525.0 * p_cam.y() / p_cam.z() + 239.5};
}

bool in_image(const Eigen::Vector2d& pixel) {
  return pixel.x() >= 0.0 && pixel.y() >= 0.0 && pixel.x() < 640.0 && pixel.y() < 480.0;
}

struct Frame {
  std::vector<LandmarkCues> cues;
  std::vector<Eigen::Vector2d> reference_pixels;
  std::vector<std::uint8_t> is_dynamic;
};

// Camera 10 frames (1/3 s) after the reference, 0.15 m forward, 0.03 m to the side and turned
// 3 degrees; a person 2.5 m away (a 0.5 x 1.7 m slab of features) walks 0.4 m across in the
// meantime. The person's features have the long-term cues of a walking person (recently
// created, reprojecting poorly), drawn as in synthetic_landmarks.h; gamma comes from the views.
// The room has depth (2..6 m): over a nearly planar background F is ill-conditioned and RANSAC
// takes the few off-plane points, e.g. a person standing still, for outliers. And a walk along
// the epipolar lines, e.g. parallel to a sideways camera motion, leaves gamma at the noise: then
// only alpha and beta can find the person.
Frame make_frame(std::uint32_t seed, double person_speed_m) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> wall_x(-2.5, 2.5), wall_y(-1.6, 1.6), wall_z(2.0, 6.0);
  std::uniform_real_distribution<double> body_x(-0.25, 0.25), body_y(-0.9, 0.8), body_z(-0.1, 0.1);
  std::normal_distribution<double> noise(0.0, 0.3), static_alpha(1.0, 0.3), person_alpha(3.5, 1.2);
  std::uniform_int_distribution<int> static_beta(5, 20), person_beta(1, 4);
  const Eigen::Isometry3d ref_from_world = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d cur_from_world =
      Eigen::Translation3d(-0.03, 0.0, -0.15) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d body_centre(0.2, 0.1, 2.5);
  const Eigen::Vector3d walk(person_speed_m, 0.0, 0.0);

  Frame frame;
  auto add = [&](const Eigen::Vector3d& p_ref_world, const Eigen::Vector3d& p_cur_world, bool dynamic) {
    const Eigen::Vector2d ref = project(ref_from_world * p_ref_world) + Eigen::Vector2d(noise(rng), noise(rng));
    const Eigen::Vector2d cur = project(cur_from_world * p_cur_world) + Eigen::Vector2d(noise(rng), noise(rng));
    if (!in_image(ref) || !in_image(cur)) return;
    LandmarkCues c;
    c.pixel = cur;
    const bool moving = dynamic && person_speed_m > 0.0;
    c.alpha = std::max(0.0, moving ? person_alpha(rng) : static_alpha(rng));
    c.beta = moving ? person_beta(rng) : static_beta(rng);
    frame.cues.push_back(c);
    frame.reference_pixels.push_back(ref);
    frame.is_dynamic.push_back(dynamic ? 1 : 0);
  };
  // The person's silhouette in the current image hides the wall behind it.
  auto hidden = [&](const Eigen::Vector3d& p_world) {
    const Eigen::Vector3d ray = cur_from_world * p_world;
    const Eigen::Vector3d body = cur_from_world * (body_centre + walk);
    const double scale = body.z() / ray.z();
    return std::abs(ray.x() * scale - body.x()) < 0.25 && ray.y() * scale - body.y() > -0.9 &&
           ray.y() * scale - body.y() < 0.8;
  };
  for (int i = 0; i < 1200; ++i) {
    const Eigen::Vector3d p{wall_x(rng), wall_y(rng), wall_z(rng)};
    if (!hidden(p)) add(p, p, false);
  }
  for (int i = 0; i < 120; ++i) {
    const Eigen::Vector3d p = body_centre + Eigen::Vector3d{body_x(rng), body_y(rng), body_z(rng)};
    add(p, p + walk, true);
  }
  return frame;
}

synthetic::PrecisionRecall label_frame(Frame& frame) {
  std::vector<Eigen::Vector2d> current;
  for (const LandmarkCues& c : frame.cues) current.push_back(c.pixel);
  const std::vector<double> gamma = epipolar_distances(frame.reference_pixels, current);
  EXPECT_EQ(gamma.size(), frame.cues.size());
  for (std::size_t i = 0; i < gamma.size(); ++i) frame.cues[i].gamma = gamma[i];
  return synthetic::precision_recall(frame.is_dynamic, label_landmarks(frame.cues).is_dynamic);
}

TEST(WalkingPerson, EpipolarCueAndNeighbourhoodFindThePerson) {
  synthetic::PrecisionRecall worst{1.0, 1.0};
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    Frame frame = make_frame(seed, 0.4);
    const auto pr = label_frame(frame);
    worst.precision = std::min(worst.precision, pr.precision);
    worst.recall = std::min(worst.recall, pr.recall);
  }
  std::cout << "walking person, gamma from two views, 5 seeds: worst precision " << worst.precision
            << ", worst recall " << worst.recall << "\n";
  EXPECT_GE(worst.precision, 0.9);
  EXPECT_GE(worst.recall, 0.9);
}

TEST(WalkingPerson, NobodyWalkingMeansNothingDynamic) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    Frame frame = make_frame(seed, 0.0);  // the "person" stands still: part of the static scene
    std::fill(frame.is_dynamic.begin(), frame.is_dynamic.end(), 0);
    std::vector<Eigen::Vector2d> current;
    for (const LandmarkCues& c : frame.cues) current.push_back(c.pixel);
    const std::vector<double> gamma = epipolar_distances(frame.reference_pixels, current);
    for (std::size_t i = 0; i < gamma.size(); ++i) frame.cues[i].gamma = gamma[i];
    const CrfResult result = label_landmarks(frame.cues);
    const auto rejected = std::count(result.is_dynamic.begin(), result.is_dynamic.end(), 1);
    std::cout << "static scene, seed " << seed << ": " << rejected << " of " << frame.cues.size() << " rejected\n";
    EXPECT_LE(rejected, static_cast<long>(frame.cues.size() / 100));
  }
}

}  // namespace
}  // namespace orslam::dynamic

