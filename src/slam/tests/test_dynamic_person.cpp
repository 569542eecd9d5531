// End to end (issue 7): people walk across the BASE camera's view of a small simulated OR
// sequence; SLAM with --dynamic crf+semantic rejects the landmarks on them and keeps its ATE
// bound, with labels on every frame, on every 5th frame only, and on keyframes only (the
// pipeline runs the segmentation network on keyframes), while --dynamic none rejects nothing.
#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include <opencv2/imgproc.hpp>

#include "core/testing/process_scratch.h"
#include "eval/ate.h"
#include "io/images.h"
#include "io/rig.h"
#include "sim/simulate.h"
#include "slam/system.h"

namespace orslam::slam {
namespace {

constexpr int kFrames = 90;
constexpr double kAteBoundM = 0.010;  // issue 7: crf+semantic at most 10 mm with people in view

// 90 frames at 320x240 with eight people (the dynamic preset walks them across the view).
const std::filesystem::path& sequence() {
  static const std::filesystem::path dir = [] {
    sim::SimOptions o;
    o.preset = "dynamic";
    o.people = 8;
    o.frames = kFrames;
    o.width = 320;
    o.height = 240;
    o.seed = 11;
    o.quiet = true;
    o.texture_dir = std::filesystem::path(ORSLAM_SHARED_DATA) / "textures";
    const std::filesystem::path& out = test::process_scratch("dynamic_person");
    sim::simulate(o, out);
    return out;
  }();
  return dir;
}

struct RunResult {
  double ate_m = 0.0;
  int rejected = 0;                  // landmarks, all frames
  int rejected_unlabelled = 0;       // on frames given no labels
  std::map<std::uint64_t, int> rejected_per_frame;
  int labels_asked = 0, keyframes = 0;  // keyframe labels: how often SLAM asked for them
};

constexpr int kKeyframeLabels = -1;

// labels_every: labels on frames i % labels_every == 0 (0 = none); kKeyframeLabels: labels
// only when SLAM asks for them (FrameInput::keyframe_labels).
// max_image_width: tracking.max_image_width (0: the images' own 320 pixels).
// min_inliers: tracking.min_inliers (and after relocalization); 0: the default.
RunResult run_slam(const std::string& mode, int labels_every, int max_image_width = 0, int min_inliers = 0) {
  const RigSequence seq = open_rig_sequence(sequence());
  const RigCameraStream& stream = seq.stream("base");
  SlamOptions options;
  options.sequential = true;
  options.tracking.dynamic_mode = mode;  // other options at their defaults, which suit 320 x 240 too
  options.tracking.max_image_width = max_image_width;
  if (min_inliers > 0) options.tracking.min_inliers = options.tracking.min_inliers_after_relocalization = min_inliers;
  System system(options, stream.camera.intrinsics);
  RunResult out;
  for (std::size_t i = 0; i < stream.frames.size(); ++i) {
    const RgbdFrame& f = stream.frames[i];
    FrameInput in;
    in.index = i;
    in.timestamp = f.timestamp;
    cv::cvtColor(read_color_image(f.rgb), in.gray, cv::COLOR_BGR2GRAY);
    in.depth = read_depth_image(f.depth);
    const bool labelled = labels_every > 0 && i % static_cast<std::size_t>(labels_every) == 0;
    if (labelled) in.labels = read_label_image(f.labels);
    bool asked = false;
    if (labels_every == kKeyframeLabels) {
      in.keyframe_labels = [&] {
        asked = true;
        return read_label_image(f.labels);
      };
    }
    const FrameRecord& r = system.process(in);
    out.labels_asked += asked ? 1 : 0;
    out.keyframes += r.new_keyframe ? 1 : 0;
    EXPECT_TRUE(!asked || r.new_keyframe) << "labels asked for frame " << i << ", which is no keyframe";
    out.rejected += r.dynamic_rejected;
    if (!labelled) out.rejected_unlabelled += r.dynamic_rejected;
    out.rejected_per_frame[i] = r.dynamic_rejected;
  }
  system.finish();
  out.ate_m = compute_ate(stream.ground_truth, system.trajectory()).error.rmse;
  return out;
}

TEST(DynamicPerson, CrfSemanticRejectsThePeopleAndKeepsTheBound) {
  // The premise: people cover a good part of the view in many frames.
  const RigSequence seq = open_rig_sequence(sequence());
  int crowded = 0;
  for (const RgbdFrame& f : seq.stream("base").frames) {
    const cv::Mat labels = read_label_image(f.labels);
    crowded += static_cast<std::size_t>(cv::countNonZero(labels == kHuman)) > labels.total() / 10 ? 1 : 0;
  }
  ASSERT_GT(crowded, kFrames / 3);

  const RunResult none = run_slam("none", 1);
  const RunResult both = run_slam("crf+semantic", 1);
  EXPECT_EQ(none.rejected, 0);
  EXPECT_GT(both.rejected, kFrames);  // more than one landmark a frame on average
  EXPECT_LT(both.ate_m, kAteBoundM);
  EXPECT_LE(both.ate_m, 1.2 * none.ate_m + 0.001);
}

TEST(DynamicPerson, SemanticRuleHoldsBetweenLabelledFrames) {
  const RunResult every = run_slam("semantic", 1);
  const RunResult fifth = run_slam("semantic", 5);
  // Landmarks seen on people stay rejected on the four frames in five without labels...
  EXPECT_GT(fifth.rejected_unlabelled, fifth.rejected / 2);
  // ...so the rule keeps most of its rejections and its accuracy.
  EXPECT_GT(fifth.rejected, every.rejected / 2);
  EXPECT_LT(fifth.ate_m, kAteBoundM);
  EXPECT_LE(fifth.ate_m, 1.5 * every.ate_m + 0.001);
}

// When too few static matches would remain the tracker keeps only the semantic verdicts;
// on a frame without labels those are the landmarks remembered on people (it kept none).
TEST(DynamicPerson, FallbackKeepsRememberedPeopleOutOnUnlabelledFrames) {
  const RunResult fallback = run_slam("crf+semantic", 5, 0, 120);  // 240 static matches needed: often short
  EXPECT_GT(fallback.rejected_unlabelled, fallback.rejected / 4) << fallback.rejected;  // 65 of 433 before
}

TEST(DynamicPerson, KeyframeLabelsKeepPeopleOutOfTheMap) {
  const RunResult every = run_slam("crf+semantic", 1);
  const RunResult keyframes = run_slam("crf+semantic", kKeyframeLabels);
  // The labels are computed for the keyframes alone (asked on no other frame, above).
  EXPECT_EQ(keyframes.labels_asked, keyframes.keyframes);
  EXPECT_GT(keyframes.rejected, 0);
  EXPECT_LT(keyframes.ate_m, kAteBoundM);
  EXPECT_LE(keyframes.ate_m, 1.5 * every.ate_m + 0.001);
  std::printf("labels on every frame: %d rejected, ATE %.2f mm; on %d keyframes: %d rejected, ATE %.2f mm\n",
              every.rejected, every.ate_m * 1e3, keyframes.keyframes, keyframes.rejected, keyframes.ate_m * 1e3);
}

// The first keyframe has no frame before it to classify its features against; where its
// frame comes with labels, the semantic rule still keeps the people out of its landmarks.
// Its camera frame is the world: a landmark of it on a person projects onto the person's
// pixels at the depth measured there.
TEST(DynamicPerson, FirstKeyframeMakesNoLandmarksOnPeople) {
  const RigSequence seq = open_rig_sequence(sequence());
  const RigCameraStream& stream = seq.stream("base");
  const RgbdFrame& f = stream.frames.front();
  const cv::Mat labels = read_label_image(f.labels);
  ASSERT_GT(static_cast<std::size_t>(cv::countNonZero(labels == kHuman)), labels.total() / 20);  // the premise
  const cv::Mat depth = read_depth_image(f.depth);
  const auto& camera = stream.camera.intrinsics.camera;
  const auto on_people = [&](const std::string& mode) {
    SlamOptions options;
    options.sequential = true;
    options.tracking.dynamic_mode = mode;
    System system(options, stream.camera.intrinsics);
    FrameInput in;
    in.timestamp = f.timestamp;
    cv::cvtColor(read_color_image(f.rgb), in.gray, cv::COLOR_BGR2GRAY);
    in.depth = depth;
    in.labels = labels;
    EXPECT_TRUE(system.process(in).new_keyframe);
    system.finish();
    int count = 0;
    for (const Eigen::Vector3f& p : system.landmark_cloud().points) {
      const int u = static_cast<int>(std::lround(camera.fx * p.x() / p.z() + camera.cx));
      const int v = static_cast<int>(std::lround(camera.fy * p.y() / p.z() + camera.cy));
      if (u < 0 || v < 0 || u >= labels.cols || v >= labels.rows || labels.at<std::uint8_t>(v, u) != kHuman) continue;
      const double measured = depth.at<std::uint16_t>(v, u) / stream.camera.intrinsics.depth_scale;
      count += std::abs(measured - p.z()) < 0.05 ? 1 : 0;
    }
    return count;
  };
  EXPECT_GT(on_people("none"), 20);
  EXPECT_EQ(on_people("crf+semantic"), 0);
  EXPECT_EQ(on_people("semantic"), 0);
}

// Tracking on images scaled down (here by 3/4, labels with them): poses stay metric and
// the people stay out of the map.
TEST(DynamicPerson, DownscaledTrackingKeepsTheBound) {
  const RunResult full = run_slam("crf+semantic", kKeyframeLabels);
  const RunResult scaled = run_slam("crf+semantic", kKeyframeLabels, 240);
  EXPECT_GT(scaled.rejected, 0);
  EXPECT_LT(scaled.ate_m, kAteBoundM);
  std::printf("tracking at 320 px: ATE %.2f mm; at 240 px: ATE %.2f mm\n", full.ate_m * 1e3, scaled.ate_m * 1e3);
}

}  // namespace
}  // namespace orslam::slam
