#pragma once
// Shared inputs of the reconstruction benchmarks (ours and the Open3D/PCL
// baselines): a noisy table-like cloud with outliers, and 640x480 depth + mask
// keyframes of a table seen from a short camera arc.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "recon/point_cloud.h"
#include "geometry/testing/vga_camera.h"

namespace orslam::bench {

// ~n points on the top and two sides of a 1.8 x 0.6 x 0.9 m table with 2 mm noise,
// plus 1% uniform outliers around it.
inline recon::Points table_cloud(std::size_t n, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.002f);
  recon::Points points;
  points.reserve(n);
  const std::size_t outliers = n / 100;
  for (std::size_t i = 0; i + outliers < n; ++i) {
    const float face = u(rng);
    Eigen::Vector3f p;
    if (face < 0.6f) p = {-0.9f + 1.8f * u(rng), -0.3f + 0.6f * u(rng), 0.9f};
    else if (face < 0.85f) p = {-0.9f + 1.8f * u(rng), -0.3f, 0.9f * u(rng)};
    else p = {0.9f, -0.3f + 0.6f * u(rng), 0.9f * u(rng)};
    points.push_back(p + Eigen::Vector3f(noise(rng), noise(rng), noise(rng)));
  }
  for (std::size_t i = 0; i < outliers; ++i) points.emplace_back(-1.2f + 2.4f * u(rng), -0.6f + 1.2f * u(rng), 1.2f * u(rng));
  return points;
}

using orslam::test::vga_camera;

struct Keyframe {
  cv::Mat depth;  // CV_16UC1 mm
  cv::Mat mask;   // CV_8UC1 255 = table
  Pose world_from_cam;
  double mask_fraction = 0.0;
};

// The simulator's 1280 x 720 camera (a RealSense-like 834 px focal length).
inline PinholeCamera hd_camera() { return orslam::test::centred_camera(1280, 720, 834.0); }

// Keyframes of the 1.8 x 0.6 x 0.9 m table (a box on the floor, z up) from an arc of
// camera positions 2 m from its centre, 1.9 m up, angle_step radians apart, with 2 mm
// depth noise.
inline std::vector<Keyframe> table_keyframes(int count, double angle_step = 0.08, unsigned seed = 2,
                                             const PinholeCamera& camera = vga_camera()) {
  const Eigen::Vector3d low(-0.9, -0.3, 0.0), high(0.9, 0.3, 0.9);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::vector<Keyframe> frames;
  for (int f = 0; f < count; ++f) {
    const double angle = -0.9 + angle_step * f;
    const Eigen::Vector3d eye(2.0 * std::cos(angle), 2.0 * std::sin(angle), 1.9);
    const Eigen::Vector3d z = (Eigen::Vector3d(0.0, 0.0, 0.6) - eye).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Matrix3d rotation;
    rotation << x, z.cross(x), z;
    Keyframe kf;
    kf.world_from_cam = make_pose(rotation, eye);
    kf.depth = cv::Mat::zeros(camera.height, camera.width, CV_16UC1);
    kf.mask = cv::Mat::zeros(camera.height, camera.width, CV_8UC1);
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        const Eigen::Vector3d d = rotation * camera.back_project(Eigen::Vector2d(u, v), 1.0);
        double near = 0.0, far = 1e9;
        for (int a = 0; a < 3; ++a) {
          double s0 = (low[a] - eye[a]) / d[a], s1 = (high[a] - eye[a]) / d[a];
          if (s0 > s1) std::swap(s0, s1);
          near = std::max(near, s0), far = std::min(far, s1);
        }
        if (near > far) continue;
        kf.depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround((near + noise(rng)) * 1000.0));
        kf.mask.at<std::uint8_t>(v, u) = 255;
      }
    }
    kf.mask_fraction = cv::countNonZero(kf.mask) / static_cast<double>(kf.mask.total());
    frames.push_back(kf);
  }
  return frames;
}

// Times update(keyframe, world_from_cam) per keyframe, with a 5 mm SLAM pose error, and
// reports the medians of wall time and of CPU time of all threads (the latter does not
// depend on the machine's load) as median_ms and median_cpu_ms. warm_up_passes: untimed
// passes over the frames first. restart: reset() before every pass (each keyframe sees
// new surface); otherwise one map that keeps revisiting them.
template <typename Update, typename Reset>
void time_keyframe_updates(benchmark::State& state, const std::vector<Keyframe>& frames, int warm_up_passes,
                           bool restart, Update update, Reset reset) {
  const Pose slam_error = make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.003, -0.003, 0.002));
  for (std::size_t f = 0; f < static_cast<std::size_t>(warm_up_passes) * frames.size(); ++f) {
    update(frames[f % frames.size()], slam_error * frames[f % frames.size()].world_from_cam);
  }
  std::vector<double> ms, cpu_ms;
  std::size_t i = 0;
  for (auto _ : state) {
    if (restart && i % frames.size() == 0) {
      state.PauseTiming();
      reset();
      state.ResumeTiming();
    }
    const Keyframe& kf = frames[i++ % frames.size()];
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    update(kf, slam_error * kf.world_from_cam);
    cpu_ms.push_back(1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::nth_element(cpu_ms.begin(), cpu_ms.begin() + static_cast<std::ptrdiff_t>(cpu_ms.size() / 2), cpu_ms.end());
  state.counters["median_cpu_ms"] = cpu_ms[cpu_ms.size() / 2];
  std::nth_element(ms.begin(), ms.begin() + static_cast<std::ptrdiff_t>(ms.size() / 2), ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
}

// A 2 cm + 3 degree offset for the ICP benchmarks.
inline Pose icp_offset() {
  return make_pose(so3_exp(Eigen::Vector3d(0.3, -0.5, 0.8).normalized() * (3.0 * M_PI / 180.0)),
                   Eigen::Vector3d(0.012, -0.01, 0.013));
}

}  // namespace orslam::bench
