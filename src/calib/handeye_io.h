#pragma once
// Input files of `orslam calibrate`:
//   capture list   "image_path tx ty tz qx qy qz qw" per line: the robot's base_from_flange,
//                  image paths relative to the list's folder;
//   ViSP layout    a folder with <prefix>_pose_rPe_<N>.yaml (base_from_flange as a 6x1
//                  [tx ty tz theta-u] matrix) and <prefix>_image-<N>.png, e.g. the Franka
//                  capture in shared data; ViSP camera XML (px py u0 v0, no distortion);
//   pose pairs     14 numbers per line: base_from_flange then cam_from_board, each tq;
//   rig captures   calibration/captures.txt, "capture_id tx ty tz qx qy qz qw" = op_from_base.
// Every problem is an InputError naming the file and line.
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "geometry/se3.h"

namespace orslam::calib {

struct RobotCapture {
  std::string id;
  std::filesystem::path image;  // absolute or relative to the working directory
  Pose base_from_flange;
};

std::vector<RobotCapture> read_capture_list(const std::filesystem::path& list);
// True when `dir` is a folder holding ViSP *_pose_rPe_<N>.yaml files.
bool is_visp_capture_folder(const std::filesystem::path& dir);
std::vector<RobotCapture> read_visp_captures(const std::filesystem::path& dir);
PinholeCamera read_visp_camera_xml(const std::filesystem::path& xml);
// Intrinsics from an orslam YAML file or, for *.xml, a ViSP camera file.
PinholeCamera read_camera_file(const std::filesystem::path& file);

struct PosePair {
  Pose base_from_flange;
  Pose cam_from_board;
};
std::vector<PosePair> read_pose_pairs(const std::filesystem::path& file);

struct RigCapture {
  std::string id;
  Pose op_from_base;  // T_kin at the capture
};
std::vector<RigCapture> read_rig_captures(const std::filesystem::path& captures_txt);

}  // namespace orslam::calib
