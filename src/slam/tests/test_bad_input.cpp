// Bad input in the middle of a sequence (black image, missing image, no depth, a jump
// in time): reported per frame, nothing crashes, tracking recovers by relocalization.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>

#include <opencv2/imgproc.hpp>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include "io/images.h"
#include "io/tum_sequence.h"
#include "slam/system.h"

namespace orslam::slam {
namespace {

const CameraIntrinsics kFr1 = tum_intrinsics_preset("fr1");

const TumSequence& fr1_xyz() {
  static const TumSequence seq =
      open_tum_sequence(std::filesystem::path(ORSLAM_SHARED_DATA) / "tum_fr1_xyz_head", kFr1);
  return seq;
}

// Frame i of the sequence as SLAM takes it.
FrameInput frame_input(const TumSequence& seq, std::size_t i) {
  FrameInput in;
  in.index = i;
  in.timestamp = seq.frames[i].timestamp;
  cv::cvtColor(read_color_image(seq.frames[i].rgb), in.gray, cv::COLOR_BGR2GRAY);
  in.depth = read_depth_image(seq.frames[i].depth);
  return in;
}

SlamOptions sequential_options() {
  SlamOptions options;
  options.sequential = true;
  return options;
}

TEST(BadInput, IsReportedAndTrackingRecovers) {
  const TumSequence& seq = fr1_xyz();
  ASSERT_GE(seq.frames.size(), 30u);
  System system(sequential_options(), kFr1);
  for (std::size_t i = 0; i < 30; ++i) {
    FrameInput in = frame_input(seq, i);
    if (i >= 20) in.timestamp += 5.0;  // time jump before frame 20
    if (i == 10) in.gray.setTo(0);  // black image
    if (i == 11) {                  // missing image
      in.gray.release();
      in.problem = "missing rgb file";
    }
    if (i == 12) in.depth.release();  // no depth
    EXPECT_NO_THROW(system.process(in));
  }
  system.finish();
  const auto records = system.records();
  ASSERT_EQ(records.size(), 30u);
  EXPECT_FALSE(records[10].tracked);
  EXPECT_FALSE(records[11].tracked);
  EXPECT_NE(records[11].note.find("missing"), std::string::npos);
  EXPECT_NE(records[12].note.find("no depth"), std::string::npos);
  EXPECT_NE(records[20].note.find("time jump"), std::string::npos);
  // Recovered: the last frames are tracked, and what came before is kept.
  for (std::size_t i = 24; i < 30; ++i) EXPECT_TRUE(records[i].tracked) << i;
  for (std::size_t i = 0; i < 10; ++i) EXPECT_TRUE(records[i].tracked) << i;
  EXPECT_GE(system.stats().relocalizations, 1);
  EXPECT_EQ(system.trajectory().size(), system.stats().tracked);
}

// A frame whose depth file could not be read may still be tracked (on its image
// alone); the file's problem is warned of all the same, not only kept in the record.
TEST(BadInput, AnUnreadableDepthFileIsWarnedOfWhenTheFrameIsTracked) {
  const TumSequence& seq = fr1_xyz();
  std::ostringstream log;
  const auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("capture", std::make_shared<spdlog::sinks::ostream_sink_st>(log)));
  System system(sequential_options(), kFr1);
  for (std::size_t i = 0; i < 12; ++i) {
    FrameInput in = frame_input(seq, i);
    if (i == 8) {
      in.depth.release();
      in.problem = "depth/1.png: corrupt PNG";
    }
    system.process(in);
  }
  system.finish();
  spdlog::set_default_logger(previous);
  EXPECT_TRUE(system.records()[8].tracked);
  EXPECT_NE(log.str().find("frame 8 ("), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("depth/1.png: corrupt PNG"), std::string::npos) << log.str();
}

// The first `frames` frames of fr1 xyz, sequential, with the image and depth of the
// `shifted` frames moved 200 px sideways: that looks like a 20-degree turn within
// 1/30 s, a wrong match set, not motion.
struct ShiftedRun {
  std::vector<FrameRecord> records;
  int relocalizations = 0;
};
ShiftedRun run_with_shifted_frames(std::size_t frames, const std::set<std::size_t>& shifted) {
  const TumSequence& seq = fr1_xyz();
  EXPECT_GE(seq.frames.size(), frames);
  System system(sequential_options(), kFr1);
  for (std::size_t i = 0; i < std::min(frames, seq.frames.size()); ++i) {
    FrameInput in = frame_input(seq, i);
    if (shifted.contains(i)) {
      const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 200, 0, 1, 0);
      cv::warpAffine(in.gray, in.gray, shift, in.gray.size(), cv::INTER_NEAREST);
      cv::warpAffine(in.depth, in.depth, shift, in.depth.size(), cv::INTER_NEAREST);
    }
    system.process(in);
  }
  system.finish();
  return {system.records(), system.stats().relocalizations};
}

