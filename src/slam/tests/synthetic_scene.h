#pragma once
// Synthetic geometry for the matcher and mapping tests: known 3D points with ORB-like
// 256-bit descriptors, observed from known poses through the PinholeCamera with pixel
// noise, a few flipped descriptor bits per observation, clutter features that belong to
// no point, and features in shuffled order (so that no test passes by index coincidence).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "features/orb_extractor.h"
#include "slam/frame.h"
#include "slam/map.h"
#include "geometry/testing/vga_camera.h"

namespace orslam::slam::test {

using orslam::test::vga_camera;

inline FrameGeometry synthetic_geometry() {
  const PinholeCamera camera = vga_camera();
  const double bf = 40.0;
  return FrameGeometry::make(camera, 1000.0, bf, 40.0 * bf / camera.fx, features::OrbExtractor{});
}

inline cv::Mat random_descriptor(std::mt19937& rng) {
  cv::Mat d(1, 32, CV_8UC1);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int k = 0; k < 32; ++k) d.at<std::uint8_t>(0, k) = static_cast<std::uint8_t>(byte(rng));
  return d;
}

inline cv::Mat flip_bits(const cv::Mat& d, int bits, std::mt19937& rng) {
  cv::Mat out = d.clone();
  std::uniform_int_distribution<int> bit(0, 255);
  for (int k = 0; k < bits; ++k) {
    const int b = bit(rng);
    out.at<std::uint8_t>(0, b / 8) ^= static_cast<std::uint8_t>(1u << (b % 8));
  }
  return out;
}

struct SyntheticScene {
  std::vector<Eigen::Vector3d> points;  // world
  std::vector<cv::Mat> descriptors;     // 1 x 32 per point
  std::vector<float> angles;            // keypoint orientation (degrees) in a camera with no roll
  std::vector<int> levels;              // pyramid level per point
};

// n points in a box in front of a camera at the origin looking along +z.
inline SyntheticScene make_scene(int n, unsigned seed, double z_min = 2.0, double z_max = 4.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-2.0, 2.0), uy(-1.5, 1.5), uz(z_min, z_max), angle(0.0, 360.0);
  std::uniform_int_distribution<int> level(0, 2);
  SyntheticScene s;
  for (int i = 0; i < n; ++i) {
    s.points.emplace_back(ux(rng), uy(rng), uz(rng));
    s.descriptors.push_back(random_descriptor(rng));
    s.angles.push_back(static_cast<float>(angle(rng)));
    s.levels.push_back(level(rng));
  }
  return s;
}

struct ViewOptions {
  double pixel_noise = 0.5;    // px at level 0 (scaled with the level)
  int flipped_bits = 6;        // descriptor bits flipped per observation
  double depth_fraction = 0.5; // features that get a depth
  int clutter = 300;           // features of no point
  float angle_offset = 0.0f;   // added to every point's orientation (camera roll)
  unsigned seed = 1;
};

struct SyntheticView {
  FrameFeatures features;
  std::vector<int> point_of;  // per feature: index into the scene's points, -1 for clutter
};

inline void push_feature(SyntheticView& v, const Eigen::Vector2d& px, int level, float angle, const cv::Mat& descriptor,
                         double depth, int point, const FrameGeometry& g) {
  cv::KeyPoint kp(static_cast<float>(px.x()), static_cast<float>(px.y()), 31.0f, std::fmod(angle + 720.0f, 360.0f), 0.0f,
                  level);
  v.features.keypoints.push_back(kp);
  v.features.points.push_back(px);
  v.features.depth.push_back(depth > 0 ? static_cast<float>(depth) : -1.0f);
  v.features.u_right.push_back(depth > 0 ? static_cast<float>(px.x() - g.bf / depth) : -1.0f);
  v.features.descriptors.push_back(descriptor);
  v.point_of.push_back(point);
}

