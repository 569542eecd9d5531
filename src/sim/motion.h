#pragma once
// How the robot moves in a sequence: the base pushed along a smooth planar path
// toward the table (setup and docking), then still, while the column, boom and
// platform joints change smoothly; or, for calibration, the base still and the
// joints moving between the capture configurations.
#include <vector>

#include "geometry/se3.h"
#include "sim/robot.h"

namespace orslam::sim {

class RobotMotion {
 public:
  // Docking approach over dock_duration seconds, joints oscillating slowly.
  static RobotMotion docking(double dock_duration);
  // The base at the docking pose turning once around and 60 degrees further (eased)
  // over `duration` seconds, back over its start pose; joints as in docking.
  static RobotMotion loop(double duration);
  // Base fixed at world_from_base; joints hold each configuration for hold seconds
  // around t = k * period and move smoothly between them.
  static RobotMotion through_configurations(const Pose& world_from_base, std::vector<RobotJoints> configurations,
                                            double period);

  // t: seconds from the sequence start.
  Pose world_from_base(double t) const;
  RobotJoints joints(double t) const;

 private:
  bool docking_ = true;
  bool loop_ = false;
  double dock_duration_ = 12.0;
  double loop_duration_ = 12.0;
  Pose fixed_base_ = Pose::Identity();
  std::vector<RobotJoints> configurations_;
  double period_ = 1.0;
};

}  // namespace orslam::sim
