#pragma once
// `orslam simulate`: writes a synthetic rig sequence with ground truth (issue 3,
// DESIGN.md "Rig sequence"): rig.yaml (cameras, classes, ground_truth X, Y,
// marker_from_base, board), kinematics.txt (op_from_base), base_groundtruth.txt
// (world_from_marker), cameras/<base|op>/{rgb,depth,ir,labels}(.txt|/) and
// groundtruth.txt (world_from_cam), calibration/ for the calibration preset, and
// sim_config.yaml (the effective options). World = the room frame.
#include <filesystem>
#include <vector>

#include "geometry/se3.h"
#include "sim/motion.h"
#include "sim/scene.h"
#include "sim/sim_options.h"

namespace orslam::sim {

struct CalibrationPlan {
  Pose world_from_base = Pose::Identity();
  Pose world_from_board = Pose::Identity();
  std::vector<RobotJoints> configurations;  // one per capture
};

// Board in front of the robot and >= options.calibration_captures OP configurations
// (rotations about different axes) that each show the whole board to the OP camera.
// Throws DegenerateInputError when the camera cannot see enough configurations.
CalibrationPlan plan_calibration(const SimOptions& options);

struct SimSummary {
  int frames = 0;
  int cameras = 0;
  int captures = 0;
  int base_captures = 0;  // captures in which the BASE camera sees the whole board
  bool photos_loaded = false;
  double seconds = 0.0;
};

SimSummary simulate(const SimOptions& options, const std::filesystem::path& out_dir);

}  // namespace orslam::sim
