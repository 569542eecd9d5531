#pragma once
// Two views of a static scene with some independently moving points (epipolar cue tests and
// benchmark): 640x480, fr1-like intrinsics, pixel noise.
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace orslam::dynamic::synthetic {

struct TwoViews {
  std::vector<Eigen::Vector2d> reference, current;
  std::vector<bool> moving;
};

inline Eigen::Vector2d project(const Eigen::Vector3d& p) { return {525.0 * p.x() / p.z() + 319.5, 525.0 * p.y() / p.z() + 239.5}; }

inline TwoViews make_two_views(std::uint32_t seed, int points, int moving, bool move_off_epipolar_plane,
                        double noise_px = 0.3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-2.0, 2.0), y(-1.5, 1.5), z(2.5, 6.0), speed(0.08, 0.2);
  std::normal_distribution<double> noise(0.0, noise_px), unit(0.0, 1.0);
  const Eigen::Isometry3d cur_from_ref =
      Eigen::Translation3d(0.12, 0.03, 0.05) * Eigen::AngleAxisd(0.08, Eigen::Vector3d(0.2, 1.0, 0.1).normalized());
  const Eigen::Vector3d centre_cur_in_ref = cur_from_ref.inverse().translation();
  TwoViews views;
  for (int i = 0; i < points; ++i) {
    const Eigen::Vector3d p_ref{x(rng), y(rng), z(rng)};
    Eigen::Vector3d p_moved = p_ref;
    const bool is_moving = i < moving;
    if (is_moving) {
      Eigen::Vector3d direction = move_off_epipolar_plane ? Eigen::Vector3d(p_ref.cross(centre_cur_in_ref))
                                                          : Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      p_moved += speed(rng) * direction.normalized();
    }
    const Eigen::Vector3d p_cur = cur_from_ref * p_moved;
    views.reference.push_back(project(p_ref) + Eigen::Vector2d(noise(rng), noise(rng)));
    views.current.push_back(project(p_cur) + Eigen::Vector2d(noise(rng), noise(rng)));
    views.moving.push_back(is_moving);
  }
  return views;
}

}  // namespace orslam::dynamic::synthetic
