// Reconstruction kernels and the per-keyframe semantic-map update (Algorithm 1).
// Baselines doing the same steps with Open3D / PCL live in bench_recon_open3d.cpp
// and bench_recon_pcl.cpp (compiled in when the packages are found).

#include <algorithm>
#include <string_view>

#include <benchmark/benchmark.h>

#include "core/heap_reserve.h"

#include "recon/icp.h"
#include "recon/normals.h"
#include "recon/outlier_removal.h"
#include "recon/reprojection.h"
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
    // Building the target index (the grid) is part of the cost.
    const recon::IcpResult r = recon::icp_point_to_plane(source, target, normals, Pose::Identity(),
                                                         {.max_iterations = 10, .max_correspondence_distance = 0.05});
    error = (r.target_from_source.inverse() * icp_offset()).translation().norm();
  }
  state.counters["points"] = static_cast<double>(source.size());
  state.counters["error_mm"] = error * 1000.0;
}
BENCHMARK(BM_Orslam_Icp)->Unit(benchmark::kMillisecond);

// Reprojection of a 10 mm table cloud (46.6k points) into a keyframe with its depth
// (occlusion test, hole filling, closing): twice per evaluated frame in `orslam run`
// (the camera's cloud and the fused one). Argument: image height, 480 (640x480, the
// Kinect-like camera) or 720 (1280x720, the simulator's default).
void BM_Orslam_Reproject(benchmark::State& state) {
  const recon::Points cloud = recon::voxel_downsample(table_cloud(100000), {.voxel_size = 0.01});
  const PinholeCamera camera = state.range(0) == 720 ? hd_camera() : vga_camera();
  const Keyframe kf = table_keyframes(8, 0.08, 2, camera).at(4);
  const Pose cam_from_world = kf.world_from_cam.inverse();
  std::size_t covered = 0;
  for (auto _ : state) {
    const cv::Mat mask = recon::reproject_mask(cloud, camera, cam_from_world, {}, kf.depth, 1000.0);
    covered = static_cast<std::size_t>(cv::countNonZero(mask));
    benchmark::DoNotOptimize(mask.data);
  }
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["mask_fraction"] = static_cast<double>(covered) / static_cast<double>(kf.mask.total());
}
BENCHMARK(BM_Orslam_Reproject)->Arg(480)->Arg(720)->Unit(benchmark::kMillisecond);

// time_keyframe_updates with the semantic map; also reports the last update's steps.
void time_orslam_updates(benchmark::State& state, const std::vector<Keyframe>& frames, int warm_up_passes,
                         bool restart) {
  recon::SemanticMap map(vga_camera(), 1000.0);
  recon::KeyframeUpdate stages;
  time_keyframe_updates(
      state, frames, warm_up_passes, restart,
      [&](const Keyframe& kf, const Pose& world_from_cam) { stages = map.integrate(kf.depth, kf.mask, world_from_cam); },
      [&] { map.clear(); });
  state.counters["last_backproject_ms"] = stages.back_project_ms;
  state.counters["last_icp_ms"] = stages.icp_ms;
  state.counters["last_merge_ms"] = stages.merge_ms;
  state.counters["last_sor_ms"] = stages.outlier_ms;
  state.counters["last_sor_recomputed"] = static_cast<double>(stages.outlier_recomputed);
  state.counters["frame_voxels"] = static_cast<double>(stages.frame_voxels);
  state.counters["map_points"] = static_cast<double>(map.size());
  state.counters["mask_fraction"] = frames.front().mask_fraction;
}

// Per-keyframe update at 640x480 in steady state: the map already holds the table
// from three passes over 8 nearby keyframes (4.6 degrees apart), each new keyframe
// comes with a 5 mm SLAM pose error.
void BM_Orslam_KeyframeUpdate(benchmark::State& state) {
  time_orslam_updates(state, table_keyframes(8), 3, false);
}
BENCHMARK(BM_Orslam_KeyframeUpdate)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same from an empty map, keyframes 20 degrees apart around the table: most of
// each keyframe's surface is new, as for the keyframes of a first pass (the demo's).
void BM_Orslam_KeyframeUpdateNewSurface(benchmark::State& state) {
  time_orslam_updates(state, table_keyframes(8, 0.35), 0, true);
}
BENCHMARK(BM_Orslam_KeyframeUpdateNewSurface)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace orslam::bench

// Every kernel, orslam's and the baselines', runs with freed heap memory kept resident, as
// in a threaded `orslam run` (core/heap_reserve.h); otherwise a call that allocates its
// output afresh is timed mostly on page faults, ~8 us each on these VMs (voxel_downsample
// of 100k points: 13 ms with them, 2.5 ms without). --fresh_heap keeps glibc's default.
int main(int argc, char** argv) {
  const auto fresh_heap = std::find(argv + 1, argv + argc, std::string_view("--fresh_heap"));
  if (fresh_heap != argv + argc) {
    std::rotate(fresh_heap, fresh_heap + 1, argv + argc);
    --argc;
  } else {
    orslam::keep_freed_heap_memory();
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
