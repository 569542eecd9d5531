#pragma once
// orslam's CPU rasterizer. One pass rasterizes every triangle into a G-buffer
// (inverse depth z-buffer, triangle id, perspective-correct barycentrics); a
// resolve pass then derives depth, labels, colour radiance and active IR from the
// same G-buffer, so all images of a frame agree exactly, pixel for pixel.
// Pixel centres are at integer coordinates (OpenCV convention).
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/se3.h"
#include "sim/mesh.h"
#include "sim/texture.h"

namespace orslam::sim {

struct Material {
  int texture = -1;                                // index into MaterialLibrary::textures, -1 = plain tint
  Eigen::Vector3f tint = Eigen::Vector3f::Ones();  // multiplies the texture (linear RGB)
  float ir_albedo = 0.5f;                          // reflectance at the IR illuminator's wavelength
  float emission = 0.0f;                           // > 0: light source, radiance = tint * emission
  bool two_sided = false;                          // thin sheets (drapes, boards) seen from both sides
  // Checkerboard in board coordinates (uv = board x, y in metres): inner corners
  // checker_cols x checker_rows, origin at the first inner corner.
  float checker_square = 0.0f;
  int checker_cols = 0;
  int checker_rows = 0;
};

struct MaterialLibrary {
  std::vector<Texture> textures;
  std::vector<Material> materials;
  int add_texture(const cv::Mat& bgr);
  int add(const Material& material);
};

struct PointLight {
  Eigen::Vector3d position_world;
  float intensity = 1.0f;
  // Spot lights (the surgical light): unit direction (world) and the cosine of the
  // cone's half angle; the light fades over the outer third of the cone. -1 = omni.
  Eigen::Vector3d direction_world = Eigen::Vector3d::Zero();
  float cos_cutoff = -1.0f;
};

struct Lighting {
  std::vector<PointLight> lights;
  float ambient = 0.2f;
  float emission_scale = 1.0f;  // dims light sources' own radiance with the room light
};

struct DrawItem {
  const Mesh* mesh = nullptr;
  Pose world_from_mesh = Pose::Identity();
};

// Noise-free buffers of one view.
struct RenderBuffers {
  cv::Mat depth;          // CV_32F, z in metres, 0 where nothing was hit
  cv::Mat labels;         // CV_8U
  cv::Mat radiance;       // CV_32FC3, linear RGB reaching the colour sensor
  cv::Mat ir;             // CV_32F, albedo_ir * cos(theta) / r^2 (active illumination from the camera)
  cv::Mat cos_incidence;  // CV_32F, |cos| of the angle between the view ray and the surface normal
};

class Renderer {
 public:
  // Images of camera's size; with lens distortion the ideal pinhole is rasterized
  // over the distorted image's footprint and looked up per output pixel.
  explicit Renderer(const PinholeCamera& camera, float near_plane = 0.05f);

  void render(const std::vector<DrawItem>& items, const MaterialLibrary& materials, const Lighting& lighting,
              const Pose& world_from_cam, RenderBuffers& out);

  const PinholeCamera& camera() const { return camera_; }

 private:
  struct TriRecord {
    Eigen::Vector2f uv[3];
    Eigen::Vector3f normal_cam;  // unit, facing the camera
    std::uint16_t material = 0;
    std::uint8_t label = 0;
    std::uint8_t mip = 0;
    // Checkerboards only: texture coordinates as an affine function of the camera-frame
    // point on the triangle's plane n . p = plane_d, for exact per-pixel coverage.
    Eigen::Matrix<float, 2, 3> uv_from_point = Eigen::Matrix<float, 2, 3>::Zero();
    Eigen::Vector2f uv_offset = Eigen::Vector2f::Zero();
    float plane_d = 0.0f;
  };
  struct ClipVertex {
    Eigen::Vector3f p;
    Eigen::Vector2f uv;
  };

  void rasterize(const std::vector<DrawItem>& items, const MaterialLibrary& materials, const Pose& world_from_cam);
  void emit_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const Eigen::Vector3f& normal,
                     const Material& material, const Texture* texture, std::uint16_t material_id,
                     std::uint8_t label);
  void resolve(const MaterialLibrary& materials, const Lighting& lighting, const Pose& world_from_cam,
               RenderBuffers& out) const;

  PinholeCamera camera_;
  float near_;
  // Canvas: the ideal pinhole image region rasterized, offset from ideal pixel coordinates.
  int canvas_w_ = 0, canvas_h_ = 0;
  double canvas_x0_ = 0.0, canvas_y0_ = 0.0;
  std::vector<std::int32_t> output_to_canvas_;  // per output pixel (distortion only)
  std::vector<Eigen::Vector2f> output_rays_;    // per output pixel: normalized ideal (x/z, y/z)

  std::vector<float> inv_depth_;
  std::vector<std::int32_t> tri_id_;
  std::vector<float> bary1_, bary2_;
  std::vector<TriRecord> records_;
};

}  // namespace orslam::sim
