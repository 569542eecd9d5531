#pragma once
// People in the OR (class human): articulated bodies of boxes and cylinders
// (head, torso, upper/lower arms and legs, feet) in scrubs, walking along paths
// with a swinging gait, or standing at the table and working.
#include <vector>

#include <Eigen/Core>

#include "geometry/se3.h"
#include "sim/mesh.h"
#include "sim/random.h"
#include "sim/renderer.h"

namespace orslam::sim {

// Where a person goes. Loop: around an ellipse whose half-axis toward -y is
// `semi_axes.y()` and toward +y is `far_semi_axis`. Line: back and forth between a and
// b. Stand: at `a` facing `facing` with small working motions.
struct PersonPath {
  enum class Kind { loop, line, stand } kind = Kind::stand;
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d semi_axes = Eigen::Vector2d::Ones();
  double far_semi_axis = 1.0;
  double facing = 0.0;  // rad, for stand
  double speed = 1.0;   // m/s
  double phase = 0.0;   // m along the path at t = 0
  double direction = 1.0;
};

class Person {
 public:
  // Builds the body's meshes with its own scrub/skin materials in `materials`.
  Person(Rng& rng, const PersonPath& path, MaterialLibrary& materials, int fabric_texture);

  // Appends the body parts' draw items at time t (seconds from the sequence start).
  void draw_items(double t, std::vector<DrawItem>& items) const;
  // Floor position and heading at time t.
  Eigen::Vector3d floor_pose(double t) const;  // x, y, heading

 private:
  enum Part { kTorso, kHead, kUpperArmL, kLowerArmL, kUpperArmR, kLowerArmR, kUpperLegL, kLowerLegL, kUpperLegR,
              kLowerLegR, kPartCount };
  PersonPath path_;
  double scale_ = 1.0;
  double stride_ = 1.4;  // m per gait cycle
  std::vector<Mesh> parts_;
};

// Paths of `count` people for the OR layout (table at table_centre): loops around
// the table, crossings between the robot and the table, surgeons at the table,
// walkers near the far wall; deterministic in rng.
std::vector<PersonPath> make_person_paths(Rng& rng, int count, const Eigen::Vector2d& table_centre);

}  // namespace orslam::sim
