#include "sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace orslam::sim {
namespace {

float luminance(const float rgb[3]) { return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2]; }

// Albedo of a checkerboard at board coordinates (x, y) in metres: squares around
// the inner-corner grid, a one-square white margin outside it.
float checker_albedo(const Material& m, float x, float y) {
  const float s = m.checker_square;
  const float i = std::floor(x / s), j = std::floor(y / s);
  if (i < -1 || j < -1 || i > static_cast<float>(m.checker_cols - 1) || j > static_cast<float>(m.checker_rows - 1)) {
    return 0.85f;
  }
  const bool dark = (static_cast<int>(i) + static_cast<int>(j)) % 2 == 0;
  return dark ? 0.03f : 0.85f;
}

}  // namespace

int MaterialLibrary::add_texture(const cv::Mat& bgr) {
  textures.emplace_back(bgr);
  return static_cast<int>(textures.size()) - 1;
}

int MaterialLibrary::add(const Material& material) {
  materials.push_back(material);
  return static_cast<int>(materials.size()) - 1;
}

Renderer::Renderer(const PinholeCamera& camera, float near_plane) : camera_(camera), near_(near_plane) {
  camera_.validate();
  const int w = camera_.width, h = camera_.height;
  if (!camera_.has_distortion()) {
    canvas_w_ = w;
    canvas_h_ = h;
  } else {
    // Ideal-pinhole footprint of the distorted image, rasterized once per frame.
    std::vector<Eigen::Vector2d> ideal(static_cast<std::size_t>(w) * h);
    double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const Eigen::Vector2d p = camera_.undistort_pixel({u, v});
        ideal[static_cast<std::size_t>(v) * w + u] = p;
        x_lo = std::min(x_lo, p.x()), x_hi = std::max(x_hi, p.x());
        y_lo = std::min(y_lo, p.y()), y_hi = std::max(y_hi, p.y());
      }
    }
    x_lo = std::max(x_lo, -1.0 * w), x_hi = std::min(x_hi, 2.0 * w);  // bound wild distortion models
    y_lo = std::max(y_lo, -1.0 * h), y_hi = std::min(y_hi, 2.0 * h);
    canvas_x0_ = std::floor(x_lo) - 1;
    canvas_y0_ = std::floor(y_lo) - 1;
    canvas_w_ = static_cast<int>(std::ceil(x_hi) - canvas_x0_) + 2;
    canvas_h_ = static_cast<int>(std::ceil(y_hi) - canvas_y0_) + 2;
    output_to_canvas_.resize(ideal.size());
    output_rays_.resize(ideal.size());
    for (std::size_t i = 0; i < ideal.size(); ++i) {
      const long cu = std::lround(ideal[i].x() - canvas_x0_), cv = std::lround(ideal[i].y() - canvas_y0_);
      const bool inside = cu >= 0 && cv >= 0 && cu < canvas_w_ && cv < canvas_h_;
      output_to_canvas_[i] = inside ? static_cast<std::int32_t>(cv * canvas_w_ + cu) : -1;
      // The ray of the canvas pixel centre, so depth and surface point agree exactly.
      output_rays_[i] = Eigen::Vector2f(static_cast<float>((static_cast<double>(cu) + canvas_x0_ - camera_.cx) / camera_.fx),
                                        static_cast<float>((static_cast<double>(cv) + canvas_y0_ - camera_.cy) / camera_.fy));
    }
  }
  const std::size_t n = static_cast<std::size_t>(canvas_w_) * canvas_h_;
  inv_depth_.resize(n);
  tri_id_.resize(n);
  bary1_.resize(n);
  bary2_.resize(n);
}

void Renderer::render(const std::vector<DrawItem>& items, const MaterialLibrary& materials, const Lighting& lighting,
                      const Pose& world_from_cam, RenderBuffers& out) {
  rasterize(items, materials, world_from_cam);
  resolve(materials, lighting, world_from_cam, out);
}

