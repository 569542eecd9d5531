#include "sim/sensor.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "sim/random.h"

namespace orslam::sim {
namespace {

// 8-bit sRGB-like encoding of a linear value, through a 4096-entry table.
struct GammaTable {
  std::array<std::uint8_t, 4097> values{};
  GammaTable() {
    for (std::size_t i = 0; i < values.size(); ++i) {
      values[i] = static_cast<std::uint8_t>(std::lround(255.0 * std::pow(static_cast<double>(i) / 4096.0, 1.0 / 2.2)));
    }
  }
  std::uint8_t encode(float linear) const {
    const float x = std::clamp(linear, 0.0f, 1.0f) * 4096.0f;
    return values[static_cast<std::size_t>(x + 0.5f)];
  }
};

}  // namespace

void SensorModel::validate() const {
  if (!(exposure > 0) || !(gain > 0)) throw ConfigError("sensor: exposure and gain must be > 0");
  if (shot_noise < 0 || read_noise < 0 || ir_shot < 0 || ir_read < 0) throw ConfigError("sensor: noise levels must be >= 0");
  if (depth_sigma0 < 0 || depth_sigma_k < 0) throw ConfigError("sensor: depth noise must be >= 0");
  if (!(depth_min > 0) || !(depth_max > depth_min)) throw ConfigError("sensor: need 0 < depth_min < depth_max");
  if (depth_max > 65.0) throw ConfigError("sensor: depth_max must be <= 65 m (uint16 millimetres)");
  if (grazing_cos < 0 || grazing_cos >= 0.5) throw ConfigError("sensor: grazing_cos must be in [0, 0.5)");
  if (dropout < 0 || dropout > 1 || edge_hole_probability < 0 || edge_hole_probability > 1) {
    throw ConfigError("sensor: probabilities must be in [0, 1]");
  }
  if (!(ir_gain > 0)) throw ConfigError("sensor: ir_gain must be > 0");
  if (!(edge_jump >= 0)) throw ConfigError("sensor: edge_jump must be >= 0");  // negative: every pixel an edge
}

cv::Mat make_color_image(const cv::Mat& radiance, const SensorModel& model, std::uint64_t key) {
  static const GammaTable gamma;
  cv::Mat out(radiance.size(), CV_8UC3);
  const auto exposure = static_cast<float>(model.exposure), gain = static_cast<float>(model.gain);
  const auto shot = static_cast<float>(model.shot_noise), read2 = static_cast<float>(model.read_noise * model.read_noise);
  std::uint64_t i = 0;
  for (int y = 0; y < radiance.rows; ++y) {
    const float* in = radiance.ptr<float>(y);
    auto* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < radiance.cols; ++x) {
      for (int c = 0; c < 3; ++c, ++i) {
        float s = exposure * in[3 * x + c];
        if (model.noise) s += std::sqrt(shot * std::max(s, 0.0f) + read2) * hash_gaussian(key, i);
        o[x][2 - c] = gamma.encode(gain * s);  // RGB -> BGR
      }
    }
  }
  return out;
}

cv::Mat make_depth_image(const cv::Mat& depth, const cv::Mat& cos_incidence, const SensorModel& model,
                         std::uint64_t key) {
  cv::Mat out(depth.size(), CV_16U, cv::Scalar(0));
  const int w = depth.cols, h = depth.rows;
  for (int y = 0; y < h; ++y) {
    const float* d = depth.ptr<float>(y);
    const float* cosine = cos_incidence.ptr<float>(y);
    auto* o = out.ptr<std::uint16_t>(y);
    for (int x = 0; x < w; ++x) {
      const float z = d[x];
      if (!(z >= model.depth_min && z <= model.depth_max)) continue;
      const std::uint64_t idx = static_cast<std::uint64_t>(y) * w + x;
      if (model.noise) {
        const float u = hash_uniform(key, 4 * idx);
        if (u < model.dropout) continue;
        // Grazing incidence: certain loss below grazing_cos, ramping to none at twice it.
        const float g = static_cast<float>(model.grazing_cos);
        if (cosine[x] < g || (cosine[x] < 2 * g && hash_uniform(key, 4 * idx + 1) < (2 * g - cosine[x]) / g)) continue;
        // Depth edges (flying pixels/shadows): a neighbour much nearer or farther, or missing.
        const float jump = static_cast<float>(model.edge_jump) * (1.0f + z);
        bool edge = false;
        const int nx[4] = {x - 1, x + 1, x, x};
        const int ny[4] = {y, y, y - 1, y + 1};
        for (int k = 0; k < 4 && !edge; ++k) {
          if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
          const float zn = depth.at<float>(ny[k], nx[k]);
          edge = zn <= 0 || std::abs(zn - z) > jump;
        }
        if (edge && hash_uniform(key, 4 * idx + 2) < model.edge_hole_probability) continue;
        const double sigma = model.depth_sigma0 + model.depth_sigma_k * z * z;
        const double noisy = z + sigma * hash_gaussian(key, 4 * idx + 3);
        o[x] = static_cast<std::uint16_t>(std::clamp(std::lround(noisy * 1000.0), 1L, 65535L));
      } else {
        o[x] = static_cast<std::uint16_t>(std::clamp(std::lround(static_cast<double>(z) * 1000.0), 1L, 65535L));
      }
    }
  }
  return out;
}

cv::Mat make_ir_image(const cv::Mat& ir, const SensorModel& model, std::uint64_t key) {
  cv::Mat out(ir.size(), CV_16U);
  const auto gain = static_cast<float>(model.ir_gain), shot = static_cast<float>(model.ir_shot);
  const auto read2 = static_cast<float>(model.ir_read * model.ir_read);
  std::uint64_t i = 0;
  for (int y = 0; y < ir.rows; ++y) {
    const float* in = ir.ptr<float>(y);
    auto* o = out.ptr<std::uint16_t>(y);
    for (int x = 0; x < ir.cols; ++x, ++i) {
      float v = gain * in[x];
      if (model.noise) v += std::sqrt(shot * v + read2) * hash_gaussian(key, i);
      o[x] = static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, 65535L));
    }
  }
  return out;
}

}  // namespace orslam::sim
