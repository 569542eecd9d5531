#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "io/frame_list.h"
#include "io/rig.h"
#include "test_util.h"

namespace orslam {
namespace {

RigConfig two_camera_rig() {
  RigConfig config;
  for (const char* name : {"base", "op"}) {
    RigCamera cam;
    cam.name = name;
    cam.intrinsics.camera = {640, 480, 500.0, 501.0, 319.5, 239.5, {0.1, -0.2, 0.001, 0.002, 0.05, 0.0, 0.0, 0.01}};
    cam.mount = std::string(name) == "op" ? Mount::op : Mount::base;
    config.cameras.push_back(cam);
  }
  RigGroundTruth gt;
  gt.X_cam_op_from_op = make_pose(so3_exp(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(0.01, 0.02, 0.3));
  gt.Y_cam_base_from_base = make_pose(so3_exp(Eigen::Vector3d(-1.2, 0.1, 0.0)), Eigen::Vector3d(0.2, 0.5, 1.1));
  gt.marker_from_base = Pose::Identity();
  gt.square_size = 0.04;
  gt.board_rows = 6;
  gt.board_cols = 9;
  config.ground_truth = gt;
  config.calibration.X_cam_op_from_op = *gt.X_cam_op_from_op;
  return config;
}

TEST(Rig, YamlRoundTrip) {
  const auto dir = test::scratch_dir("rig_yaml");
  const RigConfig config = two_camera_rig();
  write_rig_yaml(dir / "rig.yaml", config);
  const RigConfig back = read_rig_yaml(dir / "rig.yaml");
  ASSERT_EQ(back.cameras.size(), 2u);
  EXPECT_EQ(back.camera("op").mount, Mount::op);
  EXPECT_EQ(back.camera("base").intrinsics.camera.distortion.size(), 8u);
  EXPECT_DOUBLE_EQ(back.camera("base").intrinsics.camera.fy, 501.0);
  EXPECT_EQ(back.class_id("human"), kHuman);
  ASSERT_TRUE(back.ground_truth && back.ground_truth->Y_cam_base_from_base);
  EXPECT_LT((back.ground_truth->Y_cam_base_from_base->matrix() - config.ground_truth->Y_cam_base_from_base->matrix()).norm(),
            1e-14);
  EXPECT_EQ(*back.ground_truth->board_cols, 9);
  ASSERT_TRUE(back.calibration.X_cam_op_from_op);
  EXPECT_FALSE(back.calibration.Y_cam_base_from_base);
  EXPECT_THROW(back.camera("side"), ConfigError);
}

// A calibration made once serves every sequence of the rig: only `calibration:` is read.
TEST(Rig, CalibrationFileGivesItsPosesOnly) {
  const auto dir = test::scratch_dir("rig_calibration");
  write_rig_yaml(dir / "calibrated.yaml", two_camera_rig());
  const RigExtrinsics c = read_rig_calibration(dir / "calibrated.yaml").poses;
  ASSERT_TRUE(c.X_cam_op_from_op);
  EXPECT_LT((c.X_cam_op_from_op->matrix() - two_camera_rig().calibration.X_cam_op_from_op->matrix()).norm(), 1e-14);
  EXPECT_FALSE(c.Y_cam_base_from_base);  // the ground truth's Y is not a calibration
  RigConfig uncalibrated = two_camera_rig();
  uncalibrated.calibration = {};
  write_rig_yaml(dir / "uncalibrated.yaml", uncalibrated);
  EXPECT_NE(test::input_error_of([&] { read_rig_calibration(dir / "uncalibrated.yaml"); }).find("no 'calibration:'"),
            std::string::npos);
}

// A third camera on the base carries its own pose; X and Y place the first camera on
// their mounts.
TEST(Rig, CamerasSharingAMountNeedPosesOfTheirOwn) {
  const auto dir = test::scratch_dir("rig_three");
  RigConfig config = two_camera_rig();
  RigCamera side = config.camera("base");
  side.name = "side";
  config.cameras.push_back(side);
  const Pose side_from_base = make_pose(so3_exp(Eigen::Vector3d(-1.0, 0.3, 0.1)), Eigen::Vector3d(-0.3, 0.4, 1.2));
  config.calibration.Y_cam_base_from_base = config.ground_truth->Y_cam_base_from_base;
  config.calibration.cam_from_mount["side"] = side_from_base;
  config.ground_truth->cam_from_mount["side"] = side_from_base;
  write_rig_yaml(dir / "rig.yaml", config);
  const RigConfig back = read_rig_yaml(dir / "rig.yaml");
  ASSERT_EQ(back.calibration.cam_from_mount.count("side"), 1u);
  EXPECT_LT((back.calibration.cam_from_mount.at("side").matrix() - side_from_base.matrix()).norm(), 1e-14);
  EXPECT_EQ(back.ground_truth->cam_from_mount.count("side"), 1u);
  EXPECT_EQ(read_rig_calibration(dir / "rig.yaml").poses.cam_from_mount.count("side"), 1u);

  const auto placed = [&](const RigExtrinsics& e, const std::string& name, std::string* why = nullptr) {
    return camera_on_mount(e, back.cameras, back.camera(name), why);
  };
  EXPECT_TRUE(placed(back.calibration, "side")->isApprox(side_from_base));
  EXPECT_TRUE(placed(back.calibration, "base")->isApprox(*config.ground_truth->Y_cam_base_from_base));
  EXPECT_TRUE(placed(back.calibration, "op")->isApprox(*config.ground_truth->X_cam_op_from_op));
  // Without the side camera's own pose, Y still places the first BASE camera only.
  RigExtrinsics shared = back.calibration;
  shared.cam_from_mount.clear();
  std::string why;
  EXPECT_TRUE(placed(shared, "base")->isApprox(*config.ground_truth->Y_cam_base_from_base));
  EXPECT_FALSE(placed(shared, "side", &why));
  EXPECT_NE(why.find("no pose of its own under calibration.cameras; Y places 'base', the first camera on mount base"),
            std::string::npos)
      << why;
  EXPECT_TRUE(placed(shared, "op"));
  shared.X_cam_op_from_op.reset();
  EXPECT_FALSE(placed(shared, "op", &why));
  EXPECT_EQ(why, "no calibration X (cam_op_from_op)");
}

TEST(Rig, OpensSequenceAndAttachesIrAndLabels) {
  const auto dir = test::scratch_dir("rig_seq");
  write_rig_yaml(dir / "rig.yaml", two_camera_rig());
  for (const char* name : {"base", "op"}) {
    const auto cam = rig_camera_dir(dir, name);
    std::vector<StampedFile> rgb, depth, ir, labels;
    for (int i = 0; i < 3; ++i) {
      const double t = 10.0 + i / 30.0;
      const std::string file = timestamp_file_name(t);
      rgb.push_back({t, cam / "rgb" / file});
      depth.push_back({t, cam / "depth" / file});
      ir.push_back({t, cam / "ir" / file});
      if (i != 1) labels.push_back({t, cam / "labels" / file});
    }
    write_frame_list(cam / "rgb.txt", rgb, "rgb");
    write_frame_list(cam / "depth.txt", depth, "depth");
    write_frame_list(cam / "ir.txt", ir, "ir");
    write_frame_list(cam / "labels.txt", labels, "labels");
  }
  const RigSequence seq = open_rig_sequence(dir);
  ASSERT_EQ(seq.streams.size(), 2u);
  const RigCameraStream& op = seq.stream("op");
  ASSERT_EQ(op.frames.size(), 3u);
  EXPECT_EQ(op.frames[2].ir.filename(), timestamp_file_name(10.0 + 2 / 30.0));
  EXPECT_TRUE(op.frames[1].labels.empty());
  EXPECT_EQ(op.frames[0].rgb.parent_path().filename(), "rgb");
  EXPECT_TRUE(seq.kinematics.empty());
  // A camera folder without its frame list is an error naming the list, not a camera
  // with no frames.
  std::filesystem::remove(rig_camera_dir(dir, "base") / "rgb.txt");
  EXPECT_NE(test::input_error_of([&] { open_rig_sequence(dir); }).find("rgb.txt: file not found"), std::string::npos);
}

TEST(Rig, BadYamlIsReported) {
  const auto dir = test::scratch_dir("rig_bad");
  const auto no_cams = test::write_file(dir / "a.yaml", "classes: {0: background}\n");
  EXPECT_NE(test::input_error_of([&] { read_rig_yaml(no_cams); }).find("'cameras' must be a non-empty list"),
            std::string::npos);
  const auto mount = test::write_file(
      dir / "b.yaml", "cameras:\n  - {name: a, width: 640, height: 480, fx: 1, fy: 1, cx: 0, cy: 0, mount: arm}\n");
  EXPECT_NE(test::input_error_of([&] { read_rig_yaml(mount); }).find("'cameras[0].mount' must be base or op"),
            std::string::npos);
  const auto pose = test::write_file(
      dir / "c.yaml",
      "cameras:\n  - {name: a, width: 640, height: 480, fx: 1, fy: 1, cx: 0, cy: 0}\nground_truth:\n  marker_from_base: [1, 2, 3]\n");
  EXPECT_NE(test::input_error_of([&] { read_rig_yaml(pose); }).find("'ground_truth.marker_from_base' must be [tx, ty, tz, qx, qy, qz, qw]"),
            std::string::npos);
  const auto unknown = test::write_file(
      dir / "d.yaml",
      "cameras:\n  - {name: a, width: 640, height: 480, fx: 1, fy: 1, cx: 0, cy: 0}\ncalibration:\n  cameras:\n"
      "    b: [0, 0, 0, 0, 0, 0, 1]\n");
  EXPECT_NE(test::input_error_of([&] { read_rig_yaml(unknown); }).find("'calibration.cameras.b': the rig has no camera named 'b'"),
            std::string::npos);
  const auto list = test::write_file(
      dir / "e.yaml",
      "cameras:\n  - {name: a, width: 640, height: 480, fx: 1, fy: 1, cx: 0, cy: 0}\ncalibration:\n  cameras: [1, 2]\n");
  EXPECT_NE(test::input_error_of([&] { read_rig_yaml(list); }).find("'calibration.cameras' must map camera names"),
            std::string::npos);
}

// rig.yaml is written by hand for recorded data: a misspelt key anywhere (a default
// quietly taken instead: depth in the wrong unit, no calibration) is an error at its line.
TEST(Rig, MisspeltKeysAreErrors) {
  const auto dir = test::scratch_dir("rig_misspelt");
  const std::string camera = "cameras:\n  - name: a\n    width: 640\n    height: 480\n    fx: 1\n    fy: 1\n    cx: 0\n    cy: 0\n";
  const auto good = test::write_file(dir / "good.yaml", camera + "    depth_scale: 5000\n");
  EXPECT_EQ(read_rig_yaml(good).cameras.at(0).intrinsics.depth_scale, 5000.0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {camera + "    depth_scal: 5000\n", "bad.yaml:9: unknown key 'cameras[0].depth_scal' (known here: name, width"},
      {camera + "calibraton:\n  X_cam_op_from_op: [0, 0, 0, 0, 0, 0, 1]\n", "bad.yaml:9: unknown key 'calibraton'"},
      {camera + "calibration:\n  X_cam_op_from_ops: [0, 0, 0, 0, 0, 0, 1]\n", "bad.yaml:10: unknown key 'calibration.X_cam_op_from_ops'"},
      {camera + "ground_truth:\n  square: 0.04\n", "bad.yaml:10: unknown key 'ground_truth.square'"},
      {camera + "ground_truth:\n  board_rows: six\n", "bad.yaml:10: bad value for 'ground_truth.board_rows'"},
      {"cameras:\n  - name: a\n    width: 640\n", "missing key 'cameras[0].height'"},
      {camera + "    depth_scale: -1\n", "bad.yaml:9: 'cameras[0].depth_scale' = -1 must be positive"},
  };
  for (const auto& [text, expected] : cases) {
    const auto path = test::write_file(dir / "bad.yaml", text);
    const std::string message = test::input_error_of([&] { read_rig_yaml(path); });
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
  const auto calibration = test::write_file(dir / "calibration.yaml", "calibration:\n  Y_cam_base_from_bas: [0, 0, 0, 0, 0, 0, 1]\n");
  EXPECT_NE(test::input_error_of([&] { read_rig_calibration(calibration); }).find("unknown key 'calibration.Y_cam_base_from_bas'"),
            std::string::npos);
}

// Frames of `size` (colour and depth) written for a one-camera rig of 640x480 in rig.yaml;
// the frames listed in `missing` have no colour file.
RigCameraStream stream_of_frames(const std::filesystem::path& dir, cv::Size size, std::vector<int> missing = {}) {
  RigConfig config = two_camera_rig();
  config.cameras.resize(1);
  write_rig_yaml(dir / "rig.yaml", config);
  const auto cam = rig_camera_dir(dir, "base");
  std::vector<StampedFile> rgb, depth;
  for (int i = 0; i < 6; ++i) {
    const double t = 10.0 + i / 30.0;
    const std::string file = timestamp_file_name(t);
    rgb.push_back({t, cam / "rgb" / file});
    depth.push_back({t, cam / "depth" / file});
    std::filesystem::create_directories(cam / "rgb");
    std::filesystem::create_directories(cam / "depth");
    if (std::find(missing.begin(), missing.end(), i) == missing.end()) cv::imwrite((cam / "rgb" / file).string(), cv::Mat(size, CV_8UC3, cv::Scalar(90, 90, 90)));
    cv::imwrite((cam / "depth" / file).string(), cv::Mat(size, CV_16UC1, cv::Scalar(1500)));
  }
  write_frame_list(cam / "rgb.txt", rgb, "rgb");
  write_frame_list(cam / "depth.txt", depth, "depth");
  return open_rig_sequence(dir).stream("base");
}

// Images of another size than rig.yaml's in every frame: one error before the run, not a
// warning per frame; a broken first frame alone is the run's warning, not an error.
TEST(Rig, FirstFramesOfAnotherSizeAreOneError) {
  const RigCameraStream small = stream_of_frames(test::scratch_dir("rig_small"), cv::Size(320, 240));
  const std::string message = test::input_error_of([&] { check_first_frame(small); });
  EXPECT_NE(message.find("rgb/10.000000.png: image is 320x240, expected 640x480 (camera 'base' of rig.yaml)"), std::string::npos)
      << message;
  EXPECT_NO_THROW(check_first_frame(stream_of_frames(test::scratch_dir("rig_fits"), cv::Size(640, 480), {0, 1})));
  EXPECT_NE(test::input_error_of([&] {
              check_first_frame(stream_of_frames(test::scratch_dir("rig_gone"), cv::Size(640, 480), {0, 1, 2, 3, 4}));
            }).find("rgb/10.000000.png: image not found"),
            std::string::npos);
}

}  // namespace
}  // namespace orslam
