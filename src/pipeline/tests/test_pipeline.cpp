// End-to-end: a short simulated dynamic two-camera sequence through `orslam run`'s
// pipeline (sequential, ground-truth segmenter so that no model file is needed),
// with bounds on ATE, DICE and the fused cloud's accuracy.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include "core/error.h"
#include "core/testing/process_scratch.h"
#include "core/testing/run_orslam.h"
#include "core/text_parse.h"
#include "eval/dice.h"
#include "io/images.h"
#include "io/ply.h"
#include "io/rig.h"
#include "io/trajectory.h"
#include "io/yaml_util.h"
#include "pipeline/camera_stage.h"
#include "pipeline/pipeline.h"
#include "pipeline/pipeline_options.h"
#include "pipeline/run_log.h"
#include "pipeline/run_summary.h"
#include "segmentation/label_segmenters.h"
#include "sim/simulate.h"

namespace orslam::pipeline {
namespace {

// Each test process simulates the sequence below into a folder of its own.
const std::filesystem::path& scratch() { return test::process_scratch("pipeline"); }

// A quiet 640x480 dynamic sequence of `frames` frames.
sim::SimOptions dynamic_options(int frames, std::uint64_t seed) {
  sim::SimOptions o;
  o.preset = "dynamic";
  o.frames = frames;
  o.seed = seed;
  o.width = 640;
  o.height = 480;
  o.quiet = true;
  o.texture_dir = std::filesystem::path(ORSLAM_SHARED_DATA) / "textures";
  return o;
}

// One simulated sequence shared by the tests of this file.
const std::filesystem::path& sequence() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = scratch() / "dynamic_seq";
    sim::simulate(dynamic_options(60, 11), d);
    return d;
  }();
  return dir;
}

// A quiet sequential run of sequence() with the ground-truth segmenter into scratch()/out.
RunRequest sequential_request(const char* out) {
  RunRequest request;
  request.rig = sequence();
  request.out = scratch() / out;
  request.options.sequential = true;
  request.options.segmenter.kind = SegmenterKind::ground_truth;
  request.quiet = true;
  return request;
}

