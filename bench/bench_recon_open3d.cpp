// Open3D baselines of bench_recon: the same steps with Open3D 0.16 (libopen3d-dev).
// The per-keyframe update follows the paper's order: back-project -> world ->
// point-to-plane ICP (10 iterations) onto the map -> merge -> statistical outlier
// removal (k = 100, 3 sigma) -> voxel grid (10 mm).
#include <cstring>

#include <benchmark/benchmark.h>
#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/Image.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>

#include "recon_scene.h"

namespace orslam::bench {
namespace {

namespace o3d = open3d;
namespace reg = open3d::pipelines::registration;

o3d::geometry::PointCloud to_open3d(const recon::Points& points) {
  o3d::geometry::PointCloud cloud;
  cloud.points_.reserve(points.size());
  for (const auto& p : points) cloud.points_.push_back(p.cast<double>());
  return cloud;
}

void BM_Open3D_VoxelGrid(benchmark::State& state) {
  const o3d::geometry::PointCloud cloud = to_open3d(table_cloud(static_cast<std::size_t>(state.range(0))));
  std::size_t out = 0;
  for (auto _ : state) out = cloud.VoxelDownSample(0.01)->points_.size();
  state.counters["points_out"] = static_cast<double>(out);
}
BENCHMARK(BM_Open3D_VoxelGrid)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_Open3D_OutlierRemoval(benchmark::State& state) {
  const o3d::geometry::PointCloud cloud = to_open3d(table_cloud(static_cast<std::size_t>(state.range(0))));
  std::size_t inliers = 0;
  for (auto _ : state) inliers = std::get<1>(cloud.RemoveStatisticalOutliers(100, 3.0)).size();
  state.counters["inliers"] = static_cast<double>(inliers);
}
BENCHMARK(BM_Open3D_OutlierRemoval)->Arg(100000)->Arg(20000)->Unit(benchmark::kMillisecond);

void BM_Open3D_Icp(benchmark::State& state) {
  o3d::geometry::PointCloud target = *to_open3d(table_cloud(100000)).VoxelDownSample(0.01);
  target.EstimateNormals(o3d::geometry::KDTreeSearchParamKNN(20));
  o3d::geometry::PointCloud source = target;
  source.normals_.clear();
  source.Transform(icp_offset().inverse().matrix());
  double error = 0.0;
  for (auto _ : state) {
    const reg::RegistrationResult r = reg::RegistrationICP(source, target, 0.05, Eigen::Matrix4d::Identity(),
                                                           reg::TransformationEstimationPointToPlane(),
                                                           reg::ICPConvergenceCriteria(1e-6, 1e-6, 10));
    error = (Pose(r.transformation_).inverse() * icp_offset()).translation().norm();
  }
  state.counters["points"] = static_cast<double>(source.points_.size());
  state.counters["error_mm"] = error * 1000.0;
}
BENCHMARK(BM_Open3D_Icp)->Unit(benchmark::kMillisecond);

std::shared_ptr<o3d::geometry::PointCloud> integrate(std::shared_ptr<o3d::geometry::PointCloud> map, const Keyframe& kf,
                                                     const Pose& world_from_cam) {
  const PinholeCamera camera = vga_camera();
  o3d::geometry::Image depth;
  depth.Prepare(camera.width, camera.height, 1, 2);
  cv::Mat masked = cv::Mat::zeros(kf.depth.size(), CV_16UC1);
  kf.depth.copyTo(masked, kf.mask);
  std::memcpy(depth.data_.data(), masked.data, depth.data_.size());
  const o3d::camera::PinholeCameraIntrinsic intrinsic(camera.width, camera.height, camera.fx, camera.fy, camera.cx, camera.cy);
  auto frame = o3d::geometry::PointCloud::CreateFromDepthImage(depth, intrinsic, world_from_cam.inverse().matrix(), 1000.0,
                                                               8.0, 2);
  if (!map->IsEmpty()) {
    map->EstimateNormals(o3d::geometry::KDTreeSearchParamKNN(20));
    const reg::RegistrationResult r = reg::RegistrationICP(*frame, *map, 0.05, Eigen::Matrix4d::Identity(),
                                                           reg::TransformationEstimationPointToPlane(),
                                                           reg::ICPConvergenceCriteria(1e-6, 1e-6, 10));
    frame->Transform(r.transformation_);
  }
  *map += *frame;
  map = std::get<0>(map->RemoveStatisticalOutliers(100, 3.0));
  return map->VoxelDownSample(0.01);
}

// time_keyframe_updates with Open3D doing Algorithm 1's steps.
void time_open3d_updates(benchmark::State& state, const std::vector<Keyframe>& frames, int warm_up_passes,
                         bool restart) {
  auto map = std::make_shared<o3d::geometry::PointCloud>();
  time_keyframe_updates(
      state, frames, warm_up_passes, restart,
      [&](const Keyframe& kf, const Pose& world_from_cam) { map = integrate(map, kf, world_from_cam); },
      [&] { map = std::make_shared<o3d::geometry::PointCloud>(); });
  state.counters["map_points"] = static_cast<double>(map->points_.size());
}

void BM_Open3D_KeyframeUpdate(benchmark::State& state) { time_open3d_updates(state, table_keyframes(8), 1, false); }
BENCHMARK(BM_Open3D_KeyframeUpdate)->Unit(benchmark::kMillisecond);

void BM_Open3D_KeyframeUpdateNewSurface(benchmark::State& state) {
  time_open3d_updates(state, table_keyframes(8, 0.35), 0, true);
}
BENCHMARK(BM_Open3D_KeyframeUpdateNewSurface)->Unit(benchmark::kMillisecond)->Iterations(8);

}  // namespace
}  // namespace orslam::bench
