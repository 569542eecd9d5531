// PCL baselines of bench_recon (PCL 1.13, libpcl-dev): voxel grid, statistical
// outlier removal (whose inlier set must equal ours: same semantics) and
// point-to-plane ICP with the same parameters.
#include <benchmark/benchmark.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include "recon/outlier_removal.h"
#include "recon/voxel_grid.h"
#include "recon_scene.h"

namespace orslam::bench {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const recon::Points& points) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return cloud;
}

void BM_PCL_VoxelGrid(benchmark::State& state) {
  const auto cloud = to_pcl(table_cloud(static_cast<std::size_t>(state.range(0))));
  std::size_t out = 0;
  for (auto _ : state) {
    pcl::PointCloud<pcl::PointXYZ> result;
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    grid.setLeafSize(0.01f, 0.01f, 0.01f);
    grid.filter(result);
    out = result.size();
  }
  state.counters["points_out"] = static_cast<double>(out);
}
BENCHMARK(BM_PCL_VoxelGrid)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_PCL_OutlierRemoval(benchmark::State& state) {
  const recon::Points points = table_cloud(static_cast<std::size_t>(state.range(0)));
  const auto cloud = to_pcl(points);
  pcl::Indices kept;
  for (auto _ : state) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(cloud);
    sor.setMeanK(100);
    sor.setStddevMulThresh(3.0);
    sor.filter(kept);
  }
  // Same semantics as ours: the inlier sets must be identical.
  const recon::OutlierRemovalResult ours = recon::statistical_outliers(points, {.k = 100, .std_ratio = 3.0});
  std::size_t same = kept.size() == ours.num_inliers;
  for (const auto index : kept) same = same && ours.inlier[static_cast<std::size_t>(index)];
  state.counters["inliers"] = static_cast<double>(kept.size());
  state.counters["same_inliers_as_orslam"] = static_cast<double>(same);
}
BENCHMARK(BM_PCL_OutlierRemoval)->Arg(100000)->Arg(20000)->Unit(benchmark::kMillisecond);

void BM_PCL_Icp(benchmark::State& state) {
  const recon::Points target_points = recon::voxel_downsample(table_cloud(100000), {.voxel_size = 0.01});
  const recon::Points source_points = recon::transform_points(icp_offset().inverse(), target_points);
  const auto with_normals = [](const recon::Points& points) {
    const auto xyz = to_pcl(points);
    pcl::PointCloud<pcl::Normal> normals;
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimation;
    estimation.setInputCloud(xyz);
    estimation.setKSearch(20);
    estimation.compute(normals);
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointNormal>>();
    pcl::concatenateFields(*xyz, normals, *cloud);
    return cloud;
  };
  const auto target = with_normals(target_points);
  const auto source = with_normals(source_points);  // PCL's point-to-plane ICP wants normals on both
  double error = 0.0;
  for (auto _ : state) {
    pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
    icp.setInputSource(source);
    icp.setInputTarget(target);
    icp.setMaxCorrespondenceDistance(0.05);
    icp.setMaximumIterations(10);
    pcl::PointCloud<pcl::PointNormal> aligned;
    icp.align(aligned);
    error = (Pose(icp.getFinalTransformation().cast<double>()).inverse() * icp_offset()).translation().norm();
  }
  state.counters["points"] = static_cast<double>(source->size());
  state.counters["error_mm"] = error * 1000.0;
}
BENCHMARK(BM_PCL_Icp)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace orslam::bench