void Renderer::rasterize(const std::vector<DrawItem>& items, const MaterialLibrary& materials,
                         const Pose& world_from_cam) {
  std::fill(inv_depth_.begin(), inv_depth_.end(), 0.0f);
  std::fill(tri_id_.begin(), tri_id_.end(), -1);
  records_.clear();
  const Pose cam_from_world = world_from_cam.inverse();
  // Frustum side planes through the optical centre (canvas border + half a pixel).
  const double fx = camera_.fx, fy = camera_.fy;
  const double left = camera_.cx - canvas_x0_ + 0.5, right = canvas_x0_ + canvas_w_ - 0.5 - camera_.cx;
  const double top = camera_.cy - canvas_y0_ + 0.5, bottom = canvas_y0_ + canvas_h_ - 0.5 - camera_.cy;
  std::vector<Eigen::Vector3f> pc;
  for (const DrawItem& item : items) {
    const Mesh& mesh = *item.mesh;
    const Pose cam_from_mesh = cam_from_world * item.world_from_mesh;
    const Eigen::Matrix3f R = cam_from_mesh.linear().cast<float>();
    const Eigen::Vector3f t = cam_from_mesh.translation().cast<float>();
    pc.resize(mesh.positions.size());
    for (std::size_t i = 0; i < pc.size(); ++i) pc[i] = R * mesh.positions[i] + t;
    for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
      const auto& tri = mesh.triangles[k];
      const Eigen::Vector3f& p0 = pc[tri[0]];
      const Eigen::Vector3f& p1 = pc[tri[1]];
      const Eigen::Vector3f& p2 = pc[tri[2]];
      auto outside = [&](auto&& plane) { return plane(p0) < 0 && plane(p1) < 0 && plane(p2) < 0; };
      if (p0.z() < near_ && p1.z() < near_ && p2.z() < near_) continue;
      if (outside([&](const Eigen::Vector3f& p) { return fx * p.x() + left * p.z(); }) ||
          outside([&](const Eigen::Vector3f& p) { return right * p.z() - fx * p.x(); }) ||
          outside([&](const Eigen::Vector3f& p) { return fy * p.y() + top * p.z(); }) ||
          outside([&](const Eigen::Vector3f& p) { return bottom * p.z() - fy * p.y(); })) {
        continue;
      }
      Eigen::Vector3f n = (p1 - p0).cross(p2 - p0);
      const float norm = n.norm();
      if (!(norm > 0)) continue;
      n /= norm;
      const std::uint16_t material_id = mesh.materials[k];
      const Material& material = materials.materials[material_id];
      if (n.dot(p0) > 0) {  // back face
        if (!material.two_sided) continue;
        n = -n;
      }
      const Texture* texture = material.texture >= 0 ? &materials.textures[static_cast<std::size_t>(material.texture)] : nullptr;
      const ClipVertex v[3] = {{p0, mesh.uvs[tri[0]]}, {p1, mesh.uvs[tri[1]]}, {p2, mesh.uvs[tri[2]]}};
      const std::uint8_t label = mesh.labels[k];
      if (p0.z() >= near_ && p1.z() >= near_ && p2.z() >= near_) {
        emit_triangle(v[0], v[1], v[2], n, material, texture, material_id, label);
        continue;
      }
      // Sutherland-Hodgman against the near plane: a triangle becomes 3 or 4 vertices.
      ClipVertex poly[4];
      int count = 0;
      for (int i = 0; i < 3; ++i) {
        const ClipVertex& a = v[i];
        const ClipVertex& b = v[(i + 1) % 3];
        const bool a_in = a.p.z() >= near_, b_in = b.p.z() >= near_;
        if (a_in) poly[count++] = a;
        if (a_in != b_in) {
          const float s = (near_ - a.p.z()) / (b.p.z() - a.p.z());
          poly[count++] = {a.p + s * (b.p - a.p), a.uv + s * (b.uv - a.uv)};
        }
      }
      for (int i = 1; i + 1 < count; ++i) emit_triangle(poly[0], poly[i], poly[i + 1], n, material, texture, material_id, label);
    }
  }
}

