#include "sim/people.h"

#include <array>
#include <cmath>

#include "io/rig.h"

namespace orslam::sim {
namespace {

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX(), kY = Eigen::Vector3d::UnitY(), kZ = Eigen::Vector3d::UnitZ();

// A limb hanging from its joint along -z.
Mesh limb(double radius, double length, int material) {
  Mesh m;
  add_cylinder(m, translation_pose(0, 0, -length), radius, length, 8, material, kHuman, 0.3);
  return m;
}

}  // namespace

Person::Person(Rng& rng, const PersonPath& path, MaterialLibrary& materials, int fabric_texture) : path_(path) {
  static const std::array<Eigen::Vector3f, 6> scrubs = {Eigen::Vector3f(0.10f, 0.35f, 0.38f), Eigen::Vector3f(0.06f, 0.12f, 0.40f),
                                                        Eigen::Vector3f(0.14f, 0.30f, 0.16f), Eigen::Vector3f(0.03f, 0.05f, 0.16f),
                                                        Eigen::Vector3f(0.30f, 0.04f, 0.07f), Eigen::Vector3f(0.25f, 0.40f, 0.60f)};
  static const std::array<Eigen::Vector3f, 4> skins = {Eigen::Vector3f(0.80f, 0.55f, 0.42f), Eigen::Vector3f(0.55f, 0.35f, 0.22f),
                                                       Eigen::Vector3f(0.30f, 0.18f, 0.10f), Eigen::Vector3f(0.90f, 0.70f, 0.58f)};
  scale_ = rng.uniform(0.9, 1.08);
  stride_ = 1.3 * scale_;
  Material scrub;
  scrub.texture = fabric_texture;
  scrub.tint = scrubs[static_cast<std::size_t>(rng.integer(0, 5))] * 2.2f;
  scrub.ir_albedo = static_cast<float>(rng.uniform(0.35, 0.7));
  Material skin;
  skin.tint = skins[static_cast<std::size_t>(rng.integer(0, 3))];
  skin.ir_albedo = 0.6f;
  Material cap = scrub;
  cap.tint = scrubs[static_cast<std::size_t>(rng.integer(0, 5))] * 2.5f;
  const int s = materials.add(scrub), k = materials.add(skin), c = materials.add(cap);
  const double sc = scale_;
  parts_.resize(kPartCount);
  add_box(parts_[kTorso], translation_pose(0, 0, 0.30 * sc), Eigen::Vector3d(0.24, 0.40, 0.62) * sc, s, kHuman, 0.3);
  add_box(parts_[kHead], translation_pose(0, 0, 0.12 * sc), Eigen::Vector3d(0.21, 0.18, 0.24) * sc, k, kHuman, 0.3);
  add_box(parts_[kHead], translation_pose(-0.005, 0, 0.27 * sc), Eigen::Vector3d(0.23, 0.2, 0.07) * sc, c, kHuman, 0.3);
  add_box(parts_[kHead], translation_pose(0.1 * sc, 0, 0.07 * sc), Eigen::Vector3d(0.03, 0.17, 0.1) * sc, c, kHuman, 0.3);
  parts_[kUpperArmL] = parts_[kUpperArmR] = limb(0.055 * sc, 0.30 * sc, s);
  parts_[kLowerArmL] = parts_[kLowerArmR] = limb(0.045 * sc, 0.30 * sc, k);
  parts_[kUpperLegL] = parts_[kUpperLegR] = limb(0.08 * sc, 0.45 * sc, s);
  parts_[kLowerLegL] = limb(0.06 * sc, 0.43 * sc, s);
  add_box(parts_[kLowerLegL], translation_pose(0.06 * sc, 0, -0.46 * sc), Eigen::Vector3d(0.25, 0.1, 0.07) * sc, c, kHuman, 0.3);
  parts_[kLowerLegR] = parts_[kLowerLegL];
}

Eigen::Vector3d Person::floor_pose(double t) const {
  const PersonPath& p = path_;
  if (p.kind == PersonPath::Kind::stand) return {p.a.x(), p.a.y(), p.facing + 0.15 * std::sin(0.7 * t + p.phase)};
  const double d = p.phase + p.speed * t;
  if (p.kind == PersonPath::Kind::line) {
    const double length = (p.b - p.a).norm();
    const double m = std::fmod(d, 2 * length);
    const bool forward = m < length;
    const Eigen::Vector2d dir = (p.b - p.a) / length;
    const Eigen::Vector2d pos = forward ? Eigen::Vector2d(p.a + m * dir) : Eigen::Vector2d(p.b - (m - length) * dir);
    const double heading = std::atan2(dir.y(), dir.x()) + (forward ? 0.0 : M_PI);
    return {pos.x(), pos.y(), heading};
  }
  // Loop: angle advanced by arc length over the mean radius.
  const double radius = 0.25 * (2 * p.semi_axes.x() + p.semi_axes.y() + p.far_semi_axis);
  const double theta = p.direction * d / radius;
  const double b = std::sin(theta) >= 0 ? p.far_semi_axis : p.semi_axes.y();
  const Eigen::Vector2d pos = p.centre + Eigen::Vector2d(p.semi_axes.x() * std::cos(theta), b * std::sin(theta));
  const Eigen::Vector2d tangent = p.direction * Eigen::Vector2d(-p.semi_axes.x() * std::sin(theta), b * std::cos(theta));
  return {pos.x(), pos.y(), std::atan2(tangent.y(), tangent.x())};
}

void Person::draw_items(double t, std::vector<DrawItem>& items) const {
  const Eigen::Vector3d fp = floor_pose(t);
  const double sc = scale_;
  const bool standing = path_.kind == PersonPath::Kind::stand;
  const double distance = standing ? 0.0 : path_.phase + path_.speed * t;
  const double phi = 2 * M_PI * distance / stride_;
  const double swing = standing ? 0.0 : 0.42;
  const double hip_l = swing * std::sin(phi), hip_r = -hip_l;
  const double knee_l = standing ? 0.05 : 0.65 * std::max(0.0, std::sin(phi + 1.3));
  const double knee_r = standing ? 0.05 : 0.65 * std::max(0.0, std::sin(phi + 1.3 + M_PI));
  // Arms swing against the legs when walking; at the table they reach forward and move.
  const double work = 0.25 * std::sin(1.3 * t + path_.phase);
  const double shoulder_l = standing ? 0.7 + work : -0.35 * std::sin(phi);
  const double shoulder_r = standing ? 0.7 - work : 0.35 * std::sin(phi);
  const double elbow_l = standing ? 0.9 - work : 0.25 + 0.2 * std::max(0.0, std::sin(phi));
  const double elbow_r = standing ? 0.9 + work : 0.25 + 0.2 * std::max(0.0, -std::sin(phi));
  const double bob = standing ? 0.0 : 0.025 * std::abs(std::cos(phi));
  const Pose world_from_person = translation_pose(fp.x(), fp.y(), 0) * rotation_pose(kZ, fp.z());
  const Pose pelvis = world_from_person * translation_pose(0, 0, 0.92 * sc + bob) *
                      rotation_pose(kZ, standing ? 0.1 * std::sin(0.9 * t) : 0.08 * std::sin(phi)) *
                      rotation_pose(kY, standing ? 0.15 : 0.05);
  auto add = [&](Part part, const Pose& pose) { items.push_back({&parts_[part], pose}); };
  add(kTorso, pelvis);
  add(kHead, pelvis * translation_pose(0.01, 0, 0.64 * sc) * rotation_pose(kZ, standing ? work : 0.0));
  for (int side = 0; side < 2; ++side) {
    const double y = side == 0 ? 1.0 : -1.0;
    const Pose shoulder = pelvis * translation_pose(0, y * 0.255 * sc, 0.58 * sc) * rotation_pose(kY, -(side == 0 ? shoulder_l : shoulder_r)) *
                          rotation_pose(kX, y * 0.08);
    add(side == 0 ? kUpperArmL : kUpperArmR, shoulder);
    add(side == 0 ? kLowerArmL : kLowerArmR, shoulder * translation_pose(0, 0, -0.30 * sc) * rotation_pose(kY, -(side == 0 ? elbow_l : elbow_r)));
    const Pose hip = world_from_person * translation_pose(0, y * 0.1 * sc, 0.92 * sc + bob) * rotation_pose(kY, -(side == 0 ? hip_l : hip_r));
    add(side == 0 ? kUpperLegL : kUpperLegR, hip);
    add(side == 0 ? kLowerLegL : kLowerLegR, hip * translation_pose(0, 0, -0.45 * sc) * rotation_pose(kY, side == 0 ? knee_l : knee_r));
  }
}

std::vector<PersonPath> make_person_paths(Rng& rng, int count, const Eigen::Vector2d& table_centre) {
  std::vector<PersonPath> paths;
  for (int i = 0; i < count; ++i) {
    PersonPath p;
    p.speed = rng.uniform(0.7, 1.2);
    p.direction = rng.uniform() < 0.5 ? 1.0 : -1.0;
    const int round = i / 4;
    switch (i % 4) {
      case 0:  // around the table, passing between the docked robot and the table
        p.kind = PersonPath::Kind::loop;
        p.centre = table_centre;
        p.semi_axes = {rng.uniform(1.5, 1.65), rng.uniform(0.72, 0.85)};
        p.far_semi_axis = rng.uniform(1.1, 1.25);
        p.phase = rng.uniform(0, 8);
        break;
      case 1:  // crossing the room in front of the robot's cameras
        p.kind = PersonPath::Kind::line;
        p.a = {1.0, table_centre.y() - rng.uniform(0.55, 0.85)};
        p.b = {7.0, table_centre.y() - rng.uniform(0.55, 0.85)};
        p.phase = rng.uniform(0, 12);
        break;
      case 2:  // surgeon working at the far side of the table
        p.kind = PersonPath::Kind::stand;
        p.a = {table_centre.x() - 0.5 + 1.0 * (round % 2) + rng.uniform(-0.15, 0.15), table_centre.y() + 0.62};
        p.facing = -M_PI / 2;
        p.phase = rng.uniform(0, 6);
        break;
      default:  // walking along the far wall
        p.kind = PersonPath::Kind::line;
        p.a = {0.9, table_centre.y() + rng.uniform(1.85, 2.2)};
        p.b = {7.1, table_centre.y() + rng.uniform(1.85, 2.2)};
        p.phase = rng.uniform(0, 12);
        break;
    }
    paths.push_back(p);
  }
  return paths;
}

}  // namespace orslam::sim
