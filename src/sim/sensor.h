#pragma once
// Sensor models of an Azure Kinect-like RGB-D-IR camera, applied to the
// renderer's noise-free buffers. Noise is a hash of (key, pixel), so images are
// reproducible bit for bit.
#include <cstdint>

#include <opencv2/core.hpp>

namespace orslam::sim {

struct SensorModel {
  bool noise = true;  // false: ideal images (quantization only)
  // Colour: linear signal s = exposure * radiance, sigma^2 = shot * s + read^2, then gain and gamma 2.2.
  double exposure = 1.0;
  double gain = 1.0;
  double shot_noise = 1.0 / 2500.0;
  double read_noise = 0.002;
  // Depth (metres): sigma(z) = sigma0 + k z^2 (Kinect-like axial noise), valid range, holes.
  double depth_sigma0 = 0.0015;
  double depth_sigma_k = 0.0012;
  double depth_min = 0.25;
  double depth_max = 6.0;
  double grazing_cos = 0.12;      // no return below this cos(theta); ramped holes up to twice it
  double edge_jump = 0.04;        // depth step (m, grows with z) that makes an edge hole
  double edge_hole_probability = 0.7;
  double dropout = 0.002;         // random missing pixels
  // IR (counts): I = ir_gain * albedo * cos / r^2, sigma^2 = ir_shot * I + ir_read^2.
  double ir_gain = 6000.0;
  double ir_shot = 1.0;
  double ir_read = 6.0;

  void validate() const;
};

// radiance CV_32FC3 (linear RGB) -> CV_8UC3 BGR.
cv::Mat make_color_image(const cv::Mat& radiance, const SensorModel& model, std::uint64_t key);
// depth CV_32F metres (0 = none), cos_incidence CV_32F -> CV_16U millimetres (0 = hole).
cv::Mat make_depth_image(const cv::Mat& depth, const cv::Mat& cos_incidence, const SensorModel& model,
                         std::uint64_t key);
// clean IR CV_32F -> CV_16U counts.
cv::Mat make_ir_image(const cv::Mat& ir, const SensorModel& model, std::uint64_t key);

}  // namespace orslam::sim