void Renderer::emit_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const Eigen::Vector3f& normal,
                             const Material& material, const Texture* texture, std::uint16_t material_id,
                             std::uint8_t label) {
  const ClipVertex* v[3] = {&a, &b, &c};
  double sx[3], sy[3], q[3];
  for (int i = 0; i < 3; ++i) {
    q[i] = 1.0 / v[i]->p.z();
    sx[i] = camera_.fx * v[i]->p.x() * q[i] + camera_.cx - canvas_x0_;
    sy[i] = camera_.fy * v[i]->p.y() * q[i] + camera_.cy - canvas_y0_;
  }
  double area2 = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
  if (!(std::abs(area2) > 1e-9)) return;
  if (area2 < 0) {
    std::swap(v[1], v[2]);
    std::swap(sx[1], sx[2]);
    std::swap(sy[1], sy[2]);
    std::swap(q[1], q[2]);
    area2 = -area2;
  }
  const double min_x = std::min({sx[0], sx[1], sx[2]}), max_x = std::max({sx[0], sx[1], sx[2]});
  const double min_y = std::min({sy[0], sy[1], sy[2]}), max_y = std::max({sy[0], sy[1], sy[2]});
  const int x_lo = static_cast<int>(std::max(0.0, std::ceil(min_x)));
  const int x_hi = static_cast<int>(std::min(static_cast<double>(canvas_w_ - 1), std::floor(max_x)));
  const int y_lo = static_cast<int>(std::max(0.0, std::ceil(min_y)));
  const int y_hi = static_cast<int>(std::min(static_cast<double>(canvas_h_ - 1), std::floor(max_y)));
  if (x_lo > x_hi || y_lo > y_hi) return;

  TriRecord rec;
  for (int i = 0; i < 3; ++i) rec.uv[i] = v[i]->uv;
  rec.normal_cam = normal;
  rec.material = material_id;
  rec.label = label;
  if (texture != nullptr && material.checker_square <= 0) {
    // Texture level from the triangle's texel-to-pixel area ratio.
    const Eigen::Vector2f du = rec.uv[1] - rec.uv[0], dv = rec.uv[2] - rec.uv[0];
    const double uv_area = std::abs(static_cast<double>(du.x()) * dv.y() - static_cast<double>(du.y()) * dv.x()) *
                           texture->width() * texture->height();
    const double lambda = 0.5 * std::log2(std::max(uv_area / area2, 1e-12));
    rec.mip = static_cast<std::uint8_t>(std::clamp(static_cast<int>(std::floor(lambda + 0.25)), 0, texture->levels() - 1));
  }
  if (material.checker_square > 0) {
    Eigen::Matrix3d E;
    E << (v[1]->p - v[0]->p).cast<double>(), (v[2]->p - v[0]->p).cast<double>(), normal.cast<double>();
    Eigen::Matrix<double, 2, 3> D;
    D << (rec.uv[1] - rec.uv[0]).cast<double>(), (rec.uv[2] - rec.uv[0]).cast<double>(), Eigen::Vector2d::Zero();
    const Eigen::Matrix<double, 2, 3> M = D * E.inverse();
    rec.uv_from_point = M.cast<float>();
    rec.uv_offset = (rec.uv[0].cast<double>() - M * v[0]->p.cast<double>()).cast<float>();
    rec.plane_d = normal.dot(v[0]->p);
  }
  const auto id = static_cast<std::int32_t>(records_.size());
  records_.push_back(rec);

  // Edge functions w_i = A_i x + B_i y + C_i of the edge opposite vertex i; sum = area2.
  double A[3], B[3], C[3], eps[3];
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    A[i] = -(sy[k] - sy[j]);
    B[i] = sx[k] - sx[j];
    C[i] = -(sx[k] - sx[j]) * sy[j] + (sy[k] - sy[j]) * sx[j];
    eps[i] = 1e-4 * (std::abs(A[i]) + std::abs(B[i]));  // closes hairline gaps between neighbours
  }
  const double inv_area = 1.0 / area2;
  for (int y = y_lo; y <= y_hi; ++y) {
    double lo = x_lo, hi = x_hi;
    double r[3];
    bool empty = false;
    for (int i = 0; i < 3; ++i) {
      r[i] = B[i] * y + C[i];
      const double bound = (-r[i] - eps[i]);
      if (A[i] > 0) {
        lo = std::max(lo, std::ceil(bound / A[i]));
      } else if (A[i] < 0) {
        hi = std::min(hi, std::floor(bound / A[i]));
      } else if (bound > 0) {
        empty = true;
      }
    }
    if (empty || lo > hi) continue;
    const std::size_t row = static_cast<std::size_t>(y) * canvas_w_;
    for (int x = static_cast<int>(lo); x <= static_cast<int>(hi); ++x) {
      const double w0 = std::max(0.0, A[0] * x + r[0]);
      const double w1 = std::max(0.0, A[1] * x + r[1]);
      const double w2 = std::max(0.0, A[2] * x + r[2]);
      const double qw = w0 * q[0] + w1 * q[1] + w2 * q[2];
      const auto inv_z = static_cast<float>(qw * inv_area);
      const std::size_t idx = row + static_cast<std::size_t>(x);
      if (inv_z > inv_depth_[idx] && qw > 0) {
        inv_depth_[idx] = inv_z;
        tri_id_[idx] = id;
        bary1_[idx] = static_cast<float>(w1 * q[1] / qw);
        bary2_[idx] = static_cast<float>(w2 * q[2] / qw);
      }
    }
  }
}