// Tracking refuses the shifted frame's pose, says why, and relocalizes on the next good frame.
TEST(BadInput, PoseFarFromTheMotionPredictionIsRejected) {
  constexpr std::size_t kShifted = 15;
  const ShiftedRun run = run_with_shifted_frames(24, {kShifted});
  ASSERT_EQ(run.records.size(), 24u);
  EXPECT_FALSE(run.records[kShifted].tracked);
  EXPECT_NE(run.records[kShifted].note.find("motion prediction"), std::string::npos) << run.records[kShifted].note;
  for (std::size_t i = 0; i < kShifted; ++i) EXPECT_TRUE(run.records[i].tracked) << i;
  for (std::size_t i = kShifted + 2; i < 24; ++i) EXPECT_TRUE(run.records[i].tracked) << i;
  EXPECT_GE(run.relocalizations, 1);
}

// Tracking lost on a shifted frame, and the next frame shifted as well: relocalization
// would put it 20 degrees off, within 1/15 s of the last tracked pose. A camera cannot
// turn that fast, so the frame stays lost; the next good one relocalizes.
TEST(BadInput, RelocalizationFarFromWhereTrackingWasLostIsRejected) {
  const ShiftedRun run = run_with_shifted_frames(24, {15, 16});
  ASSERT_EQ(run.records.size(), 24u);
  EXPECT_FALSE(run.records[15].tracked);
  EXPECT_FALSE(run.records[16].tracked);
  for (std::size_t i = 18; i < 24; ++i) EXPECT_TRUE(run.records[i].tracked) << i;
}

// The frame after a relocalization has no velocity to predict from: its pose must still
// lie near the relocalized one. Frame 17, shifted, would be tracked 20 degrees off.
TEST(BadInput, PoseFarFromARelocalizedFrameIsRejected) {
  const ShiftedRun run = run_with_shifted_frames(24, {15, 17});
  ASSERT_EQ(run.records.size(), 24u);
  EXPECT_FALSE(run.records[15].tracked);
  EXPECT_TRUE(run.records[16].tracked);  // relocalized
  EXPECT_FALSE(run.records[17].tracked);
  EXPECT_NE(run.records[17].note.find("motion prediction"), std::string::npos) << run.records[17].note;
  for (std::size_t i = 19; i < 24; ++i) EXPECT_TRUE(run.records[i].tracked) << i;
}

// fr1 xyz's hand-held camera moves at 0.3-0.45 m/s: under a 0.15 m/s limit tracking
// refuses most of its poses, under a 1.5 m/s limit none.
TEST(BadInput, PoseFasterThanTheSpeedLimitIsRejected) {
  const TumSequence& seq = fr1_xyz();
  const auto run = [&](double max_speed) {
    SlamOptions options = sequential_options();
    options.tracking.max_speed = max_speed;
    System system(options, kFr1);
    for (std::size_t i = 0; i < 24; ++i) system.process(frame_input(seq, i));
    system.finish();
    return system.records();
  };
  const std::vector<FrameRecord> limited = run(0.15);
  ASSERT_EQ(limited.size(), 24u);
  EXPECT_FALSE(limited[1].tracked);
  EXPECT_NE(limited[1].note.find("motion prediction"), std::string::npos) << limited[1].note;
  EXPECT_GT(std::count_if(limited.begin(), limited.end(), [](const FrameRecord& r) { return !r.tracked; }), 12);
  const std::vector<FrameRecord> generous = run(1.5);
  EXPECT_TRUE(std::all_of(generous.begin(), generous.end(), [](const FrameRecord& r) { return r.tracked; }));
}

}  // namespace
}  // namespace orslam::slam
