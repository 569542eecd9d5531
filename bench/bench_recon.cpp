// Reconstruction kernels and the per-keyframe semantic-map update (Algorithm 1).
// Baselines doing the same steps with Open3D / PCL live in bench_recon_open3d.cpp
// and bench_recon_pcl.cpp (compiled in when the packages are found).
#include <algorithm>
#include <chrono>
#include <ctime>

#include <benchmark/benchmark.h>

#include "recon/icp.h"
#include "recon/normals.h"
#include "recon/outlier_removal.h"
#include "recon/semantic_map.h"
#include "recon/voxel_grid.h"
#include "recon_scene.h"

namespace orslam::bench {
namespace {

void BM_Orslam_VoxelGrid(benchmark::State& state) {
  const recon::Points points = table_cloud(static_cast<std::size_t>(state.range(0)));
  std::size_t out = 0;
  for (auto _ : state) {
    const recon::Points v = recon::voxel_downsample(points, {.voxel_size = 0.01});
    out = v.size();
    benchmark::DoNotOptimize(v.data());
  }
  state.counters["points_out"] = static_cast<double>(out);
}
BENCHMARK(BM_Orslam_VoxelGrid)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_Orslam_OutlierRemoval(benchmark::State& state) {
  const recon::Points points = table_cloud(static_cast<std::size_t>(state.range(0)));
  std::size_t inliers = 0;
  for (auto _ : state) {
    const recon::OutlierRemovalResult r = recon::statistical_outliers(points, {.k = 100, .std_ratio = 3.0});
    inliers = r.num_inliers;
    benchmark::DoNotOptimize(r.inlier.data());
  }
  state.counters["inliers"] = static_cast<double>(inliers);
}
BENCHMARK(BM_Orslam_OutlierRemoval)->Arg(100000)->Arg(20000)->Unit(benchmark::kMillisecond);

void BM_Orslam_Icp(benchmark::State& state) {
  const recon::Points target = recon::voxel_downsample(table_cloud(100000), {.voxel_size = 0.01});
  const recon::Normals normals = recon::estimate_normals(target, {.k = 20, .viewpoint = std::nullopt});
  const recon::Points source = recon::transform_points(icp_offset().inverse(), target);
  double error = 0.0;
  for (auto _ : state) {
    const recon::KdTree tree(target);  // building the target index is part of the cost
    const recon::IcpResult r = recon::icp_point_to_plane(source, target, normals, tree, Pose::Identity(),
                                                         {.max_iterations = 10, .max_correspondence_distance = 0.05});
    error = (r.target_from_source.inverse() * icp_offset()).translation().norm();
  }
  state.counters["points"] = static_cast<double>(source.size());
  state.counters["error_mm"] = error * 1000.0;
}
BENCHMARK(BM_Orslam_Icp)->Unit(benchmark::kMillisecond);

// Times map.integrate per keyframe (wall and CPU of all threads: the latter does not
// depend on the machine's load) and reports the medians and the last update's steps.
// warm_up_passes: untimed passes over the frames first. restart: a new map at every
// pass over the frames (each keyframe sees new surface); otherwise one map that keeps
// revisiting them.
void time_keyframe_updates(benchmark::State& state, const std::vector<Keyframe>& frames, int warm_up_passes,
                           bool restart) {
  recon::SemanticMap map(vga_camera(), 1000.0);
  const Pose slam_error = make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.003, -0.003, 0.002));
  for (std::size_t f = 0; f < static_cast<std::size_t>(warm_up_passes) * frames.size(); ++f) {
    const Keyframe& kf = frames[f % frames.size()];
    map.integrate(kf.depth, kf.mask, slam_error * kf.world_from_cam);
  }
  std::vector<double> ms, cpu_ms;
  std::size_t i = 0;
  recon::KeyframeUpdate stages;
  for (auto _ : state) {
    if (restart && i % frames.size() == 0) {
      state.PauseTiming();
      map.clear();
      state.ResumeTiming();
    }
    const Keyframe& kf = frames[i++ % frames.size()];
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    stages = map.integrate(kf.depth, kf.mask, slam_error * kf.world_from_cam);
    cpu_ms.push_back(1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::nth_element(cpu_ms.begin(), cpu_ms.begin() + static_cast<std::ptrdiff_t>(cpu_ms.size() / 2), cpu_ms.end());
  state.counters["median_cpu_ms"] = cpu_ms[cpu_ms.size() / 2];
  state.counters["last_backproject_ms"] = stages.back_project_ms;
  state.counters["last_icp_ms"] = stages.icp_ms;
  state.counters["last_merge_ms"] = stages.merge_ms;
  state.counters["last_sor_ms"] = stages.outlier_ms;
  state.counters["last_sor_recomputed"] = static_cast<double>(stages.outlier_recomputed);
  state.counters["frame_voxels"] = static_cast<double>(stages.frame_voxels);
  std::nth_element(ms.begin(), ms.begin() + static_cast<std::ptrdiff_t>(ms.size() / 2), ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["map_points"] = static_cast<double>(map.size());
  state.counters["mask_fraction"] = frames.front().mask_fraction;
}

// Per-keyframe update at 640x480 in steady state: the map already holds the table
// from three passes over 8 nearby keyframes (4.6 degrees apart), each new keyframe
// comes with a 5 mm SLAM pose error.
void BM_Orslam_KeyframeUpdate(benchmark::State& state) {
  time_keyframe_updates(state, table_keyframes(8), 3, false);
}
BENCHMARK(BM_Orslam_KeyframeUpdate)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same from an empty map, keyframes 20 degrees apart around the table: most of
// each keyframe's surface is new, as for the keyframes of a first pass (the demo's).
void BM_Orslam_KeyframeUpdateNewSurface(benchmark::State& state) {
  time_keyframe_updates(state, table_keyframes(8, 0.35), 0, true);
}
BENCHMARK(BM_Orslam_KeyframeUpdateNewSurface)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace orslam::bench

BENCHMARK_MAIN();
