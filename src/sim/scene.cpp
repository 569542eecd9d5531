#include "sim/scene.h"

#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "io/rig.h"

namespace orslam::sim {
namespace {

Pose at(double x, double y, double z, double yaw = 0.0) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

constexpr double kRoomX = 8.0, kRoomY = 6.0, kRoomZ = 3.0;

// A wall from floor corner a to b, its inside facing (b - a) x z.
struct Wall {
  Eigen::Vector3d a, b;
  double length() const { return (b - a).norm(); }
  Eigen::Vector3d dir() const { return (b - a) / length(); }
  Eigen::Vector3d inward() const { return dir().cross(Eigen::Vector3d::UnitZ()); }
  Eigen::Vector3d point(double s, double z, double offset) const {
    return a + s * dir() + Eigen::Vector3d(0, 0, z) + offset * inward();
  }
};

// Non-tiling picture (poster, monitor) on a wall between s0..s1 and z0..z1.
void add_picture(Mesh& mesh, const Wall& w, double s0, double s1, double z0, double z1, double offset, int material,
                 int label) {
  add_quad(mesh, w.point(s0, z0, offset), w.point(s1, z0, offset), w.point(s1, z1, offset), w.point(s0, z1, offset),
           {0.0, 1.0}, {1.0, 0.0}, material, label);
}

}  // namespace

double OrientedBox::distance(const Eigen::Vector3d& p_world) const {
  const Eigen::Vector3d p = world_from_box.inverse() * p_world;
  const Eigen::Vector3d excess = (p.cwiseAbs() - size / 2).cwiseMax(0.0);
  return excess.norm();
}

OrScene::OrScene(const SceneOptions& options, std::uint64_t seed) {
  Rng rng(seed ^ 0xC0FFEEull);
  // A relative texture_dir is looked for from the working folder, then from the source tree
  // (../shared/data beside the repository): the same command makes the same scene from any folder.
  std::vector<std::filesystem::path> places{options.texture_dir};
  if (options.texture_dir.is_relative()) places.push_back(std::filesystem::path(ORSLAM_SOURCE_DIR) / options.texture_dir);
  std::vector<cv::Mat> photos;
  for (std::size_t i = 0; i < places.size() && photos.empty(); ++i) photos = load_photos(places[i]);
  photos_loaded_ = !photos.empty();
  if (!photos_loaded_) {
    std::vector<std::string> looked;
    for (const auto& place : places) looked.push_back(fmt::format("'{}'", place.string()));
    spdlog::warn("simulate: no photographs in {}; posters use procedural textures", fmt::join(looked, " or "));
    for (int i = 0; i < 12; ++i) photos.push_back(make_poster(rng));
  }
  auto textured = [&](const cv::Mat& texture, float ir, float tint = 1.0f, bool two_sided = false) {
    Material m;
    m.texture = materials_.add_texture(texture);
    m.ir_albedo = ir;
    m.tint = Eigen::Vector3f::Constant(tint);
    m.two_sided = two_sided;
    return materials_.add(m);
  };
  metal_ = textured(make_brushed_metal(rng), 0.5f);
  dark_ = textured(make_plain({55, 55, 58}), 0.3f);
  drape_ = textured(make_fabric(rng, {175, 120, 45}), 0.5f, 1.0f, true);
  white_ = textured(make_fabric(rng, {215, 218, 220}), 0.75f, 1.0f, true);
  equipment_ = textured(make_equipment_panel(rng), 0.4f);
  cabinet_ = textured(make_cabinet_front(rng), 0.6f);

  const float room = static_cast<float>(options.light_scale);
  for (const auto& xy : {Eigen::Vector2d(2.5, 2.2), Eigen::Vector2d(5.5, 2.2), Eigen::Vector2d(4.0, 4.4)}) {
    lighting_.lights.push_back({Eigen::Vector3d(xy.x(), xy.y(), 2.85), 1.7f * room});
  }
  // Surgical light: a spot on the table that stays on in lowlight.
  lighting_.lights.push_back({Eigen::Vector3d(4.3, 3.3, 2.12), 0.9f, Eigen::Vector3d(-0.15, -0.15, -1).normalized(),
                              static_cast<float>(std::cos(32.0 * M_PI / 180.0))});
  lighting_.ambient = 0.16f * room;
  lighting_.emission_scale = room;

  build_room(rng, photos);
  build_table(rng);
  build_equipment(rng);
  if (options.checkerboard) build_board(options);

  Material body;
  body.texture = materials_.materials[static_cast<std::size_t>(metal_)].texture;
  body.tint = Eigen::Vector3f(1.25f, 1.25f, 1.22f);
  body.ir_albedo = 0.7f;
  robot_ = make_robot_meshes(materials_.add(body), metal_, dark_);

  Material fabric;
  fabric.texture = materials_.add_texture(make_fabric(rng, {150, 150, 150}));
  const int fabric_texture = fabric.texture;
  const std::vector<PersonPath> paths = make_person_paths(rng, options.people, table_centre());
  for (const PersonPath& path : paths) people_.push_back(std::make_unique<Person>(rng, path, materials_, fabric_texture));
}

void OrScene::build_room(Rng& rng, const std::vector<cv::Mat>& photos) {
  Mesh& m = static_mesh_;
  const int floor = [&] {
    Material mat;
    mat.texture = materials_.add_texture(make_floor_tiles(rng));
    mat.ir_albedo = 0.6f;
    return materials_.add(mat);
  }();
  const int wall = [&] {
    Material mat;
    mat.texture = materials_.add_texture(make_wall_panels(rng));
    mat.ir_albedo = 0.7f;
    return materials_.add(mat);
  }();
  const int ceiling = [&] {
    Material mat;
    mat.texture = materials_.add_texture(make_ceiling_tiles(rng));
    mat.ir_albedo = 0.7f;
    return materials_.add(mat);
  }();
  const double tile = 1.2;  // metres per floor/ceiling texture repeat (2 x 2 tiles of 0.6 m)
  add_quad(m, {0, 0, 0}, {kRoomX, 0, 0}, {kRoomX, kRoomY, 0}, {0, kRoomY, 0}, {0, 0}, {kRoomX / tile, kRoomY / tile},
           floor, kBackground, 16, 12);
  add_quad(m, {0, 0, kRoomZ}, {0, kRoomY, kRoomZ}, {kRoomX, kRoomY, kRoomZ}, {kRoomX, 0, kRoomZ}, {0, 0},
           {kRoomY / tile, kRoomX / tile}, ceiling, kBackground, 6, 8);
  const std::vector<Wall> walls = {{{kRoomX, 0, 0}, {0, 0, 0}},
                                   {{0, 0, 0}, {0, kRoomY, 0}},
                                   {{0, kRoomY, 0}, {kRoomX, kRoomY, 0}},
                                   {{kRoomX, kRoomY, 0}, {kRoomX, 0, 0}}};
  const double panel = 2.4;
  for (const Wall& w : walls) {
    const double length = w.length();
    add_quad(m, w.point(0, 0, 0), w.point(length, 0, 0), w.point(length, kRoomZ, 0), w.point(0, kRoomZ, 0),
             {0.0, kRoomZ / panel}, {length / panel, 0.0}, wall, kBackground, static_cast<int>(length), 3);
  }
  // Pictures: posters and wall monitors from the photographs.
  std::size_t next_photo = 0;
  auto picture_material = [&]() {
    Material mat;
    mat.texture = materials_.add_texture(photos[next_photo++ % photos.size()]);
    mat.ir_albedo = 0.5f;
    return materials_.add(mat);
  };
  struct Placement {
    int wall;
    double s0, s1, z0, z1;
  };
  const std::vector<Placement> pictures = {
      {2, 3.2, 4.3, 1.25, 2.05}, {2, 4.6, 5.3, 1.1, 1.8},  {2, 0.9, 1.6, 2.15, 2.7},  {1, 1.0, 2.1, 1.2, 2.0},
      {1, 3.6, 4.6, 1.3, 2.1},   {3, 3.4, 4.6, 1.2, 2.0},  {3, 0.8, 1.6, 1.4, 2.1},   {0, 0.8, 1.9, 1.2, 2.0},
      {0, 2.6, 3.4, 1.3, 2.0},   {0, 5.8, 7.0, 1.2, 2.0},  {2, 6.0, 7.1, 2.15, 2.75}, {3, 5.0, 5.6, 1.3, 2.0}};
  for (const Placement& p : pictures) {
    add_picture(m, walls[static_cast<std::size_t>(p.wall)], p.s0, p.s1, p.z0, p.z1, 0.01, picture_material(),
                kBackground);
  }
  // Built-in cabinets along the walls.
  add_box(m, at(1.8, kRoomY - 0.3, 1.0), {2.6, 0.6, 2.0}, cabinet_, kBackground, 1.3);
  add_box(m, at(6.6, kRoomY - 0.3, 1.0), {2.2, 0.6, 2.0}, cabinet_, kBackground, 1.1);
  add_box(m, at(kRoomX - 0.3, 2.0, 0.9, M_PI / 2), {2.0, 0.6, 1.8}, cabinet_, kBackground, 1.0);
  add_box(m, at(0.3, 4.9, 0.45, M_PI / 2), {1.6, 0.6, 0.9}, cabinet_, kBackground, 0.8);
  add_box(m, at(kRoomX - 0.04, 4.5, 1.05, M_PI / 2), {1.3, 0.08, 2.1}, metal_, kBackground, 1.3);  // door
  // Ceiling light panels.
  Material light;
  light.tint = Eigen::Vector3f(1.0f, 1.0f, 0.95f);
  light.emission = 1.1f;
  light.ir_albedo = 0.8f;
  const int light_material = materials_.add(light);
  for (const auto& l : lighting_.lights) {
    if (l.position_world.z() > 2.5) add_box(m, at(l.position_world.x(), l.position_world.y(), kRoomZ - 0.03), {1.2, 0.6, 0.06},
                                            light_material, kCeilingLight);
  }
  // Surgical light on its arm over the table.
  add_cylinder(m, at(4.3, 3.3, 2.25), 0.03, kRoomZ - 2.25, 8, metal_, kCeilingLight);
  add_cylinder(m, at(4.3, 3.3, 2.15), 0.36, 0.1, 20, light_material, kCeilingLight);
}

void OrScene::build_table(Rng& rng) {
  Mesh& m = static_mesh_;
  const Eigen::Vector2d c = table_centre();
  const double top = kTableTopHeight;
  auto part = [&](const Pose& pose, const Eigen::Vector3d& size, int material) {
    add_box(m, pose, size, material, kOrTable, 0.5);
    table_parts_.push_back({pose, size});
  };
  part(at(c.x(), c.y(), 0.06), {0.9, 0.55, 0.12}, dark_);
  part(at(c.x(), c.y(), 0.12 + 0.36), {0.3, 0.25, 0.72}, metal_);
  part(at(c.x(), c.y(), top - 0.04), {2.0, 0.6, 0.08}, drape_);
  part(at(c.x() + 0.15, c.y() + rng.uniform(-0.03, 0.03), top + 0.08), {1.45, 0.42, 0.16}, drape_);  // draped patient
  part(at(c.x() - 0.78, c.y(), top + 0.06), {0.32, 0.36, 0.12}, white_);                             // pillow
  // Drapes hanging from the four edges with folds.
  const double drop = 0.5, fold = 0.05, hx = 1.0 + 0.01, hy = 0.3 + 0.01;
  struct Side {
    Eigen::Vector3d a, b, out;
  };
  const std::vector<Side> sides = {{{c.x() - hx, c.y() - hy, top}, {c.x() + hx, c.y() - hy, top}, {0, -1, 0}},
                                   {{c.x() + hx, c.y() + hy, top}, {c.x() - hx, c.y() + hy, top}, {0, 1, 0}},
                                   {{c.x() - hx, c.y() + hy, top}, {c.x() - hx, c.y() - hy, top}, {-1, 0, 0}},
                                   {{c.x() + hx, c.y() - hy, top}, {c.x() + hx, c.y() + hy, top}, {1, 0, 0}}};
  for (const Side& s : sides) {
    add_drape(m, s.a, s.b, drop, s.out, fold, rng.uniform(0.18, 0.26), drape_, kOrTable);
    const Eigen::Vector3d mid = 0.5 * (s.a + s.b) + s.out * (0.02 + fold) / 2 + Eigen::Vector3d(0, 0, -drop / 2);
    const Eigen::Vector3d along = (s.b - s.a).cwiseAbs();
    const Eigen::Vector3d size = along + s.out.cwiseAbs() * (0.02 + fold + 0.01) + Eigen::Vector3d(0, 0, drop);
    table_parts_.push_back({at(mid.x(), mid.y(), mid.z()), size});
  }
}

void OrScene::build_equipment(Rng& rng) {
  Mesh& m = static_mesh_;
  // Anaesthesia machine with its monitor and gas cylinders at the head of the table.
  add_box(m, at(1.6, 3.0, 0.65), {0.6, 0.75, 1.3}, equipment_, kOtherEquipment, 0.8);
  add_box(m, at(1.86, 3.0, 1.55), {0.06, 0.55, 0.4}, equipment_, kOtherEquipment, 0.55);
  for (int k = 0; k < 2; ++k) add_cylinder(m, at(1.22, 2.75 + 0.2 * k, 0.02), 0.08, 0.75, 10, metal_, kOtherEquipment);
  // IV pole with bags.
  add_cylinder(m, at(2.35, 3.95, 0.0), 0.2, 0.04, 12, dark_, kOtherEquipment);
  add_cylinder(m, at(2.35, 3.95, 0.04), 0.015, 1.9, 6, metal_, kOtherEquipment);
  add_box(m, at(2.35, 3.85, 1.75), {0.12, 0.04, 0.2}, white_, kOtherEquipment);
  // Mayo stand: base, pole, tray with instruments.
  const Eigen::Vector2d mayo(5.9, 3.95);
  add_cylinder(m, at(mayo.x(), mayo.y(), 0.0), 0.25, 0.04, 12, metal_, kMayoStand);
  add_cylinder(m, at(mayo.x(), mayo.y(), 0.04), 0.02, 1.0, 6, metal_, kMayoStand);
  add_box(m, at(mayo.x() - 0.15, mayo.y(), 1.05), {0.55, 0.38, 0.03}, drape_, kMayoStand, 0.4);
  for (int k = 0; k < 4; ++k) {
    add_box(m, at(mayo.x() - 0.3 + 0.1 * k, mayo.y() + rng.uniform(-0.1, 0.1), 1.075, rng.uniform(-0.3, 0.3)),
            {0.2, 0.02, 0.015}, metal_, kMayoStand);
  }
  // Sterile back table: draped top, legs, instrument trays.
  const Eigen::Vector2d back(6.4, 4.45);
  add_box(m, at(back.x(), back.y(), 0.875), {1.2, 0.6, 0.05}, drape_, kSterileTable, 0.5);
  for (int k = 0; k < 4; ++k) {
    add_cylinder(m, at(back.x() + (k % 2 ? 0.55 : -0.55), back.y() + (k / 2 ? 0.25 : -0.25), 0.0), 0.02, 0.85, 6,
                 metal_, kSterileTable);
  }
  add_drape(m, {back.x() - 0.61, back.y() - 0.31, 0.9}, {back.x() + 0.61, back.y() - 0.31, 0.9}, 0.45, {0, -1, 0}, 0.04,
            0.2, drape_, kSterileTable);
  for (int k = 0; k < 5; ++k) {
    add_box(m, at(back.x() - 0.45 + 0.22 * k, back.y() + rng.uniform(-0.15, 0.15), 0.93, rng.uniform(-0.4, 0.4)),
            {rng.uniform(0.1, 0.25), rng.uniform(0.06, 0.18), rng.uniform(0.02, 0.08)}, k % 2 ? metal_ : white_,
            kSterileTable, 0.3);
  }
  // Monitor tower and a waste bin near the walls.
  add_box(m, at(6.7, 1.3, 0.75), {0.6, 0.6, 1.5}, equipment_, kOtherEquipment, 0.7);
  add_box(m, at(6.7, 1.3, 1.75), {0.55, 0.06, 0.4}, equipment_, kOtherEquipment, 0.55);
  add_cylinder(m, at(1.3, 1.2, 0.0), 0.2, 0.5, 12, dark_, kOtherEquipment);
}

void OrScene::build_board(const SceneOptions& options) {
  Mesh& m = static_mesh_;
  const double s = options.square_size;
  Material board;
  board.checker_square = static_cast<float>(s);
  board.checker_cols = 9;
  board.checker_rows = 6;
  board.ir_albedo = 0.6f;
  const int board_material = materials_.add(board);
  const Pose& w = options.world_from_board;
  // Front face (normal -z of the board frame) with texture coordinates = board x, y in metres.
  add_quad(m, w * Eigen::Vector3d(-2 * s, 7 * s, 0), w * Eigen::Vector3d(10 * s, 7 * s, 0),
           w * Eigen::Vector3d(10 * s, -2 * s, 0), w * Eigen::Vector3d(-2 * s, -2 * s, 0), {-2 * s, 7 * s},
           {10 * s, -2 * s}, board_material, kOtherEquipment);
  Pose backing = w;
  backing.translation() = w * Eigen::Vector3d(4 * s, 2.5 * s, 0.008);
  add_box(m, backing, {12 * s + 0.004, 9 * s + 0.004, 0.014}, dark_, kOtherEquipment);
  const Eigen::Vector3d bottom = w * Eigen::Vector3d(4 * s, 7 * s, 0.03);
  add_cylinder(m, at(bottom.x(), bottom.y(), 0.0), 0.02, std::max(0.05, bottom.z() - 0.02), 6, metal_, kOtherEquipment);
}

std::vector<DrawItem> OrScene::draw_items(double t, const Pose& world_from_base, const RobotJoints& joints) const {
  std::vector<DrawItem> items;
  items.push_back({&static_mesh_, Pose::Identity()});
  const RobotPartPoses robot = robot_part_poses(world_from_base, joints);
  items.push_back({&robot_.base, robot.world_from_base});
  items.push_back({&robot_.column, robot.world_from_column});
  items.push_back({&robot_.boom, robot.world_from_boom});
  items.push_back({&robot_.platform, robot.world_from_op});
  for (const auto& person : people_) person->draw_items(t, items);
  return items;
}

}  // namespace orslam::sim
