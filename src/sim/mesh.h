#pragma once
// Triangle meshes of the synthetic scene and the primitives they are built from.
// Triangles are counter-clockwise seen from their front side, so the front normal
// is (p1 - p0) x (p2 - p0). Texture coordinates tile: one unit = one repeat.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "geometry/se3.h"

namespace orslam::sim {

struct Mesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector2f> uvs;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint16_t> materials;  // per triangle
  std::vector<std::uint8_t> labels;      // per triangle, io/rig.h LabelId

  void append(const Mesh& other);
};

// Planar quad p0 p1 p2 p3 (counter-clockwise seen from the front) split into nu x nv
// cells (so per-triangle texture level selection stays accurate on large surfaces),
// with texture coordinates bilinear between uv0 (at p0) and uv2 (at p2).
void add_quad(Mesh& mesh, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
              const Eigen::Vector3d& p3, const Eigen::Vector2d& uv0, const Eigen::Vector2d& uv2, int material,
              int label, int nu = 1, int nv = 1);

// Axis-aligned box of `size` centred at the origin of frame `box`, placed by
// mesh_from_box, normals outward; texture coordinates in metres / uv_scale,
// v pointing down on vertical faces.
void add_box(Mesh& mesh, const Pose& mesh_from_box, const Eigen::Vector3d& size, int material, int label,
             double uv_scale = 1.0);

// Cylinder along +z from z = 0 to z = height in frame `cyl`, with caps, normals outward.
void add_cylinder(Mesh& mesh, const Pose& mesh_from_cylinder, double radius, double height, int segments,
                  int material, int label, double uv_scale = 1.0);

// Vertical drape hanging from a horizontal edge a -> b (top) down by `drop`, with
// sinusoidal folds of amplitude `fold_depth` every `fold_spacing` metres, bulging
// toward `outward` (unit, horizontal). Two-sided materials suit it.
void add_drape(Mesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double drop,
               const Eigen::Vector3d& outward, double fold_depth, double fold_spacing, int material, int label,
               double uv_scale = 0.5);

}  // namespace orslam::sim
