#pragma once
// The run report's figures, each written into the report's folder: the paper's Fig. 6
// (completeness), a camera's trajectory error, its DICE over the evaluated frames and a
// frame's masks against the truth. Each returns the file's name within the folder; the
// plots throw Error when gnuplot is missing or fails.
#include <filesystem>
#include <string>
#include <vector>

#include <optional>

#include <Eigen/Core>

#include "eval/ate.h"
#include "eval/completeness.h"
#include "eval/dice.h"

namespace orslam::report {

std::string completeness_figure(const CompletenessCurve& curve, const std::filesystem::path& dir);

std::string ate_figure(const std::string& camera, const AteResult& ate, const std::filesystem::path& dir);

// One mask kind's DICE per evaluated frame (the frames named by their timestamps).
struct MaskDice {
  std::string kind;  // network, slam, fused
  DiceSummary dice;
};
std::string dice_figure(const std::string& camera, const std::vector<MaskDice>& masks, const std::filesystem::path& dir);

// The frame's masks (the same file in each of mask_dirs) against gt_dir's labels over
// image_dir's image, side by side at half size, as <camera>_<tag>.jpg.
std::string overlay_figure(const std::string& camera, const std::string& tag, const std::string& frame,
                           const std::vector<std::filesystem::path>& mask_dirs, const std::filesystem::path& gt_dir,
                           const std::filesystem::path& image_dir, int class_id, const std::filesystem::path& dir);

// The fused table's pose against the true table's at one keyframe (metrics.json
// table.per_keyframe[].error).
struct TablePoseError {
  double timestamp = 0.0;
  double centre_mm = 0.0, top_mm = 0.0, tilt_deg = 0.0, yaw_deg = 0.0;
};
// Each keyframe's errors over time (mm on the left axis, degrees on the right), as table_pose.svg.
std::string table_pose_figure(const std::vector<TablePoseError>& errors, const std::filesystem::path& dir);

// The table's box in the robot-base frame (metrics.json `table`).
struct TableBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();           // along the table's x, y, z
  Eigen::Matrix3d base_from_table = Eigen::Matrix3d::Identity();  // the box's axes
};

// The fused cloud (robot-base frame) from above and from the side, coloured by height,
// with the table's box and the robot base's origin, as cloud.png.
std::string cloud_figure(const std::vector<Eigen::Vector3f>& points_base, const std::optional<TableBox>& box,
                         const std::filesystem::path& dir);

}  // namespace orslam::report
