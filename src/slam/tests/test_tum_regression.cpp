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

double run(const std::string& name, const std::string& preset, std::size_t max_frames, std::size_t& lost) {
  const std::filesystem::path dir = std::filesystem::path(ORSLAM_SHARED_DATA) / name;
  const CameraIntrinsics intrinsics = tum_intrinsics_preset(preset);
  const TumSequence seq = open_tum_sequence(dir, intrinsics);
  SlamOptions options;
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
  lost = system.stats().lost;
  return ate_rmse(system.trajectory(), seq.ground_truth);
}

TEST(TumRegression, Fr1XyzHead) {
  std::size_t lost = 0;
  const double ate = run("tum_fr1_xyz_head", "fr1", 1000, lost);
  EXPECT_LT(ate, 0.010);
  EXPECT_EQ(lost, 0u);
}

// The first 100 of the 200 frames keep the test quick on a shared machine; the full
// sequence is measured with `orslam slam` (see the report).
TEST(TumRegression, Fr3TeddyHead) {
  std::size_t lost = 0;
  const double ate = run("tum_fr3_teddy_head", "fr3", 100, lost);
  EXPECT_LT(ate, 0.006);
  EXPECT_EQ(lost, 0u);
}

}  // namespace
}  // namespace orslam::slam
