#pragma once
// The synthetic operating room: an 8 x 6 x 3 m room (world frame: floor at z = 0,
// x along the 8 m side) with textured floor, walls and ceiling, the OR table at
// its centre, ceiling and surgical lights, mayo stand, sterile back table,
// anaesthesia machine and other equipment, the robot cart and people.
#include <filesystem>
#include <memory>
#include <vector>

#include "sim/people.h"
#include "sim/renderer.h"
#include "sim/robot.h"

namespace orslam::sim {

struct SceneOptions {
  std::filesystem::path texture_dir = "../shared/data/textures";
  int people = 0;
  double light_scale = 1.0;  // room lights (lowlight < 1); the surgical light keeps its power
  bool checkerboard = false;
  double square_size = 0.04;
  Pose world_from_board = Pose::Identity();
};

// An oriented box (centre pose and full size), used to describe the table's geometry.
struct OrientedBox {
  Pose world_from_box = Pose::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  // Distance from a world point to the box (0 inside).
  double distance(const Eigen::Vector3d& p_world) const;
};

class OrScene {
 public:
  OrScene(const SceneOptions& options, std::uint64_t seed);

  // Everything to draw at time t with the robot at the given pose and joints.
  std::vector<DrawItem> draw_items(double t, const Pose& world_from_base, const RobotJoints& joints) const;

  const MaterialLibrary& materials() const { return materials_; }
  const Lighting& lighting() const { return lighting_; }
  bool photos_loaded() const { return photos_loaded_; }
  // OR table parts (top, drapes, patient, pedestal, base) in world coordinates.
  const std::vector<OrientedBox>& table_parts() const { return table_parts_; }
  static Eigen::Vector2d table_centre() { return {4.0, 3.0}; }
  static constexpr double kTableTopHeight = 0.9;

 private:
  void build_room(Rng& rng, const std::vector<cv::Mat>& photos);
  void build_table(Rng& rng);
  void build_equipment(Rng& rng);
  void build_board(const SceneOptions& options);

  MaterialLibrary materials_;
  Lighting lighting_;
  Mesh static_mesh_;
  RobotMeshes robot_;
  std::vector<std::unique_ptr<Person>> people_;
  std::vector<OrientedBox> table_parts_;
  bool photos_loaded_ = false;
  // Material ids shared by builders.
  int metal_ = 0, dark_ = 0, drape_ = 0, equipment_ = 0, cabinet_ = 0, white_ = 0;
};

}  // namespace orslam::sim
