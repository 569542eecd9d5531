#include "sim/mesh.h"

#include <cmath>

namespace orslam::sim {

void Mesh::append(const Mesh& other) {
  const auto offset = static_cast<std::uint32_t>(positions.size());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  uvs.insert(uvs.end(), other.uvs.begin(), other.uvs.end());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  materials.insert(materials.end(), other.materials.begin(), other.materials.end());
  labels.insert(labels.end(), other.labels.begin(), other.labels.end());
}

void add_quad(Mesh& mesh, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
              const Eigen::Vector3d& p3, const Eigen::Vector2d& uv0, const Eigen::Vector2d& uv2, int material,
              int label, int nu, int nv) {
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  for (int j = 0; j <= nv; ++j) {
    const double t = static_cast<double>(j) / nv;
    for (int i = 0; i <= nu; ++i) {
      const double s = static_cast<double>(i) / nu;
      const Eigen::Vector3d p = (1 - t) * ((1 - s) * p0 + s * p1) + t * ((1 - s) * p3 + s * p2);
      mesh.positions.push_back(p.cast<float>());
      mesh.uvs.push_back(Eigen::Vector2d(uv0.x() + s * (uv2.x() - uv0.x()), uv0.y() + t * (uv2.y() - uv0.y())).cast<float>());
    }
  }
  const auto stride = static_cast<std::uint32_t>(nu + 1);
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const std::uint32_t a = base + static_cast<std::uint32_t>(j) * stride + static_cast<std::uint32_t>(i);
      const std::uint32_t b = a + 1, c = a + stride + 1, d = a + stride;
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
      for (int k = 0; k < 2; ++k) {
        mesh.materials.push_back(static_cast<std::uint16_t>(material));
        mesh.labels.push_back(static_cast<std::uint8_t>(label));
      }
    }
  }
}

void add_box(Mesh& mesh, const Pose& mesh_from_box, const Eigen::Vector3d& size, int material, int label,
             double uv_scale) {
  const Eigen::Vector3d h = size / 2;
  // (normal, u axis, v axis) with u x v = normal; v is +z on vertical faces.
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  const std::array<std::array<Eigen::Vector3d, 3>, 6> faces = {{{X, Y, Z}, {-X, -Y, Z}, {Y, -X, Z},
                                                                {-Y, X, Z}, {Z, X, Y}, {-Z, X, -Y}}};
  for (const auto& [n, u, v] : faces) {
    const double hn = std::abs(n.dot(h)), hu = std::abs(u.dot(h)), hv = std::abs(v.dot(h));
    const Eigen::Vector3d c = n * hn;
    auto corner = [&](double su, double sv) { return mesh_from_box * Eigen::Vector3d(c + su * hu * u + sv * hv * v); };
    const int nu = std::max(1, static_cast<int>(std::ceil(2 * hu / 1.0)));
    const int nvv = std::max(1, static_cast<int>(std::ceil(2 * hv / 1.0)));
    add_quad(mesh, corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1), {0.0, 2 * hv / uv_scale},
             {2 * hu / uv_scale, 0.0}, material, label, nu, nvv);
  }
}

void add_cylinder(Mesh& mesh, const Pose& mesh_from_cylinder, double radius, double height, int segments,
                  int material, int label, double uv_scale) {
  const double circumference = 2 * M_PI * radius;
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * M_PI * i / segments, a1 = 2 * M_PI * (i + 1) / segments;
    const Eigen::Vector3d d0(std::cos(a0), std::sin(a0), 0), d1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3d up(0, 0, height);
    const double u0 = circumference * i / segments / uv_scale, u1 = circumference * (i + 1) / segments / uv_scale;
    add_quad(mesh, mesh_from_cylinder * Eigen::Vector3d(radius * d0), mesh_from_cylinder * Eigen::Vector3d(radius * d1),
             mesh_from_cylinder * Eigen::Vector3d(radius * d1 + up), mesh_from_cylinder * Eigen::Vector3d(radius * d0 + up),
             {u0, height / uv_scale}, {u1, 0.0}, material, label);
    // Caps as fans around the axis.
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    const std::array<Eigen::Vector3d, 6> cap = {Eigen::Vector3d(0, 0, height), radius * d0 + up, radius * d1 + up,
                                                Eigen::Vector3d(0, 0, 0), radius * d1, radius * d0};
    for (const auto& p : cap) {
      mesh.positions.push_back((mesh_from_cylinder * p).cast<float>());
      mesh.uvs.push_back(Eigen::Vector2f(static_cast<float>(p.x() / uv_scale), static_cast<float>(p.y() / uv_scale)));
    }
    mesh.triangles.push_back({base, base + 1, base + 2});
    mesh.triangles.push_back({base + 3, base + 4, base + 5});
    for (int k = 0; k < 2; ++k) {
      mesh.materials.push_back(static_cast<std::uint16_t>(material));
      mesh.labels.push_back(static_cast<std::uint8_t>(label));
    }
  }
}

void add_drape(Mesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double drop,
               const Eigen::Vector3d& outward, double fold_depth, double fold_spacing, int material, int label,
               double uv_scale) {
  const double length = (b - a).norm();
  const int n = std::max(2, static_cast<int>(std::ceil(length / (fold_spacing / 4))));
  const Eigen::Vector3d down(0, 0, -drop);
  for (int i = 0; i < n; ++i) {
    const double s0 = static_cast<double>(i) / n, s1 = static_cast<double>(i + 1) / n;
    auto fold = [&](double s) { return fold_depth * 0.5 * (1 - std::cos(2 * M_PI * s * length / fold_spacing)); };
    const Eigen::Vector3d t0 = a + s0 * (b - a), t1 = a + s1 * (b - a);
    // Folds grow toward the hem, like cloth hanging from an edge.
    const Eigen::Vector3d h0 = t0 + down + outward * (0.02 + fold(s0)), h1 = t1 + down + outward * (0.02 + fold(s1));
    add_quad(mesh, h0, h1, t1, t0, {s0 * length / uv_scale, drop / uv_scale}, {s1 * length / uv_scale, 0.0}, material,
             label, 1, 2);
  }
}

}  // namespace orslam::sim
