// ATE / RPE on two 1,000,000-pose trajectories (issue 2: "finish in a few seconds").
// Run: build/bench/bench_eval --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <filesystem>
#include <random>

#include <benchmark/benchmark.h>

#include "eval/ate.h"
#include "eval/rpe.h"
#include "io/trajectory.h"

namespace orslam {
namespace {

constexpr std::size_t kPoses = 1'000'000;

// Ground truth at 100 Hz, estimate at the same rate shifted by 3 ms with noise.
const std::pair<Trajectory, Trajectory>& trajectories() {
  static const auto pair = [] {
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(0.0, 0.01);
    Trajectory gt, est;
    gt.reserve(kPoses);
    est.reserve(kPoses);
    for (std::size_t i = 0; i < kPoses; ++i) {
      const double t = 1.0e9 + static_cast<double>(i) * 0.01;
      const double s = static_cast<double>(i) * 1e-3;
      const Pose p = make_pose(so3_exp(Eigen::Vector3d(0.1 * std::sin(s), 0.2 * s, 0.05)),
                               Eigen::Vector3d(std::sin(s), std::cos(0.3 * s), 0.01 * s));
      gt.push_back({t, p});
      Pose q = p;
      q.translation() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      est.push_back({t + 0.003, q});
    }
    return std::make_pair(gt, est);
  }();
  return pair;
}

void BM_Ate1M(benchmark::State& state) {
  const auto& [gt, est] = trajectories();
  for (auto _ : state) benchmark::DoNotOptimize(compute_ate(gt, est).error.rmse);
}
BENCHMARK(BM_Ate1M)->Unit(benchmark::kMillisecond);

void BM_Rpe1M(benchmark::State& state) {
  const auto& [gt, est] = trajectories();
  for (auto _ : state) benchmark::DoNotOptimize(compute_rpe(gt, est).rot_rmse_deg);
}
BENCHMARK(BM_Rpe1M)->Unit(benchmark::kMillisecond);

void BM_ReadTrajectory1M(benchmark::State& state) {
  const auto path = std::filesystem::temp_directory_path() / "orslam_bench_traj_1m.txt";
  write_trajectory(path, trajectories().first);
  for (auto _ : state) benchmark::DoNotOptimize(read_trajectory(path).size());
  std::filesystem::remove(path);
}
BENCHMARK(BM_ReadTrajectory1M)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace orslam

BENCHMARK_MAIN();
