// Hand-eye accuracy on OpenCV's own noise model (10 poses; target rotation sigma 0.002 rad,
// translation 5 mm; robot rotation 0.001 rad, translation 1 mm), then solver timings.
// Errors are those of cam2gripper (hand_from_cam), as OpenCV's test measures them.
#include <cstdio>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "calib/handeye.h"
#include "calib/refine.h"
#include "calib/synthetic.h"

namespace {

using namespace orslam;
using namespace orslam::calib;

constexpr int kPoses = 10;
constexpr int kTrials = 200;

void print_accuracy_table() {
  const PoseNoise noise;
  std::mt19937 rng(2024);
  const std::vector<HandEyeMethod> methods = all_hand_eye_methods();
  std::vector<double> rot(methods.size() + 1, 0.0), trans(methods.size() + 1, 0.0);
  std::vector<double> rot_max(methods.size() + 1, 0.0), trans_max(methods.size() + 1, 0.0);
  for (int trial = 0; trial < kTrials; ++trial) {
    const SyntheticHandEye s = simulate_hand_eye(rng, kPoses, &noise);
    const Pose truth = s.cam_from_hand.inverse();
    for (std::size_t m = 0; m <= methods.size(); ++m) {
      const Pose x = m < methods.size()
                         ? solve_hand_eye(s.data, methods[m])
                         : refine_pose_pairs(s.data, solve_hand_eye(s.data, HandEyeMethod::andreff), noise).cam_from_hand;
      const PoseResidual e = pose_error(x.inverse(), truth);
      rot[m] += e.rotation_deg / kTrials;
      trans[m] += e.translation_mm / kTrials;
      rot_max[m] = std::max(rot_max[m], e.rotation_deg);
      trans_max[m] = std::max(trans_max[m], e.translation_mm);
    }
  }
  std::printf("OpenCV hand-eye noise model, %d poses, %d trials\n", kPoses, kTrials);
  std::printf("%-22s %12s %12s %12s %12s\n", "method", "mean rot deg", "mean t mm", "max rot deg", "max t mm");
  for (std::size_t m = 0; m <= methods.size(); ++m) {
    const std::string name = m < methods.size() ? (methods[m] == HandEyeMethod::andreff ? "andreff (ours)" : "opencv " + method_name(methods[m]))
                                                : "andreff + refine (ours)";
    std::printf("%-22s %12.4f %12.3f %12.4f %12.3f\n", name.c_str(), rot[m], trans[m], rot_max[m], trans_max[m]);
  }
  std::fflush(stdout);
}

void BM_Solve(benchmark::State& state) {
  std::mt19937 rng(1);
  const PoseNoise noise;
  const SyntheticHandEye s = simulate_hand_eye(rng, kPoses, &noise);
  const auto method = static_cast<HandEyeMethod>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(solve_hand_eye(s.data, method));
  state.SetLabel(method_name(method));
}
BENCHMARK(BM_Solve)->DenseRange(0, 5);

void BM_RefinePosePairs(benchmark::State& state) {
  std::mt19937 rng(1);
  const PoseNoise noise;
  const SyntheticHandEye s = simulate_hand_eye(rng, kPoses, &noise);
  const Pose x0 = solve_hand_eye(s.data, HandEyeMethod::andreff);
  for (auto _ : state) benchmark::DoNotOptimize(refine_pose_pairs(s.data, x0, noise));
}
BENCHMARK(BM_RefinePosePairs);

}  // namespace

int main(int argc, char** argv) {
  print_accuracy_table();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