void Renderer::resolve(const MaterialLibrary& materials, const Lighting& lighting, const Pose& world_from_cam,
                       RenderBuffers& out) const {
  const int w = camera_.width, h = camera_.height;
  out.depth.create(h, w, CV_32F);
  out.labels.create(h, w, CV_8U);
  out.radiance.create(h, w, CV_32FC3);
  out.ir.create(h, w, CV_32F);
  out.cos_incidence.create(h, w, CV_32F);
  const Pose cam_from_world = world_from_cam.inverse();
  std::vector<Eigen::Vector3f> lights;
  std::vector<float> intensity, cutoff;
  std::vector<Eigen::Vector3f> spot;
  for (const PointLight& l : lighting.lights) {
    lights.push_back((cam_from_world * l.position_world).cast<float>());
    intensity.push_back(l.intensity);
    spot.push_back((cam_from_world.linear() * l.direction_world).cast<float>());
    cutoff.push_back(l.cos_cutoff);
  }
  const bool distorted = !output_to_canvas_.empty();
  const auto fx = static_cast<float>(camera_.fx), fy = static_cast<float>(camera_.fy);
  const auto cx = static_cast<float>(camera_.cx), cy = static_cast<float>(camera_.cy);
  for (int v = 0; v < h; ++v) {
    float* depth = out.depth.ptr<float>(v);
    std::uint8_t* label = out.labels.ptr<std::uint8_t>(v);
    float* rad = out.radiance.ptr<float>(v);
    float* ir = out.ir.ptr<float>(v);
    float* cosine = out.cos_incidence.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const std::size_t o = static_cast<std::size_t>(v) * w + u;
      const std::int32_t c = distorted ? output_to_canvas_[o] : static_cast<std::int32_t>(o);
      const std::int32_t tri = c >= 0 ? tri_id_[static_cast<std::size_t>(c)] : -1;
      if (tri < 0) {
        depth[u] = 0, label[u] = 0, ir[u] = 0, cosine[u] = 0;
        rad[3 * u] = rad[3 * u + 1] = rad[3 * u + 2] = 0;
        continue;
      }
      const auto ci = static_cast<std::size_t>(c);
      const TriRecord& rec = records_[static_cast<std::size_t>(tri)];
      const Material& m = materials.materials[rec.material];
      const float z = 1.0f / inv_depth_[ci];
      const Eigen::Vector2f ray = distorted ? output_rays_[o] : Eigen::Vector2f((static_cast<float>(u) - cx) / fx,
                                                                                (static_cast<float>(v) - cy) / fy);
      const Eigen::Vector3f p(ray.x() * z, ray.y() * z, z);
      const float b1 = bary1_[ci], b2 = bary2_[ci], b0 = 1.0f - b1 - b2;
      const Eigen::Vector2f uv = b0 * rec.uv[0] + b1 * rec.uv[1] + b2 * rec.uv[2];
      float albedo[3] = {1.0f, 1.0f, 1.0f};
      float texture_luminance = 1.0f;
      if (m.checker_square > 0) {
        // Exact pixel coverage of the squares: 64 n-rooks samples over the pixel, each
        // ray intersected with the board plane (sharp, unbiased corners for calibration).
        constexpr int k = 8, n = k * k;
        float sum = 0.0f;
        for (int i = 0; i < k; ++i) {
          for (int j = 0; j < k; ++j) {
            const float du = (static_cast<float>(i * k + j) + 0.5f) / n - 0.5f;
            const float dv = (static_cast<float>(j * k + i) + 0.5f) / n - 0.5f;
            const Eigen::Vector3f dir(ray.x() + du / fx, ray.y() + dv / fy, 1.0f);
            const Eigen::Vector3f q = dir * (rec.plane_d / rec.normal_cam.dot(dir));
            const Eigen::Vector2f b = rec.uv_from_point * q + rec.uv_offset;
            sum += checker_albedo(m, b.x(), b.y());
          }
        }
        albedo[0] = albedo[1] = albedo[2] = texture_luminance = sum / n;
      } else if (m.texture >= 0) {
        materials.textures[static_cast<std::size_t>(m.texture)].sample(uv.x(), uv.y(), rec.mip, albedo);
        texture_luminance = luminance(albedo);
      }
      const float r = p.norm();
      const float cos_theta = std::min(1.0f, std::abs(rec.normal_cam.dot(p)) / r);
      depth[u] = z;
      label[u] = rec.label;
      cosine[u] = cos_theta;
      // Active IR: the illuminator sits at the optical centre, so cos(theta) / r^2.
      ir[u] = m.ir_albedo * (0.55f + 0.45f * texture_luminance) * cos_theta / (r * r);
      float irradiance = lighting.ambient;
      if (m.emission > 0) {
        irradiance = m.emission * lighting.emission_scale;
      } else {
        for (std::size_t k = 0; k < lights.size(); ++k) {
          const Eigen::Vector3f d = lights[k] - p;
          const float d2 = d.squaredNorm();
          const float inv_d = 1.0f / std::sqrt(d2);
          const float lambert = rec.normal_cam.dot(d) * inv_d;
          if (lambert <= 0) continue;
          float cone = 1.0f;
          if (cutoff[k] > -1.0f) {
            const float cos_off_axis = -spot[k].dot(d) * inv_d;
            cone = std::clamp((cos_off_axis - cutoff[k]) * 3.0f / (1.0f - cutoff[k]), 0.0f, 1.0f);
          }
          irradiance += intensity[k] * cone * lambert / std::max(d2, 0.25f);
        }
      }
      for (int k = 0; k < 3; ++k) rad[3 * u + k] = albedo[k] * m.tint[k] * irradiance;
    }
  }
}

}  // namespace orslam::sim
