#pragma once
// Trajectories in TUM format: "timestamp tx ty tz qx qy qz qw" per line, where the
// pose is a_from_b for the frames the file is about (world_from_cam for camera
// trajectories, op_from_base for kinematics.txt).
#include <filesystem>
#include <vector>

#include "geometry/se3.h"

namespace orslam {

struct StampedPose {
  double timestamp = 0.0;
  Pose pose = Pose::Identity();
};

using Trajectory = std::vector<StampedPose>;

// Accepts '#' comments, blank lines, space/tab/comma separators. Throws InputError
// (file, line, problem) on a wrong column count, a bad number, a zero quaternion, or
// timestamps that are not strictly increasing (duplicates included).
Trajectory read_trajectory(const std::filesystem::path& path);

// Writes full double precision (round-trips exactly); creates parent folders.
void write_trajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                      const std::string& header_comment = "");

// The index of the first pose at time t or later (size() when none). Requires sorted input.
std::size_t first_pose_from(const Trajectory& trajectory, double t);

// Pose at time t by geodesic interpolation between neighbours; false when t lies
// outside [front, back] by more than max_extrapolation seconds. Requires sorted input.
bool interpolate_pose(const Trajectory& trajectory, double t, Pose& pose, double max_extrapolation = 0.0);

}  // namespace orslam