TEST(Pipeline, EndToEndOnSimulatedDynamicSequence) {
  const RunRequest request = sequential_request("run");
  const nlohmann::json m = run_pipeline(request);

  for (const char* cam : {"base", "op"}) {
    SCOPED_TRACE(cam);
    ASSERT_TRUE(m["cameras"].contains(cam));
    const auto& c = m["cameras"][cam];
    EXPECT_GE(c["tracked"].get<int>(), 55);
    EXPECT_GE(c["relocalizations"].get<int>(), 0);
    EXPECT_GE(c["ba_held_keyframes"].get<int>(), 0);
    EXPECT_LT(c["ate"]["rmse"].get<double>(), 0.03);  // metres
    EXPECT_GT(c["rpe"]["pairs"].get<int>(), 0);
    const auto& dice = c["dice"];
    EXPECT_GE(dice["fused"]["frames"].get<int>(), 10);  // every fifth of 60 frames, table in view
    EXPECT_GT(dice["slam"]["mean"].get<double>(), 0.80);
    EXPECT_GT(dice["fused"]["mean"].get<double>(), 0.85);
    EXPECT_TRUE(std::filesystem::exists(request.out / cam / "trajectory.txt"));
    EXPECT_TRUE(std::filesystem::exists(request.out / cam / "keyframes.txt"));
    EXPECT_GT(read_ply(request.out / cam / "table.ply").points.size(), 1000u);
    EXPECT_TRUE(std::filesystem::exists(request.out / cam / "masks" / "fused"));
  }
  EXPECT_GT(m["accuracy"]["fused_within_tolerance"].get<double>(), 0.9);
  EXPECT_FALSE(m["stopped_early"].get<bool>());
  EXPECT_NEAR(m["timing"]["recording_s"].get<double>(), 59.0 / 30.0, 0.02);  // 60 frames at 30 Hz
  EXPECT_NE(format_run_summary(m).find(" s of recording ("), std::string::npos);
  EXPECT_EQ(read_ply(request.out / "global_table.ply").points.size(), m["fusion"]["points"].get<std::size_t>());
  // The fused cloud is the union: it holds more than either camera's cloud (Fig. 6 ends
  // near 1: the last keyframe's fusion holds the final clouds, placed at its own time).
  const auto& last = m["completeness"]["per_keyframe"].back();
  EXPECT_NEAR(last["fused"].get<double>(), 1.0, 0.05);
  EXPECT_LT(last["cameras"]["base"].get<double>(), 1.0);
  // The table geometry at every keyframe where the fused cloud has a table plane.
  const std::size_t keyframes = m["completeness"]["per_keyframe"].size();
  EXPECT_GE(2 * m["table"]["per_keyframe"].size(), keyframes);
  EXPECT_LE(m["table"]["per_keyframe"].size(), keyframes);
  // The table top is horizontal in the base frame and about a metre above the floor.
  const auto& normal = m["table"]["plane"]["normal"];
  EXPECT_GT(normal[2].get<double>(), 0.95);
  // Where the robot would go by it: the final table against the true one, and every
  // keyframe's compared too.
  const auto& error = m["table"]["error"];
  EXPECT_LT(error["centre"].get<double>(), 0.05);
  EXPECT_LT(error["top"].get<double>(), 0.01);
  EXPECT_LT(error["yaw_deg"].get<double>(), 1.0);
  for (const auto& t : m["table"]["per_keyframe"]) EXPECT_TRUE(t.contains("error"));
  // The same poses for the robot as a TUM trajectory, in time order, the final fusion's
  // at its time (the last every camera tracked; another camera's keyframes may follow).
  const Trajectory table_poses = read_trajectory(request.out / "table_poses.txt");
  EXPECT_GE(table_poses.size(), m["table"]["per_keyframe"].size() / 2);
  EXPECT_LE(table_poses.size(), m["table"]["per_keyframe"].size() + 1);
  for (std::size_t i = 1; i < table_poses.size(); ++i) EXPECT_LT(table_poses[i - 1].timestamp, table_poses[i].timestamp);
  const auto final_pose = std::find_if(table_poses.begin(), table_poses.end(), [&](const StampedPose& p) {
    return p.timestamp == m["table"]["timestamp"].get<double>();
  });
  ASSERT_NE(final_pose, table_poses.end());
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(final_pose->pose.translation()[a], m["table"]["pose"][a].get<double>(), 1e-9);
  // A side its views saw end lies near the true one (within the 8 cm looked past it);
  // the first keyframes' boxes, 0.2-0.4 m short on some side, do not have it seen.
  int seen_sides = 0;
  for (const auto& t : m["table"]["per_keyframe"]) {
    ASSERT_TRUE(t.contains("sides_seen"));
    for (const auto& [side, seen] : t["sides_seen"].items()) {
      if (!seen.get<bool>()) continue;
      ++seen_sides;
      EXPECT_GT(t["error"]["sides"][side].get<double>(), -0.08) << side << " at " << t["timestamp"];
    }
  }
  EXPECT_GT(seen_sides, 0);
  EXPECT_NE(format_run_summary(m).find("table sides seen to end:"), std::string::npos);
  EXPECT_NE(format_run_summary(m).find("table pose against the true table"), std::string::npos);
  EXPECT_GT(m["timing"]["pipeline_s"].get<double>(), 0.0);
  EXPECT_GE(m["timing"]["total_s"].get<double>(), m["timing"]["pipeline_s"].get<double>());
  EXPECT_GT(m["timing"]["pipeline_cpu_s"].get<double>(), 0.0);  // and what else ran meanwhile
  EXPECT_GE(m["timing"]["other_programs_cpu_s"].get<double>(), 0.0);
  nlohmann::json busy = m;  // the summary says when other programs had the cores
  busy["timing"]["other_programs_cpu_s"] = 0.0;
  EXPECT_EQ(format_run_summary(busy).find("other programs took"), std::string::npos);
  busy["timing"]["other_programs_cpu_s"] = 2.0 * m["timing"]["pipeline_s"].get<double>();
  EXPECT_NE(format_run_summary(busy).find("other programs took"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(request.out / "metrics.json"));
  EXPECT_EQ(read_text_file(request.out / "run.log").find("check the calibration"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(request.out / "run.log"));
  // The effective configuration reads back.
  const PipelineOptions again = read_pipeline_options(request.out / "config.yaml");
  EXPECT_EQ(again.segmenter.kind, SegmenterKind::ground_truth);
  EXPECT_TRUE(again.sequential);
}

// `--sequential` promises the same outputs for the same input, also with the fusions
// after every keyframe running in parallel, all reading the same keyframe images. A
// recording beyond fuse_during_run_beyond_s stays so (with a warning of its memory).
TEST(Pipeline, SequentialRunsAreReproducible) {
  std::vector<nlohmann::json> metrics;
  for (const char* name : {"run_a", "run_b"}) {
    RunRequest request = sequential_request(name);
    if (name == std::string("run_b")) request.options.fuse_during_run_beyond_s = 1.0;
    metrics.push_back(run_pipeline(request));
  }
  EXPECT_NE(read_text_file(scratch() / "run_b" / "run.log").find("sequential, the run keeps every keyframe"), std::string::npos);
  const auto cloud = [](const char* run, const std::filesystem::path& file) { return read_ply(scratch() / run / file).points; };
  for (const char* cam : {"base", "op"}) {
    SCOPED_TRACE(cam);
    for (const char* kind : {"network", "slam", "fused"}) {
      EXPECT_EQ(metrics[0]["cameras"][cam]["dice"][kind]["mean"], metrics[1]["cameras"][cam]["dice"][kind]["mean"]) << kind;
    }
    EXPECT_EQ(metrics[0]["cameras"][cam]["ate"]["rmse"], metrics[1]["cameras"][cam]["ate"]["rmse"]);
    EXPECT_EQ(cloud("run_a", std::filesystem::path(cam) / "table.ply"), cloud("run_b", std::filesystem::path(cam) / "table.ply"));
  }
  EXPECT_EQ(cloud("run_a", "global_table.ply"), cloud("run_b", "global_table.ply"));
  EXPECT_GT(metrics[0]["completeness"]["per_keyframe"].size(), 2u);
}

// Keyframes with more person than keyframe_max_person_fraction stay out of their
// camera's map. With 0, every keyframe that sees a person is left out (the dynamic
// preset's people walk through both views).
TEST(Pipeline, CrowdedKeyframesStayOutOfTheCameraMaps) {
  const auto run = [](double max_person_fraction, const char* name) {
    RunRequest request = sequential_request(name);
    request.options.keyframe_max_person_fraction = max_person_fraction;
    return run_pipeline(request);
  };
  const nlohmann::json all = run(1.0, "all_keyframes"), uncrowded = run(0.0, "uncrowded_keyframes");
  int crowded = 0;
  for (const char* cam : {"base", "op"}) {
    SCOPED_TRACE(cam);
    EXPECT_EQ(all["cameras"][cam]["keyframes_crowded"].get<int>(), 0);
    const int left_out = uncrowded["cameras"][cam]["keyframes_crowded"].get<int>();
    crowded += left_out;
    const auto points = [cam](const nlohmann::json& m) { return m["cameras"][cam]["table_points"].get<std::size_t>(); };
    if (left_out > 0) {
      EXPECT_LT(points(uncrowded), points(all));
    } else {
      EXPECT_EQ(points(uncrowded), points(all));
    }
  }
  EXPECT_GT(crowded, 0);
}

// Each camera's last frame becomes a keyframe (final_keyframe) where enough of its view
// is new; with any share enough, the last keyframe of each camera is its last frame, and
// the final clouds hold that view. Without final_keyframe, tracking alone decides.
TEST(Pipeline, LastFrameBecomesAKeyframeWhereItsViewIsNew) {
  const auto run = [](bool final_keyframe, const char* name) {
    RunRequest request = sequential_request(name);
    request.options.final_keyframe = final_keyframe;
    request.options.slam.tracking.requested_keyframe_min_new_view = 0.0;
    run_pipeline(request);
    return request.out;
  };
  const std::filesystem::path with = run(true, "final_keyframe"), without = run(false, "no_final_keyframe");
  const RigSequence rig = open_rig_sequence(sequence());
  int made = 0;
  for (const RigCameraStream& stream : rig.streams) {
    SCOPED_TRACE(stream.camera.name);
    const double last_frame = stream.frames.back().timestamp;
    const Trajectory trajectory = read_trajectory(with / stream.camera.name / "trajectory.txt");
    ASSERT_NEAR(trajectory.back().timestamp, last_frame, 1e-6);  // tracked to the end
    const Trajectory keyframes = read_trajectory(with / stream.camera.name / "keyframes.txt");
    EXPECT_NEAR(keyframes.back().timestamp, last_frame, 1e-6);
    const Trajectory tracking_alone = read_trajectory(without / stream.camera.name / "keyframes.txt");
    if (std::abs(tracking_alone.back().timestamp - last_frame) > 1e-6) {
      ++made;
      EXPECT_EQ(keyframes.size(), tracking_alone.size() + 1);
    }
  }
  EXPECT_GT(made, 0);  // tracking alone ended at least one camera without a keyframe
}

// A live run hands each frame to tracking at its timestamp: the cameras cannot finish
// before the sequence's last frame arrives, and every frame's latency is measured, as
// is every keyframe's from its arrival to its fused table.
TEST(Pipeline, LiveRunTakesFramesAtTheirTimestamps) {
  RunRequest request = sequential_request("run_live");
  request.options.sequential = false;
  request.options.live = true;
  // The live fusion's thread is not to starve beside the other tests (idle: it would).
  request.options.background_priority = ThreadPriority{};
  const nlohmann::json m = run_pipeline(request);
  EXPECT_EQ(m["mode"], "live");
  const RigSequence rig = open_rig_sequence(request.rig);
  double first = rig.streams.front().frames.front().timestamp, last = first;
  for (const RigCameraStream& s : rig.streams) {
    first = std::min(first, s.frames.front().timestamp);
    last = std::max(last, s.frames.back().timestamp);
  }
  const auto& t = m["timing"];
  EXPECT_GE(t["cameras_s"].get<double>(), last - first);
  EXPECT_GT(t["latency_ms"].get<double>(), 0.0);
  EXPECT_GE(t["latency_p95_ms"].get<double>(), t["latency_ms"].get<double>());
  for (const char* cam : {"base", "op"}) EXPECT_GE(m["cameras"][cam]["tracked"].get<int>(), 55) << cam;
  EXPECT_TRUE(read_pipeline_options(request.out / "config.yaml").live);
  // The keyframes were fused as they came (the latest ready when the fusion fell
  // behind), each with its latency; the final fusion came after the cameras.
  const auto& tables = m["table"]["per_keyframe"];
  ASSERT_GE(tables.size(), 3u);
  for (std::size_t i = 0; i < tables.size(); ++i) {
    ASSERT_TRUE(tables[i].contains("latency_ms")) << i;
    EXPECT_GT(tables[i]["latency_ms"].get<double>(), 0.0) << i;
  }
  EXPECT_GE(t["table_latency_p95_ms"].get<double>(), t["table_latency_ms"].get<double>());
  // The same tables went to tables.jsonl as they were fused, one a line, in that order.
  std::ifstream streamed(request.out / "tables.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(streamed, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), tables.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["timestamp"], tables[i]["timestamp"]) << i;
    EXPECT_EQ(lines[i]["pose"], tables[i]["pose"]) << i;
    EXPECT_EQ(lines[i]["latency_ms"], tables[i]["latency_ms"]) << i;
    EXPECT_TRUE(lines[i].contains("sides_seen")) << i;
  }
  const std::string summary = format_run_summary(m);
  EXPECT_NE(summary.find("frames tracked"), std::string::npos) << summary;
  EXPECT_NE(summary.find("table pose"), std::string::npos) << summary;
}

// A run that fuses each keyframe as it comes (live, or fuse_during_run; live_fusion.h):
// a camera keeps what its final fusion takes (the cloud, normals and view of its last
// max_views_per_camera steps) and of the older steps only their figures, so that hours
// of frames fit.
void expect_views_of_last_steps_only(bool live) {
  SCOPED_TRACE(live ? "live" : "fuse_during_run");
  const RigSequence rig = open_rig_sequence(sequence());
  PipelineOptions options;
  (live ? options.live : options.fuse_during_run) = true;
  options.fusion_max_views_per_camera = 2;
  options.background_priority = ThreadPriority{};
  GroundTruthSegmenter segmenter;
  const LiveClock clock{std::chrono::steady_clock::now() - std::chrono::hours(1), rig.streams[1].frames.front().timestamp};
  const CameraResult op = run_camera(rig.streams[1], options, segmenter, [] {}, live ? &clock : nullptr);
  ASSERT_GE(op.steps.size(), 3u);
  for (std::size_t i = 0; i < op.steps.size(); ++i) {
    const KeyframeStep& s = op.steps[i];
    const bool kept = i + 2 >= op.steps.size();
    EXPECT_EQ(s.cloud != nullptr, kept) << i;
    EXPECT_EQ(s.normals != nullptr, kept) << i;
    EXPECT_EQ(!s.depth.empty(), kept) << i;
    EXPECT_EQ(!s.table_mask.empty(), kept) << i;
    if (kept) {
      EXPECT_EQ(s.cloud_points, s.cloud->size()) << i;
    }
  }
  EXPECT_GT(op.steps.front().cloud_points, 0u);
}

TEST(Pipeline, ACameraFusedAsItGoesKeepsTheViewsOfItsLastStepsOnly) {
  expect_views_of_last_steps_only(true);
  expect_views_of_last_steps_only(false);
}

// fuse_during_run: a threaded run fuses the keyframes as they come, without latencies
// (nothing arrives), and ends with the final fusion as any run does. A recording longer
// than fuse_during_run_beyond_s (here the test sequence's 2 s) is fused so on its own.
TEST(Pipeline, FusingDuringTheRunGivesTheTablesOfTheKeyframesItFused) {
  RunRequest request = sequential_request("run_fused_as_it_goes");
  request.options.sequential = false;
  request.options.fuse_during_run_beyond_s = 1.0;
  request.options.background_priority = ThreadPriority{};  // the fusion thread: not starved beside other tests
  const nlohmann::json m = run_pipeline(request);
  EXPECT_EQ(m["mode"], "threaded");
  EXPECT_TRUE(read_pipeline_options(request.out / "config.yaml").fuse_during_run);
  EXPECT_NE(read_text_file(request.out / "run.log").find("more than fuse_during_run_beyond_s"), std::string::npos);
  const auto& tables = m["table"]["per_keyframe"];  // the keyframes fused
  EXPECT_GE(tables.size(), 2u);
  for (const auto& t : tables) EXPECT_FALSE(t.contains("latency_ms"));
  for (const char* cam : {"base", "op"}) {
    SCOPED_TRACE(cam);
    EXPECT_GT(m["cameras"][cam]["dice"]["fused"]["mean"].get<double>(), 0.9);
  }
  EXPECT_GT(m["accuracy"]["fused_within_tolerance"].get<double>(), 0.9);
}

// A rig whose cameras never initialize (too few features with depth) still ends with
// its outputs: no trajectory, no clouds, the network's masks evaluated, a warning each.
TEST(Pipeline, CamerasThatNeverTrackEndTheRunWithoutATable) {
  RunRequest request = sequential_request("run_untracked");
  request.options.slam.tracking.min_init_features_at_vga = 1000000;
  const nlohmann::json m = run_pipeline(request);
  for (const char* cam : {"base", "op"}) {
    SCOPED_TRACE(cam);
    EXPECT_EQ(m["cameras"][cam]["tracked"].get<int>(), 0);
    EXPECT_EQ(m["cameras"][cam]["table_points"].get<int>(), 0);
    EXPECT_GT(m["cameras"][cam]["dice"]["network"]["frames"].get<int>(), 0);
  }
  EXPECT_EQ(m["fusion"]["points"].get<int>(), 0);
  EXPECT_FALSE(m.contains("table"));
  EXPECT_EQ(m.value("no_table", ""), "no camera tracked a keyframe");
  EXPECT_NE(format_run_summary(m).find("table pose: none (no camera tracked a keyframe)"), std::string::npos);
  EXPECT_TRUE(read_ply(request.out / "global_table.ply").points.empty());
  const std::string text = read_text_file(request.out / "run.log");
  EXPECT_NE(text.find("base: no table points were reconstructed"), std::string::npos);
}

// A camera the fusion cannot place in the robot-base frame (the rig has no Y for BASE;
// OP's kinematics were stamped on a clock 100 s ahead) keeps its SLAM masks as its fused
// ones, with a warning that says why; the run still writes everything else.
TEST(Pipeline, CamerasWithoutAPlaceInTheBaseFrameHandOnTheirSlamMasks) {
  const std::filesystem::path rig = scratch() / "unplaceable_seq";
  std::filesystem::create_directories(rig);
  RigConfig config = read_rig_yaml(sequence() / "rig.yaml");
  config.ground_truth->Y_cam_base_from_base.reset();
  write_rig_yaml(rig / "rig.yaml", config);
  if (!std::filesystem::exists(rig / "cameras")) std::filesystem::create_directory_symlink(sequence() / "cameras", rig / "cameras");
  Trajectory kinematics = read_trajectory(sequence() / "kinematics.txt");
  for (StampedPose& sample : kinematics) sample.timestamp += 100.0;
  write_trajectory(rig / "kinematics.txt", kinematics);
  RunRequest request = sequential_request("run_unplaceable");
  request.rig = rig;
  const nlohmann::json m = run_pipeline(request);
  for (const char* cam : {"base", "op"}) {
    SCOPED_TRACE(cam);
    EXPECT_GT(m["cameras"][cam]["tracked"].get<int>(), 50);
    EXPECT_EQ(m["cameras"][cam]["dice"]["fused"]["mean"], m["cameras"][cam]["dice"]["slam"]["mean"]);
    EXPECT_TRUE(std::filesystem::exists(request.out / cam / "trajectory.txt"));
  }
  const std::string text = read_text_file(request.out / "run.log");
  EXPECT_NE(text.find("camera 'base' takes no part in the fusion: no calibration Y (cam_base_from_base)"), std::string::npos);
  EXPECT_NE(text.find("base: no place in the robot-base frame"), std::string::npos);
  EXPECT_NE(text.find("op: no place in the robot-base frame at t = "), std::string::npos);
  EXPECT_NE(text.find("(kinematics.txt: no kinematics at t = "), std::string::npos) << text;
}

// A hole in kinematics.txt (the robot's log dropped 0.7 s): the run says so and goes on;
// the OP camera takes no part in the fusions within it, and its masks still get the
// final fused cloud.
TEST(Pipeline, AHoleInTheKinematicsIsWarnedOf) {
  const std::filesystem::path rig = scratch() / "kinematics_hole_seq";
  std::filesystem::create_directories(rig);
  std::filesystem::copy_file(sequence() / "rig.yaml", rig / "rig.yaml", std::filesystem::copy_options::overwrite_existing);
  if (!std::filesystem::exists(rig / "cameras")) std::filesystem::create_directory_symlink(sequence() / "cameras", rig / "cameras");
  if (!std::filesystem::exists(rig / "base_groundtruth.txt")) {
    std::filesystem::create_symlink(sequence() / "base_groundtruth.txt", rig / "base_groundtruth.txt");
  }
  Trajectory kinematics = read_trajectory(sequence() / "kinematics.txt");
  const double from = kinematics.front().timestamp + 0.5, to = from + 0.7;
  std::erase_if(kinematics, [&](const StampedPose& s) { return s.timestamp > from && s.timestamp < to; });
  write_trajectory(rig / "kinematics.txt", kinematics);
  RunRequest request = sequential_request("run_kinematics_hole");
  request.rig = rig;
  const nlohmann::json m = run_pipeline(request);
  EXPECT_GT(m["cameras"]["op"]["dice"]["fused"]["mean"].get<double>(), 0.85);
  const std::string text = read_text_file(request.out / "run.log");
  EXPECT_NE(text.find("warning: kinematics.txt skips 0.7"), std::string::npos) << text;
  EXPECT_NE(text.find("the OP cameras take no part in the fusions between"), std::string::npos);
}

// X 6 cm off (a poor hand-eye calibration): the fusion's ICP brings OP's cloud onto
// BASE's, and the run says how far it lay off, with what to check.
TEST(Pipeline, AFusionThatCorrectsMuchWarnsOfTheCalibration) {
  const std::filesystem::path rig = scratch() / "poor_x_seq";
  std::filesystem::create_directories(rig);
  RigConfig config = read_rig_yaml(sequence() / "rig.yaml");
  Pose& X = *config.ground_truth->X_cam_op_from_op;
  X = make_pose(X.rotation(), X.translation() + Eigen::Vector3d(0.06, 0.0, 0.0));
  write_rig_yaml(rig / "rig.yaml", config);
  for (const char* link : {"cameras", "kinematics.txt", "base_groundtruth.txt"}) {
    if (!std::filesystem::exists(rig / link)) std::filesystem::create_symlink(sequence() / link, rig / link);
  }
  RunRequest request = sequential_request("run_poor_x");
  request.rig = rig;
  const nlohmann::json m = run_pipeline(request);
  EXPECT_TRUE(m["fusion"]["cameras"]["op"]["icp_applied"].get<bool>());
  const std::string text = read_text_file(request.out / "run.log");
  EXPECT_NE(text.find("warning: fusion: op's cloud lay "), std::string::npos) << text;
  EXPECT_NE(text.find("which the ICP corrected (a few mm with a good calibration): check the calibration (X, Y)"),
            std::string::npos);
}

// A second BASE camera, placed with its own pose: it is fused where it sits (its cloud
// lands on the true table after the fusion's small correction) and its masks improve.
TEST(Pipeline, ASecondCameraOnAMountIsFusedWithItsOwnPose) {
  const std::filesystem::path rig = scratch() / "three_camera_seq";
  sim::SimOptions o = dynamic_options(40, 12);
  o.base_cameras = 2;
  sim::simulate(o, rig);
  RunRequest request = sequential_request("run_three_cameras");
  request.rig = rig;
  const nlohmann::json m = run_pipeline(request);
  ASSERT_EQ(m["cameras"].size(), 3u);
  for (const char* cam : {"base", "op", "base2"}) {
    SCOPED_TRACE(cam);
    const auto& dice = m["cameras"][cam]["dice"];
    EXPECT_GE(m["cameras"][cam]["tracked"].get<int>(), 35);
    EXPECT_GT(dice["fused"]["mean"].get<double>(), 0.85);
    EXPECT_GE(dice["fused"]["mean"].get<double>(), dice["slam"]["mean"].get<double>() - 0.01);
    EXPECT_GT(m["accuracy"]["cameras"][cam].get<double>(), 0.9);
    const auto& correction = m["fusion"]["cameras"][cam]["correction"];
    EXPECT_LT(Eigen::Vector3d(correction[0], correction[1], correction[2]).norm(), 0.02);  // metres
  }
  EXPECT_EQ(m["calibration"]["cameras"]["base2"]["source"], "ground truth");
  EXPECT_GT(m["accuracy"]["fused_within_tolerance"].get<double>(), 0.9);
}

// The OP camera's images of frames 25-34 are unreadable, so its SLAM has no pose for
// them: their fused masks show the fused cloud from where the BASE camera, the
// calibration and the kinematics place the OP camera, on the true table, and their SLAM
// masks are the network's (which reads the IR image).
TEST(Pipeline, FramesOneCameraLostAreFusedFromTheRestOfTheRig) {
  const std::filesystem::path rig = scratch() / "lost_frames_seq";
  const std::filesystem::path op = rig / "cameras" / "op";
  if (!std::filesystem::exists(rig)) {
    std::filesystem::create_directories(op / "rgb");
    for (const char* file : {"rig.yaml", "kinematics.txt", "base_groundtruth.txt"}) {
      std::filesystem::create_symlink(sequence() / file, rig / file);
    }
    std::filesystem::create_directory_symlink(sequence() / "cameras" / "base", rig / "cameras" / "base");
    for (const auto& entry : std::filesystem::directory_iterator(sequence() / "cameras" / "op")) {
      if (entry.path().filename() == "rgb") continue;
      std::filesystem::create_symlink(entry.path(), op / entry.path().filename());
    }
    const RigCameraStream original = open_rig_sequence(sequence()).stream("op");
    for (std::size_t i = 0; i < original.frames.size(); ++i) {
      const std::filesystem::path image = op / "rgb" / original.frames[i].rgb.filename();
      if (i >= 25 && i < 35) {
        std::ofstream(image) << "not a PNG";
      } else {
        std::filesystem::create_symlink(original.frames[i].rgb, image);
      }
    }
  }
  RunRequest request = sequential_request("run_lost_frames");
  request.rig = rig;
  const nlohmann::json m = run_pipeline(request);
  EXPECT_LE(m["cameras"]["op"]["tracked"].get<int>(), 50);
  EXPECT_GE(m["cameras"]["op"]["lost_frames_fused_by_rig"].get<int>(), 2);  // frames 25 and 30 are evaluated
  EXPECT_EQ(m["cameras"]["base"]["lost_frames_fused_by_rig"].get<int>(), 0);
  EXPECT_NE(read_text_file(request.out / "run.log").find("evaluated frames its SLAM lost show the fused cloud"), std::string::npos);
  const RigCameraStream lost = open_rig_sequence(rig).stream("op");
  for (const std::size_t i : {std::size_t{25}, std::size_t{30}}) {
    SCOPED_TRACE(i);
    const std::string name = lost.frames[i].labels.filename().string();
    const cv::Mat fused = read_label_image(request.out / "op" / "masks" / "fused" / name);
    const cv::Mat truth = read_label_image(lost.frames[i].labels);
    const std::optional<double> dice = dice_coefficient(fused, truth, kOrTable);
    ASSERT_TRUE(dice);
    EXPECT_GT(*dice, 0.9);
    // The SLAM mask of a frame whose colour image is unreadable: the network's, from IR.
    const cv::Mat slam = read_label_image(request.out / "op" / "masks" / "slam" / name);
    const std::optional<double> slam_dice = dice_coefficient(slam, truth, kOrTable);
    ASSERT_TRUE(slam_dice);
    EXPECT_GT(*slam_dice, 0.8);
  }
}

// A label folder that lacks some frames (the labels segmenter): those frames get no
// labels and a warning, the keyframes among them stay out of the map, and the run ends
// with every output; the network's DICE counts them as missing predictions.
TEST(Pipeline, FramesTheSegmenterCannotSegmentAreWarnedOfAndSkipped) {
  const std::filesystem::path labels = scratch() / "partial_labels";
  const RigSequence rig = open_rig_sequence(sequence());
  for (const RigCameraStream& s : rig.streams) {
    std::filesystem::create_directories(labels / s.camera.name);
    for (std::size_t i = 0; i < s.frames.size(); i += 2) {  // every other frame
      std::filesystem::copy_file(s.frames[i].labels, labels / s.camera.name / s.frames[i].labels.filename(),
                                 std::filesystem::copy_options::overwrite_existing);
    }
  }
  RunRequest request = sequential_request("run_partial_labels");
  request.options.segmenter.kind = SegmenterKind::labels;
  request.options.segmenter.labels_dir = labels;
  const nlohmann::json m = run_pipeline(request);
  for (const char* cam : {"base", "op"}) {
    SCOPED_TRACE(cam);
    const auto& dice = m["cameras"][cam]["dice"];
    EXPECT_GT(dice["network"]["frames_missing_prediction"].get<int>(), 0);
    EXPECT_GT(dice["network"]["frames"].get<int>(), 0);
    EXPECT_GE(dice["fused"]["frames"].get<int>(), 10);
    EXPECT_GT(m["cameras"][cam]["table_points"].get<int>(), 1000);
  }
  const std::string text = read_text_file(request.out / "run.log");
  EXPECT_NE(text.find("not segmented"), std::string::npos);
}

// Stopped early (Ctrl-C in the CLI): asked before each frame, the run stops OP (run
// second, sequential) after 30 of its 60 frames, and finishes with the frames read:
// OP's trajectory and masks end there, the fusion and the evaluation still run.
TEST(Pipeline, StoppedEarlyRunFinishesWithTheFramesRead) {
  RunRequest request = sequential_request("run_stopped");
  int asked = 0;
  request.stop_early = [&] { return ++asked > 90; };  // BASE's 60 frames, then OP's first 30
  const nlohmann::json m = run_pipeline(request);
  EXPECT_TRUE(m["stopped_early"].get<bool>());
  EXPECT_NE(format_run_summary(m).find("stopped early: the figures cover the frames read"), std::string::npos);
  EXPECT_EQ(m["cameras"]["base"]["frames"].get<int>(), 60);
  EXPECT_EQ(m["cameras"]["op"]["frames"].get<int>(), 30);
  EXPECT_EQ(m["cameras"]["op"]["dice"]["network"]["frames"].get<int>(), 6);  // frames 0, 5, .., 25
  const RigSequence rig = open_rig_sequence(sequence());
  EXPECT_LT(read_trajectory(request.out / "op" / "trajectory.txt").back().timestamp, rig.streams[1].frames[30].timestamp);
  EXPECT_TRUE(m.contains("accuracy"));
  EXPECT_GT(read_ply(request.out / "global_table.ply").points.size(), 1000u);
  const std::string text = read_text_file(request.out / "run.log");
  EXPECT_NE(text.find(fmt::format("op: stopped early after 30 of 60 frames (the last at t = {:.3f})",
                                  rig.streams[1].frames[29].timestamp)),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("base: stopped early"), std::string::npos);

  // Stopped before the first frame: no trajectory, no cloud, still every output.
  RunRequest at_once = sequential_request("run_stopped_at_once");
  at_once.stop_early = [] { return true; };
  const nlohmann::json none = run_pipeline(at_once);
  EXPECT_EQ(none["cameras"]["op"]["frames"].get<int>(), 0);
  EXPECT_EQ(none["fusion"]["points"].get<int>(), 0);
  EXPECT_TRUE(std::filesystem::exists(at_once.out / "global_table.ply"));
}

// The CLI ties stop_early to Ctrl-C's SIGINT and to SIGTERM (a shell's background job
// ignores SIGINT, so the test sends SIGTERM): a live run told to stop half a second in
// finishes with every output and exits with 130, as a shell reports a Ctrl-C.
TEST(Pipeline, CommandLineRunStopsEarlyOnASignal) {
  if (!std::filesystem::exists(ORSLAM_BINARY)) GTEST_SKIP() << "orslam binary not built";
  const std::filesystem::path out = scratch() / "run_signalled";
  std::filesystem::remove_all(out);
  const std::string script = fmt::format(
      "{} run --rig {} --out {} --live --segmenter ground-truth --quiet & pid=$!; "
      "while ! grep -q 'live mode' {}/run.log 2>/dev/null; do sleep 0.05; done; sleep 0.5; kill -TERM $pid; "
      "wait $pid; echo status=$?",
      ORSLAM_BINARY, sequence().string(), out.string(), out.string());
  const test::CommandResult r = test::run_shell(script);
  EXPECT_NE(r.output.find("status=130"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("orslam: stopping early"), std::string::npos) << r.output;
  ASSERT_TRUE(std::filesystem::exists(out / "metrics.json")) << r.output;
  const nlohmann::json m = nlohmann::json::parse(read_text_file(out / "metrics.json"));
  EXPECT_TRUE(m["stopped_early"].get<bool>());
  EXPECT_LT(m["cameras"]["op"]["frames"].get<int>(), 60);
  EXPECT_TRUE(std::filesystem::exists(out / "global_table.ply"));
}

// Corrupt files of evaluated frames (truncated PNGs): the pipeline skips BASE's frame
// without depth, and the evaluation, which reads depth and ground-truth labels of its
// own, leaves those frames out with a warning naming the file, rather than end the run
// without metrics.json and the fused cloud.
TEST(Pipeline, CorruptFramesAreLeftOutOfTheEvaluation) {
  const std::filesystem::path rig = scratch() / "corrupt_seq";
  std::filesystem::remove_all(rig);
  std::filesystem::create_directories(rig);
  for (const auto& entry : std::filesystem::recursive_directory_iterator(sequence())) {  // a copy of links
    const std::filesystem::path copy = rig / std::filesystem::relative(entry.path(), sequence());
    if (entry.is_directory()) {
      std::filesystem::create_directories(copy);
    } else {
      std::filesystem::create_symlink(std::filesystem::absolute(entry.path()), copy);
    }
  }
  const RigSequence original = open_rig_sequence(sequence());
  const auto truncate = [&](const std::filesystem::path& file) {
    const std::filesystem::path copy = rig / std::filesystem::relative(file, sequence());
    const std::string bytes = read_text_file(file).substr(0, 200);
    std::filesystem::remove(copy);
    std::ofstream(copy, std::ios::binary) << bytes;
    return copy.string();
  };
  const std::string base_depth = truncate(original.streams[0].frames[10].depth);  // a true-surface frame
  const std::string op_labels = truncate(original.streams[1].frames[10].labels);  // a DICE frame
  RunRequest request = sequential_request("run_corrupt");
  request.rig = rig;
  const nlohmann::json m = run_pipeline(request);
  EXPECT_TRUE(m.contains("accuracy"));
  EXPECT_GT(m["fusion"]["points"].get<int>(), 1000);
  EXPECT_EQ(read_ply(request.out / "global_table.ply").points.size(), m["fusion"]["points"].get<std::size_t>());
  for (const char* cam : {"base", "op"}) EXPECT_GE(m["cameras"][cam]["dice"]["fused"]["frames"].get<int>(), 10) << cam;
  const std::string text = read_text_file(request.out / "run.log");
  const auto frame_10 = [&](std::size_t c) {
    return fmt::format("{}: frame 10 ({:.6f}): ", original.streams[c].camera.name, original.streams[c].frames[10].timestamp);
  };
  EXPECT_NE(text.find(frame_10(0) + "left out of the true table surface (" + base_depth + ": corrupt PNG"), std::string::npos)
      << text;
  EXPECT_NE(text.find(frame_10(1) + "left out of the DICE (" + op_labels + ": corrupt PNG"), std::string::npos);
}

TEST(PipelineOptions, YamlOverridesAndValidation) {
  const auto file = scratch() / "options.yaml";
  EXPECT_TRUE(PipelineOptions{}.fusion.label_evidence.weight_by_view_angle);
  EXPECT_FALSE(PipelineOptions{}.semantic_map.label_evidence.weight_by_view_angle);
  EXPECT_FALSE(PipelineOptions{}.fusion.own_camera_votes);
  EXPECT_DOUBLE_EQ(PipelineOptions{}.slam.tracking.max_speed, 0.75);
  EXPECT_DOUBLE_EQ(slam::SlamOptions{}.tracking.max_speed, 0.0);
  EXPECT_EQ(PipelineOptions{}.slam.tracking.max_image_width, 640);
  EXPECT_EQ(slam::SlamOptions{}.tracking.max_image_width, 0);
  std::ofstream(file) << "semantic_map:\n  voxel_size: 0.02\n  min_object_fraction: 0.3\n  far_min_object_fraction: 0.4\nfusion:\n  every_keyframes: 3\n"
                         "  max_views_per_camera: 5\n  evidence_view_weighting: false\n  own_camera_votes: true\n  single_camera_min_object_fraction: 0.1\n"
                         "evaluation:\n  dice_stride: 2\n";
  const PipelineOptions o = read_pipeline_options(file);
  EXPECT_DOUBLE_EQ(o.semantic_map.voxel_grid.voxel_size, 0.02);
  EXPECT_DOUBLE_EQ(o.semantic_map.objects.min_fraction, 0.3);
  EXPECT_DOUBLE_EQ(o.semantic_map.objects.far_min_fraction, 0.4);
  EXPECT_DOUBLE_EQ(o.semantic_map.objects.gap, recon::SemanticMapOptions{}.objects.gap);
  EXPECT_DOUBLE_EQ(o.reprojection.point_spacing, 0.02);
  EXPECT_EQ(o.fusion_every_keyframes, 3);
  EXPECT_EQ(o.fusion_max_views_per_camera, 5);
  EXPECT_FALSE(o.fusion.label_evidence.weight_by_view_angle);
  EXPECT_TRUE(o.fusion.own_camera_votes);
  EXPECT_DOUBLE_EQ(o.fusion.single_camera_min_object_fraction, 0.1);
  EXPECT_DOUBLE_EQ(o.slam.tracking.max_speed, 0.75);  // not in the file: the robot's default
  EXPECT_EQ(o.evaluation.dice_stride, 2);
  std::ofstream(file) << "evaluation:\n  dice_stride: 9\n";
  EXPECT_THROW(read_pipeline_options(file), ConfigError);
  std::ofstream(file) << "semantic_map:\n  min_object_fraction: 2\n";
  EXPECT_THROW(read_pipeline_options(file), ConfigError);
  std::ofstream(file) << "fusion:\n  single_camera_object_gap: 0\n";
  EXPECT_THROW(read_pipeline_options(file), ConfigError);
  std::ofstream(file) << "keyframe_max_person_fraction: 1.5\n";
  EXPECT_THROW(read_pipeline_options(file), ConfigError);
  std::ofstream(file) << "tracking:\n  max_speed: 0.3\n";
  EXPECT_DOUBLE_EQ(read_pipeline_options(file).slam.tracking.max_speed, 0.3);
  std::ofstream(file) << "tracking:\n  max_speed: -1\n";
  EXPECT_THROW(read_pipeline_options(file), ConfigError);
  std::ofstream(file) << "tracking:\n  max_image_width: 100\n";
  EXPECT_THROW(read_pipeline_options(file), ConfigError);
  std::ofstream(file) << "live: true\nsequential: true\n";
  EXPECT_THROW(read_pipeline_options(file), ConfigError);
  std::ofstream(file) << "fuse_during_run: true\nsequential: true\n";
  EXPECT_THROW(read_pipeline_options(file), ConfigError);
  std::ofstream(file) << "fuse_during_run: true\n";
  EXPECT_TRUE(read_pipeline_options(file).fuses_during_run());
  // Threaded runs of recordings beyond fuse_during_run_beyond_s fuse during the run.
  std::ofstream(file) << "fuse_during_run_beyond_s: 60\n";
  EXPECT_FALSE(read_pipeline_options(file).fuses_during_run(59.0));
  EXPECT_TRUE(read_pipeline_options(file).fuses_during_run(61.0));
  std::ofstream(file) << "fuse_during_run_beyond_s: 60\nsequential: true\n";
  EXPECT_FALSE(read_pipeline_options(file).fuses_during_run(61.0));
  std::ofstream(file) << "fuse_during_run_beyond_s: 0\n";
  EXPECT_FALSE(read_pipeline_options(file).fuses_during_run(1e6));
  std::ofstream(file) << "fuse_during_run_beyond_s: -1\n";
  EXPECT_THROW(read_pipeline_options(file), ConfigError);
  std::ofstream(file) << "table:\n  known_length: 2.1\n  known_width: 0.6\n";
  EXPECT_DOUBLE_EQ(read_pipeline_options(file).table_sides.known_length, 2.1);
  std::ofstream(file) << "table:\n  known_width: -0.6\n";
  EXPECT_THROW(read_pipeline_options(file), ConfigError);
  std::ofstream(file) << "live: true\n";
  EXPECT_EQ(read_pipeline_options(file).background_priority, ThreadPriority{.idle = true});  // the default
  std::ofstream(file) << "background_priority: 5\nmapping:\n  thread_priority: idle\n";
  EXPECT_EQ(read_pipeline_options(file).background_priority, ThreadPriority{.nice = 5});
  EXPECT_EQ(read_pipeline_options(file).slam.mapping.thread_priority, ThreadPriority{.idle = true});
  EXPECT_EQ(ThreadPriority::parse(pipeline_options_to_yaml(read_pipeline_options(file))["background_priority"].as<std::string>(), ""),
            ThreadPriority{.nice = 5});
  std::ofstream(file) << "background_priority: 20\n";
  EXPECT_THROW(read_pipeline_options(file), InputError);
  std::ofstream(file) << "mapping:\n  thread_priority: lowest\n";
  EXPECT_THROW(read_pipeline_options(file), InputError);
  std::ofstream(file) << "background_nice: 5\n";  // the key's old name: said, not ignored
  EXPECT_THROW(read_pipeline_options(file), InputError);
  std::ofstream(file) << "mapping:\n  thread_nice: 5\n";
  EXPECT_THROW(read_pipeline_options(file), InputError);
  std::ofstream(file) << "fusion:\n  use_icp: maybe\n";
  EXPECT_THROW(read_pipeline_options(file), InputError);
  std::ofstream(file) << "keyframe_worker_heap_mb: 0\n";
  EXPECT_EQ(read_pipeline_options(file).keyframe_worker_heap_mb, 0);
  EXPECT_EQ(pipeline_options_to_yaml(read_pipeline_options(file))["keyframe_worker_heap_mb"].as<int>(), 0);
  std::ofstream(file) << "keyframe_worker_heap_mb: -1\n";
  EXPECT_THROW(read_pipeline_options(file), ConfigError);
}

// Writes text to file and returns the message of the error read_pipeline_options throws
// for it ("" when it reads).
std::string config_error_of(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
  try {
    read_pipeline_options(file);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// The config.yaml a run writes reads back as the same options, and a misspelt key, at
// the top level or in any section, is an error naming it instead of a default kept.
TEST(PipelineOptions, WrittenConfigReadsBackAndUnknownKeysAreErrors) {
  const auto file = scratch() / "written.yaml";
  PipelineOptions options;
  options.fusion_every_keyframes = 3;
  options.slam.tracking.max_speed = 0.4;
  options.segmenter.refinement.disc_radius_px = 4;
  options.table_sides.known_width = 0.6;
  save_yaml_file(file, pipeline_options_to_yaml(options));
  const PipelineOptions again = read_pipeline_options(file);
  EXPECT_EQ(YAML::Dump(pipeline_options_to_yaml(again)), YAML::Dump(pipeline_options_to_yaml(options)));
  EXPECT_EQ(again.fusion_every_keyframes, 3);
  EXPECT_DOUBLE_EQ(again.table_sides.known_width, 0.6);
  const auto bad = scratch() / "misspelt.yaml";
  for (const auto& [text, key] : std::vector<std::pair<std::string, std::string>>{
           {"semantic_map:\n  outlier_kk: 50\n", "'semantic_map.outlier_kk'"},
           {"fusion:\n  every_keyframe: 2\n", "'fusion.every_keyframe'"},
           {"table:\n  known_lenght: 2.1\n", "'table.known_lenght'"},
           {"tracking:\n  max_sped: 1\n", "'tracking.max_sped'"},
           {"segmenter:\n  refinement:\n    disc_radius: 3\n", "'segmenter.refinement.disc_radius'"},
           {"icp:\n  max_iterations: 5\n", "'icp'"}}) {
    const std::string message = config_error_of(bad, text);
    EXPECT_NE(message.find("misspelt.yaml:"), std::string::npos) << message;
    EXPECT_NE(message.find("unknown key " + key), std::string::npos) << message;
  }
}

// Every bad value in a config file, whichever reader finds it, names the file.
TEST(PipelineOptions, BadValuesNameTheFile) {
  const auto file = scratch() / "values.yaml";
  for (const std::string text : {"segmenter:\n  kind: magic\n", "segmenter:\n  onnx:\n    input_channel: xyz\n",
                                 "tracking:\n  dynamic_mode: wild\n", "segmenter:\n  kind: labels\n",
                                 "mapping:\n  thread_priority: lowest\n", "fusion:\n  outlier_k: 0\n"}) {
    const std::string message = config_error_of(file, text);
    EXPECT_NE(message.find("values.yaml"), std::string::npos) << text << " -> '" << message << "'";
  }
}

// SLAM's per-frame warnings (spdlog) reach run.log while a run lasts, and only then.
TEST(RunLog, TakesTheLibrariesWarningsWhileTheRunLasts) {
  const auto file = scratch() / "capture" / "run.log";
  std::filesystem::create_directories(file.parent_path());
  {
    RunLog log(file, true);
    log.info("started");
    {
      const LibraryLogCapture capture(log);
      spdlog::warn("frame 99 (1003.3): depth/1003.3.png: corrupt PNG");
      spdlog::debug("not at info level");
    }
    spdlog::warn("after the run");
  }
  const std::string text = read_text_file(file);
  EXPECT_NE(text.find("info: started"), std::string::npos) << text;
  EXPECT_NE(text.find("warning: frame 99 (1003.3): depth/1003.3.png: corrupt PNG"), std::string::npos) << text;
  EXPECT_EQ(text.find("not at info level"), std::string::npos) << text;
  EXPECT_EQ(text.find("after the run"), std::string::npos) << text;
}

// A rig folder that does not exist is an InputError, and run.log says why the run stopped.
TEST(Pipeline, MissingSequenceIsAnInputError) {
  RunRequest request;
  request.rig = scratch() / "no_such_sequence";
  request.out = scratch() / "run_missing";
  request.quiet = true;
  std::string message;
  try {
    run_pipeline(request);
  } catch (const Error& e) {
    message = e.what();
  }
  ASSERT_FALSE(message.empty());
  const std::string text = read_text_file(request.out / "run.log");
  EXPECT_NE(text.find("error: " + message), std::string::npos);
}

}  // namespace
}  // namespace orslam::pipeline