// Observes every point in front of the camera and inside the image; `skip` (optional)
// lists points to leave out of this view.
inline SyntheticView observe(const SyntheticScene& s, const Pose& cam_from_world, const FrameGeometry& g,
                             const ViewOptions& o, const std::vector<char>& skip = {}) {
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> noise(0.0, o.pixel_noise);
  std::normal_distribution<float> angle_noise(0.0f, 2.0f);
  std::uniform_real_distribution<double> u01(0.0, 1.0), ux(g.min_x, g.max_x), uy(g.min_y, g.max_y), angle(0.0, 360.0);
  std::uniform_int_distribution<int> level(0, 2);
  SyntheticView v;
  v.features.descriptors = cv::Mat(0, 32, CV_8UC1);
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (!skip.empty() && skip[i]) continue;
    const Eigen::Vector3d pc = cam_from_world * s.points[i];
    if (pc.z() <= 0.1) continue;
    const int l = s.levels[i];
    const double scale = g.scales[static_cast<std::size_t>(l)];
    const Eigen::Vector2d px = g.camera.project(pc) + scale * Eigen::Vector2d(noise(rng), noise(rng));
    if (!g.in_bounds(px)) continue;
    const double depth = u01(rng) < o.depth_fraction ? pc.z() : -1.0;
    push_feature(v, px, l, s.angles[i] + o.angle_offset + angle_noise(rng), flip_bits(s.descriptors[i], o.flipped_bits, rng),
                 depth, static_cast<int>(i), g);
  }
  for (int k = 0; k < o.clutter; ++k) {
    push_feature(v, {ux(rng), uy(rng)}, level(rng), static_cast<float>(angle(rng)), random_descriptor(rng),
                 u01(rng) < o.depth_fraction ? 1.0 + 3.0 * u01(rng) : -1.0, -1, g);
  }
  // Shuffle the feature order.
  std::vector<std::size_t> order(v.point_of.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  SyntheticView out;
  out.features.descriptors = cv::Mat(0, 32, CV_8UC1);
  for (std::size_t k : order) {
    out.features.keypoints.push_back(v.features.keypoints[k]);
    out.features.points.push_back(v.features.points[k]);
    out.features.depth.push_back(v.features.depth[k]);
    out.features.u_right.push_back(v.features.u_right[k]);
    out.features.descriptors.push_back(v.features.descriptors.row(static_cast<int>(k)));
    out.point_of.push_back(v.point_of[k]);
  }
  assign_to_grid(out.features, g);
  return out;
}

// Adds a keyframe for the view (pose and features) to the map.
inline KeyframeId add_keyframe(Map& map, const SyntheticView& v, const Pose& cam_from_world, bool fixed) {
  Keyframe kf;
  kf.features = v.features;
  kf.cam_from_world = cam_from_world;
  kf.fixed = fixed;
  return map.add_keyframe(std::move(kf));
}

// Makes a landmark (at the true position) for every point the keyframes see, with their
// observations, and returns landmark id per point (kNoId where none).
inline std::vector<LandmarkId> add_landmarks(Map& map, const SyntheticScene& s,
                                             const std::vector<std::pair<KeyframeId, const SyntheticView*>>& views,
                                             const FrameGeometry& g) {
  std::vector<LandmarkId> lm_of(s.points.size(), kNoId);
  for (const auto& [kf, view] : views) {
    for (std::size_t f = 0; f < view->point_of.size(); ++f) {
      const int p = view->point_of[f];
      if (p < 0) continue;
      auto& id = lm_of[static_cast<std::size_t>(p)];
      if (id == kNoId) id = map.add_landmark(s.points[static_cast<std::size_t>(p)], kf);
      map.add_observation(id, kf, static_cast<int>(f));
    }
  }
  for (LandmarkId id : lm_of) {
    if (id != kNoId) map.update_landmark(id, g);
  }
  return lm_of;
}

// Frame for a view, with no matches yet.
inline Frame make_frame(const SyntheticView& v, const Pose& cam_from_world) {
  Frame f;
  f.features = v.features;
  f.cam_from_world = cam_from_world;
  f.reset_matches();
  return f;
}

// world_from_cam of a camera at `center` (world) with small rotations (radians) about x, y, z.
inline Pose camera_at(const Eigen::Vector3d& center, double rx, double ry, double rz) {
  Pose world_from_cam = Pose::Identity();
  world_from_cam.linear() = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  world_from_cam.translation() = center;
  return world_from_cam;
}

}  // namespace orslam::slam::test
