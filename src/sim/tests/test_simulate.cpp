#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/images.h"
#include "io/rig.h"
#include "sim/scene.h"
#include "sim/tests/sim_test_data.h"

namespace orslam::sim {
namespace {

using testing::simulated;
using testing::small_options;

const std::filesystem::path& static_sequence() {
  return simulated("static", small_options("static", 8, 640, 480));
}

Pose at_time(const Trajectory& trajectory, double t) {
  for (const StampedPose& p : trajectory) {
    if (std::abs(p.timestamp - t) < 1e-7) return p.pose;
  }
  ADD_FAILURE() << "no pose at " << t;
  return Pose::Identity();
}

double pose_difference(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm() + rotation_angle(a.linear().transpose() * b.linear());
}

TEST(Simulate, WritesARigSequenceThatIoReads) {
  const RigSequence seq = open_rig_sequence(static_sequence());
  ASSERT_EQ(seq.streams.size(), 2u);
  EXPECT_EQ(seq.streams[0].camera.name, "base");
  EXPECT_EQ(seq.streams[1].camera.mount, Mount::op);
  ASSERT_TRUE(seq.config.ground_truth);
  EXPECT_TRUE(seq.config.ground_truth->X_cam_op_from_op && seq.config.ground_truth->Y_cam_base_from_base &&
              seq.config.ground_truth->marker_from_base);
  EXPECT_EQ(seq.kinematics.size(), 16u);
  for (const RigCameraStream& s : seq.streams) {
    ASSERT_EQ(s.frames.size(), 8u);
    EXPECT_EQ(s.ground_truth.size(), 8u);
    for (const RgbdFrame& f : s.frames) {
      EXPECT_FALSE(f.ir.empty());
      EXPECT_FALSE(f.labels.empty());
      EXPECT_EQ(f.rgb.filename().string(), timestamp_file_name(f.timestamp));
      read_color_image(f.rgb, 640, 480);
      read_depth_image(f.depth, 640, 480);
      read_ir_image(f.ir, 640, 480);
      read_label_image(f.labels, 640, 480);
    }
  }
  // Cameras have their own timestamps, a few milliseconds apart.
  const double dt = seq.streams[1].frames[0].timestamp - seq.streams[0].frames[0].timestamp;
  EXPECT_GT(dt, 0.001);
  EXPECT_LT(dt, 0.01);
}

// world_from_cam_base = world_from_base Y^-1, world_from_cam_op = world_from_base T_kin^-1 X^-1,
// with world_from_base = world_from_marker marker_from_base, all from the written files.
TEST(Simulate, GroundTruthPosesAreConsistentWithKinematicsAndCalibration) {
  const RigSequence seq = open_rig_sequence(static_sequence());
  const RigGroundTruth& gt = *seq.config.ground_truth;
  const Pose X = *gt.X_cam_op_from_op, Y = *gt.Y_cam_base_from_base;
  EXPECT_GT(X.translation().norm(), 0.05);
  EXPECT_GT(rotation_angle(Y.linear()), 0.5);
  for (const RigCameraStream& s : seq.streams) {
    for (const StampedPose& p : s.ground_truth) {
      const Pose world_from_base = at_time(seq.base_ground_truth, p.timestamp) * *gt.marker_from_base;
      const Pose expected = s.camera.mount == Mount::base
                                ? world_from_base * Y.inverse()
                                : world_from_base * at_time(seq.kinematics, p.timestamp).inverse() * X.inverse();
      EXPECT_LT(pose_difference(p.pose, expected), 1e-9) << s.camera.name << " " << p.timestamp;
    }
  }
}

// Two cameras on each mount: base, op, base2, op2, the second ones placed by their own
// ground-truth poses, which the rig's placement rule (io/rig.h) hands out.
TEST(Simulate, SecondCamerasOnEachMountHaveTheirOwnPoses) {
  SimOptions options = small_options("static", 3, 160, 120);
  options.base_cameras = 2;
  options.op_cameras = 2;
  const RigSequence seq = open_rig_sequence(simulated("four_cameras", options));
  ASSERT_EQ(seq.streams.size(), 4u);
  EXPECT_EQ(seq.streams[2].camera.name, "base2");
  EXPECT_EQ(seq.streams[2].camera.mount, Mount::base);
  EXPECT_EQ(seq.streams[3].camera.name, "op2");
  EXPECT_EQ(seq.streams[3].camera.mount, Mount::op);
  const RigGroundTruth& gt = *seq.config.ground_truth;
  ASSERT_EQ(gt.cam_from_mount.size(), 2u);
  // Each camera elsewhere on its mount, and each at its own timestamps.
  EXPECT_GT((gt.cam_from_mount.at("base2").inverse().translation() - gt.Y_cam_base_from_base->inverse().translation()).norm(), 0.2);
  EXPECT_GT((gt.cam_from_mount.at("op2").inverse().translation() - gt.X_cam_op_from_op->inverse().translation()).norm(), 0.1);
  std::set<double> first_times;
  for (const RigCameraStream& s : seq.streams) {
    first_times.insert(s.frames.front().timestamp);
    const std::optional<Pose> cam_from_mount = camera_on_mount(gt, seq.config.cameras, s.camera);
    ASSERT_TRUE(cam_from_mount) << s.camera.name;
    for (const StampedPose& p : s.ground_truth) {
      const Pose world_from_base = at_time(seq.base_ground_truth, p.timestamp) * *gt.marker_from_base;
      const Pose mount_from_base = s.camera.mount == Mount::base ? Pose::Identity() : at_time(seq.kinematics, p.timestamp);
      EXPECT_LT(pose_difference(p.pose, world_from_base * mount_from_base.inverse() * cam_from_mount->inverse()), 1e-9)
          << s.camera.name << " " << p.timestamp;
    }
  }
  EXPECT_EQ(first_times.size(), 4u);
  EXPECT_THROW(
      [] {
        SimOptions bad = small_options("static", 3, 160, 120);
        bad.base_cameras = 3;
        bad.validate();
      }(),
      ConfigError);
}

// Static pixels of frame i, back-projected with the true pose and projected into frame j,
// match frame j's depth within the noise model.
TEST(Simulate, DepthIsConsistentBetweenFramesThroughTruePoses) {
  const RigSequence seq = open_rig_sequence(static_sequence());
  const SensorModel model;
  for (const RigCameraStream& s : seq.streams) {
    const PinholeCamera& cam = s.camera.intrinsics.camera;
    const std::size_t i = 0, j = 7;
    const cv::Mat di = read_depth_image(s.frames[i].depth), dj = read_depth_image(s.frames[j].depth);
    const Pose j_from_i = s.ground_truth[j].pose.inverse() * s.ground_truth[i].pose;
    int compared = 0, agree = 0;
    for (int v = 0; v < cam.height; v += 3) {
      for (int u = 0; u < cam.width; u += 3) {
        const double zi = di.at<std::uint16_t>(v, u) / 1000.0;
        if (zi <= 0) continue;
        const Eigen::Vector3d pj = j_from_i * cam.back_project({u, v}, zi);
        const Eigen::Vector2d uv = cam.project(pj);
        const int uj = static_cast<int>(std::lround(uv.x())), vj = static_cast<int>(std::lround(uv.y()));
        if (uj < 1 || vj < 1 || uj >= cam.width - 1 || vj >= cam.height - 1) continue;
        const double zj = dj.at<std::uint16_t>(vj, uj) / 1000.0;
        if (zj <= 0) continue;
        ++compared;
        const double sigma = model.depth_sigma0 + model.depth_sigma_k * pj.z() * pj.z();
        // Two noisy measurements, millimetre rounding, and the slope across the rounded pixel.
        if (std::abs(zj - pj.z()) < 3.5 * std::sqrt(2.0) * sigma + 0.002 + 0.01 * pj.z()) ++agree;
      }
    }
    ASSERT_GT(compared, 5000) << s.camera.name;
    EXPECT_GT(static_cast<double>(agree) / compared, 0.95) << s.camera.name;
  }
}

// Pixels labelled or_table back-project onto the table's parts (top, drapes, pedestal, base, patient).
TEST(Simulate, TableLabelsLieOnTheTableSurfaces) {
  const RigSequence seq = open_rig_sequence(static_sequence());
  SceneOptions scene_options;
  const OrScene scene(scene_options, 7);
  const SensorModel model;
  for (const RigCameraStream& s : seq.streams) {
    const PinholeCamera& cam = s.camera.intrinsics.camera;
    for (std::size_t f = 0; f < s.frames.size(); f += 7) {
      const cv::Mat depth = read_depth_image(s.frames[f].depth), labels = read_label_image(s.frames[f].labels);
      int table = 0, on_surface = 0;
      for (int v = 0; v < cam.height; v += 2) {
        for (int u = 0; u < cam.width; u += 2) {
          const double z = depth.at<std::uint16_t>(v, u) / 1000.0;
          if (labels.at<std::uint8_t>(v, u) != kOrTable || z <= 0) continue;
          ++table;
          const Eigen::Vector3d p = s.ground_truth[f].pose * cam.back_project({u, v}, z);
          double d = 1e9;
          for (const OrientedBox& b : scene.table_parts()) d = std::min(d, b.distance(p));
          if (d < 4 * (model.depth_sigma0 + model.depth_sigma_k * z * z) + 0.002) ++on_surface;
        }
      }
      EXPECT_GT(table, 2000) << s.camera.name << " frame " << f << ": the table must be well visible";
      EXPECT_GT(static_cast<double>(on_surface) / std::max(table, 1), 0.99) << s.camera.name << " frame " << f;
    }
  }
}

TEST(Simulate, ColorImagesHaveManyWellSpreadOrbKeypoints) {
  const RigSequence seq = open_rig_sequence(static_sequence());
  cv::Ptr<cv::ORB> orb = cv::ORB::create(2000);
  for (const RigCameraStream& s : seq.streams) {
    for (std::size_t f = 0; f < s.frames.size(); f += 3) {
      cv::Mat gray;
      cv::cvtColor(read_color_image(s.frames[f].rgb), gray, cv::COLOR_BGR2GRAY);
      std::vector<cv::KeyPoint> keypoints;
      orb->detect(gray, keypoints);
      EXPECT_GE(keypoints.size(), 500u) << s.camera.name << " frame " << f;
      // Spread: keypoints in at least 10 of the 16 cells of a 4 x 4 grid.
      int cells[16] = {0};
      for (const cv::KeyPoint& k : keypoints) {
        ++cells[std::min(3, static_cast<int>(k.pt.y * 4 / gray.rows)) * 4 + std::min(3, static_cast<int>(k.pt.x * 4 / gray.cols))];
      }
      int occupied = 0;
      for (int c : cells) occupied += c >= 5;
      EXPECT_GE(occupied, 10) << s.camera.name << " frame " << f;
    }
  }
}

TEST(Simulate, LowlightDarkensColourButLeavesDepthAndIrUnchanged) {
  const auto& normal = static_sequence();
  const auto& dark = simulated("lowlight", [] {
    SimOptions o = small_options("lowlight", 8, 640, 480);
    o.people = 0;  // same scene as the static sequence
    return o;
  }());
  const RigSequence a = open_rig_sequence(normal), b = open_rig_sequence(dark);
  for (std::size_t c = 0; c < 2; ++c) {
    const RgbdFrame& fa = a.streams[c].frames[3];
    const RgbdFrame& fb = b.streams[c].frames[3];
    const double rgb_a = cv::mean(read_color_image(fa.rgb))[0], rgb_b = cv::mean(read_color_image(fb.rgb))[0];
    EXPECT_LT(rgb_b, 0.4 * rgb_a);
    const double ir_a = cv::mean(read_ir_image(fa.ir))[0], ir_b = cv::mean(read_ir_image(fb.ir))[0];
    EXPECT_NEAR(ir_b / ir_a, 1.0, 0.01);
    const double valid_a = cv::countNonZero(read_depth_image(fa.depth)), valid_b = cv::countNonZero(read_depth_image(fb.depth));
    EXPECT_NEAR(valid_b / valid_a, 1.0, 0.01);
    // Dark and noisy: local noise relative to the signal is much higher.

  }
}

// Lowlight colour is noisy: its difference to a noise-free twin, relative to the signal.
TEST(Simulate, LowlightColourIsNoisy) {
  auto relative_noise = [](const std::string& preset) {
    SimOptions o = small_options(preset, 1, 320, 240);
    const auto& noisy = simulated(preset + "_noisy", o);
    o.sensor.noise = false;
    const auto& clean = simulated(preset + "_clean", o);
    cv::Mat a, b;
    read_color_image(open_rig_sequence(noisy).streams[0].frames[0].rgb).convertTo(a, CV_32F);
    read_color_image(open_rig_sequence(clean).streams[0].frames[0].rgb).convertTo(b, CV_32F);
    cv::Scalar mean, sd;
    cv::meanStdDev(a - b, mean, sd);
    return sd[0] / cv::mean(b)[0];
  };
  const double normal = relative_noise("static"), dark = relative_noise("lowlight");
  EXPECT_LT(normal, 0.04);
  EXPECT_GT(dark, 3 * normal);
}

// The default texture_dir, ../shared/data/textures, is relative: from a folder where it is
// not, the scene takes the photographs beside the source tree all the same.
TEST(Scene, FindsTheSharedPhotographsFromAnyWorkingFolder) {
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(test::process_scratch("elsewhere"));
  const bool relative_path_there = std::filesystem::exists(SceneOptions{}.texture_dir);
  const bool loaded = OrScene(SceneOptions{}, 7).photos_loaded();
  std::filesystem::current_path(before);
  ASSERT_FALSE(relative_path_there);
  EXPECT_TRUE(loaded);
  SceneOptions nowhere;
  nowhere.texture_dir = "no/such/folder";
  EXPECT_FALSE(OrScene(nowhere, 7).photos_loaded());
}

TEST(Simulate, SameSeedGivesByteIdenticalFiles) {
  SimOptions o = small_options("dynamic", 3, 160, 120);
  o.threads = 0;
  const auto& a = simulated("det_a", o);
  o.threads = 1;  // same files whatever the number of threads
  const auto& b = simulated("det_b", o);
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const auto rel = std::filesystem::relative(entry.path(), a);
    if (rel == "sim_config.yaml") continue;  // records the thread count
    std::ifstream fa(entry.path(), std::ios::binary), fb(b / rel, std::ios::binary);
    ASSERT_TRUE(fb) << rel;
    const std::string ca((std::istreambuf_iterator<char>(fa)), {}), cb((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_EQ(ca, cb) << rel;
    ++files;
  }
  EXPECT_GT(files, 30);
  o.seed = 8;
  const auto& c = simulated("det_c", o);
  const auto first = [](const std::filesystem::path& dir) {
    return read_color_image(open_rig_sequence(dir).streams[0].frames[2].rgb);
  };
  EXPECT_GT(cv::norm(first(a), first(c), cv::NORM_L1), 0.0);
}

}  // namespace
}  // namespace orslam::sim

namespace orslam::sim {
namespace {

// With --people 8 people cover at least a quarter of many BASE frames (sampled at 3 Hz over 10 s).
TEST(Simulate, EightPeopleCoverAQuarterOfManyBaseFrames) {
  SimOptions o = small_options("dynamic", 30, 160, 120);
  o.people = 8;
  o.fps = 3.0;
  o.camera_time_offset = 0.004;
  const RigSequence seq = open_rig_sequence(simulated("people8", o));
  int covered = 0;
  cv::Mat previous;
  int changed = 0;
  for (const RgbdFrame& f : seq.streams[0].frames) {
    const cv::Mat labels = read_label_image(f.labels);
    const cv::Mat human = labels == kHuman;
    if (cv::countNonZero(human) >= 0.25 * static_cast<double>(labels.total())) ++covered;
    if (!previous.empty() && cv::countNonZero(human != previous) > 100) ++changed;
    previous = human;
  }
  EXPECT_GE(covered, 9) << "frames with >= 25% people";
  EXPECT_GE(changed, 25) << "people must move";
}

// The static preset's cameras move smoothly enough for SLAM: < 0.3 m/s and < 20 deg/s.
TEST(Motion, StaticPresetCameraSpeedsAreModerate) {
  const RobotMotion motion = RobotMotion::docking(SimOptions{}.dock_duration);
  const double dt = 1.0 / 30;
  double max_speed = 0, max_rate = 0, travelled = 0;
  Pose previous[2];
  for (int k = 0; k <= 300; ++k) {
    const double t = k * dt;
    const Pose world_from_base = motion.world_from_base(t);
    const Pose cams[2] = {world_from_base * cam_base_from_base().inverse(),
                          world_from_base * op_from_base(motion.joints(t)).inverse() * cam_op_from_op().inverse()};
    for (int c = 0; c < 2 && k > 0; ++c) {
      const double d = (cams[c].translation() - previous[c].translation()).norm();
      max_speed = std::max(max_speed, d / dt);
      max_rate = std::max(max_rate, rotation_angle(previous[c].linear().transpose() * cams[c].linear()) / dt);
      travelled += c == 0 ? d : 0.0;
    }
    previous[0] = cams[0], previous[1] = cams[1];
  }
  EXPECT_LT(max_speed, 0.3);
  EXPECT_LT(max_rate * 180 / M_PI, 20.0);
  EXPECT_GT(travelled, 1.0) << "the base must really move toward the table";
}

// The loop motion starts at the docking end pose, turns the base once around and 60 degrees
// further (so the cameras pass their first view again), without translating the base.
TEST(Motion, LoopMotionTurnsOnceAroundAndPassesTheStartAgain) {
  const double duration = 12.0;
  const RobotMotion loop = RobotMotion::loop(duration);
  const Pose start = loop.world_from_base(0.0);
  EXPECT_LT(pose_difference(start, RobotMotion::docking(SimOptions{}.dock_duration).world_from_base(1e3)), 1e-9);
  double turned = 0.0, closest_return = 10.0;
  Pose previous = start;
  for (int k = 1; k <= 30 * 12; ++k) {
    const Pose p = loop.world_from_base(k / 30.0);
    EXPECT_LT((p.translation() - start.translation()).norm(), 1e-9);
    turned += rotation_angle(previous.linear().transpose() * p.linear());
    if (turned > 1.5 * M_PI) closest_return = std::min(closest_return, rotation_angle(start.linear().transpose() * p.linear()));
    previous = p;
  }
  EXPECT_NEAR(turned * 180 / M_PI, 420.0, 0.5);
  EXPECT_LT(closest_return, 0.01) << "the base must come back to its start orientation";
  SimOptions o;
  o.motion = "circle";
  EXPECT_THROW(o.validate(), ConfigError);
}

}  // namespace
}  // namespace orslam::sim

namespace orslam::sim {
namespace {

TEST(Options, YamlOverridesFieldsAndRejectsUnknownKeys) {
  const std::filesystem::path& dir = test::process_scratch("sim/options");
  {
    std::ofstream(dir / "good.yaml") << "preset: lowlight\nframes: 12\npeople: 5\nsensor:\n  depth_sigma_k: 0.002\n";
    std::ofstream(dir / "bad.yaml") << "frames: 12\nframez: 3\n";
    std::ofstream(dir / "bad_value.yaml") << "frames: many\n";
  }
  SimOptions o;
  apply_options_yaml(o, dir / "good.yaml");
  EXPECT_EQ(o.preset, "lowlight");
  EXPECT_EQ(o.frames, 12);
  EXPECT_EQ(o.effective_people(), 5);
  EXPECT_DOUBLE_EQ(o.sensor.depth_sigma_k, 0.002);
  EXPECT_LT(o.light_scale(), 0.1);
  EXPECT_THROW(apply_options_yaml(o, dir / "bad.yaml"), InputError);
  EXPECT_THROW(apply_options_yaml(o, dir / "bad_value.yaml"), InputError);
  // A value out of its range names the file (it was a ConfigError without it).
  std::ofstream(dir / "out_of_range.yaml") << "sensor:\n  edge_jump: -1\n";
  try {
    SimOptions fresh;
    apply_options_yaml(fresh, dir / "out_of_range.yaml");
    FAIL() << "edge_jump -1 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("out_of_range.yaml: sensor: edge_jump"), std::string::npos) << e.what();
  }
  o.preset = "sunny";
  EXPECT_THROW(o.validate(), ConfigError);
  // The effective configuration written next to a sequence reads back.
  SimOptions written;
  written.frames = 42;
  write_options_yaml(dir / "written.yaml", written);
  SimOptions back;
  apply_options_yaml(back, dir / "written.yaml");
  EXPECT_EQ(back.frames, 42);
}

// Without a frame count, a sequence runs 10 s at 30 Hz and a calibration session makes
// only a few frames: its captures are what it is for.
TEST(Options, FramesDefaultByPreset) {
  SimOptions o;
  EXPECT_EQ(o.effective_frames(), 300);
  o.preset = "calibration";
  EXPECT_EQ(o.effective_frames(), 10);
  o.frames = 40;
  EXPECT_EQ(o.effective_frames(), 40);
  o.frames = 0;
  EXPECT_THROW(o.validate(), ConfigError);
}

}  // namespace
}  // namespace orslam::sim
