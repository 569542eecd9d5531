// Regression on the shared TUM frames: ATE (SE(3) alignment, nearest timestamp within
// 0.02 s) of the sequential mode must stay under the bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "geometry/alignment.h"
#include "io/images.h"
#include "io/tum_sequence.h"
#include "slam/system.h"

namespace orslam::slam {
namespace {

double ate_rmse(const Trajectory& estimate, const Trajectory& truth) {
  std::vector<Eigen::Vector3d> a, b;
  for (const auto& e : estimate) {
    const StampedPose* best = nullptr;
    for (const auto& g : truth) {
      if (best == nullptr || std::abs(g.timestamp - e.timestamp) < std::abs(best->timestamp - e.timestamp)) best = &g;
    }
    if (best != nullptr && std::abs(best->timestamp - e.timestamp) < 0.02) {
      a.push_back(e.pose.translation());
      b.push_back(best->pose.translation());
    }
  }
  Eigen::Matrix3Xd A(3, static_cast<Eigen::Index>(a.size())), B(3, static_cast<Eigen::Index>(b.size()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    A.col(static_cast<Eigen::Index>(i)) = a[i];
    B.col(static_cast<Eigen::Index>(i)) = b[i];
  }
  const Sim3 s = align_umeyama(A, B, false);
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (s * a[i] - b[i]).squaredNorm();
  return std::sqrt(sum / static_cast<double>(a.size()));
}

struct SlamRun {
  double ate = 0.0;
  std::size_t lost = 0;
  std::vector<std::uint64_t> keyframe_frames;  // the frames that made a keyframe
};

SlamRun run(const std::string& name, const std::string& preset, std::size_t max_frames, SlamOptions options = {}) {
  const std::filesystem::path dir = std::filesystem::path(ORSLAM_SHARED_DATA) / name;
  const CameraIntrinsics intrinsics = tum_intrinsics_preset(preset);
  const TumSequence seq = open_tum_sequence(dir, intrinsics);
  options.sequential = true;
  System system(options, intrinsics);
  for (std::size_t i = 0; i < std::min(max_frames, seq.frames.size()); ++i) {
    FrameInput in;
    in.index = i;
    in.timestamp = seq.frames[i].timestamp;
    cv::cvtColor(read_color_image(seq.frames[i].rgb), in.gray, cv::COLOR_BGR2GRAY);
    in.depth = read_depth_image(seq.frames[i].depth);
    system.process(in);
  }
  system.finish();
  SlamRun result{.ate = ate_rmse(system.trajectory(), seq.ground_truth), .lost = system.stats().lost, .keyframe_frames = {}};
  for (const FrameRecord& record : system.records()) {
    if (record.new_keyframe) result.keyframe_frames.push_back(record.index);
  }
  return result;
}

TEST(TumRegression, Fr1XyzHead) {
  const SlamRun r = run("tum_fr1_xyz_head", "fr1", 1000);
  EXPECT_LT(r.ate, 0.010);
  EXPECT_EQ(r.lost, 0u);
}

// The first 100 of the 200 frames keep the test quick on a shared machine; the full
// sequence is measured with `orslam slam` (see the report).
TEST(TumRegression, Fr3TeddyHead) {
  const SlamRun r = run("tum_fr3_teddy_head", "fr3", 100);
  EXPECT_LT(r.ate, 0.006);
  EXPECT_EQ(r.lost, 0u);
}

// A sequential run counts local mapping busy for mapping.sequential_busy_frames after a
// keyframe, as a threaded run's mapping thread is: on the hand-held teddy, where most
// frames lose a quarter of the reference's matches, keyframes then come every few frames
// instead of at nearly every frame (as long as tracking stays strong).
TEST(TumRegression, SequentialRunsSeeMappingBusyAfterAKeyframe) {
  SlamOptions always_idle;
  always_idle.mapping.sequential_busy_frames = 0;
  const SlamRun idle = run("tum_fr3_teddy_head", "fr3", 60, always_idle);
  const SlamRun busy = run("tum_fr3_teddy_head", "fr3", 60);
  EXPECT_LT(static_cast<double>(busy.keyframe_frames.size()), 0.7 * static_cast<double>(idle.keyframe_frames.size()));
  const auto busy_frames = static_cast<std::uint64_t>(SlamOptions{}.mapping.sequential_busy_frames);
  std::size_t close_pairs = 0;  // keyframes within the busy frames of the one before (allowed when tracking is weak)
  for (std::size_t k = 1; k < busy.keyframe_frames.size(); ++k) {
    close_pairs += busy.keyframe_frames[k] <= busy.keyframe_frames[k - 1] + busy_frames ? 1 : 0;
  }
  EXPECT_LE(close_pairs, busy.keyframe_frames.size() / 4);
  EXPECT_LT(busy.ate, 0.006);
  EXPECT_EQ(busy.lost, 0u);
}

}  // namespace
}  // namespace orslam::slam
