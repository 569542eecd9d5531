#include "bow/training_images.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <random>

#include <fmt/format.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace orslam::bow {

void OrbOptions::validate() const {
  if (features < 1) throw ConfigError(fmt::format("ORB: features must be positive, got {}", features));
  if (levels < 1) throw ConfigError(fmt::format("ORB: levels must be positive, got {}", levels));
  if (!(scale_factor > 1.0f)) throw ConfigError(fmt::format("ORB: scale factor must exceed 1, got {}", scale_factor));
}

void AugmentOptions::validate() const {
  if (views < 0) throw ConfigError(fmt::format("augment: views must be >= 0, got {}", views));
  if (width < 32 || height < 32) throw ConfigError(fmt::format("augment: view size {}x{} too small", width, height));
  if (!(min_scale > 0.0 && min_scale <= max_scale)) {
    throw ConfigError(fmt::format("augment: need 0 < min_scale <= max_scale, got {} {}", min_scale, max_scale));
  }
  if (!(min_gain > 0.0 && min_gain <= max_gain)) {
    throw ConfigError(fmt::format("augment: need 0 < min_gain <= max_gain, got {} {}", min_gain, max_gain));
  }
  if (max_rotation_deg < 0.0 || max_tilt < 0.0 || max_tilt >= 0.5 || max_blur_sigma < 0.0 || max_noise_sigma < 0.0 ||
      max_bias < 0.0) {
    throw ConfigError("augment: rotation, tilt (< 0.5), blur, noise and bias limits must be >= 0");
  }
}

std::vector<std::filesystem::path> list_images(const std::filesystem::path& folder) {
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) throw InputError(folder, "not a folder");
  std::vector<std::filesystem::path> paths;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".pgm" || ext == ".ppm") {
      paths.push_back(entry.path());
    }
  }
  if (paths.empty()) throw InputError(folder, "no image files (.png .jpg .jpeg .bmp .pgm .ppm) in folder");
  std::sort(paths.begin(), paths.end());
  return paths;
}

std::vector<std::filesystem::path> evenly_spaced(const std::vector<std::filesystem::path>& paths,
                                                 std::size_t max_count) {
  if (max_count == 0 || paths.size() <= max_count) return paths;
  std::vector<std::filesystem::path> out;
  for (std::size_t i = 0; i < max_count; ++i) out.push_back(paths[i * paths.size() / max_count]);
  return out;
}

namespace {

// Hand-made uniform draws: std::uniform_real_distribution differs between libraries.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }

 private:
  std::mt19937_64 engine_;
};

// Homography taking the source image into a view: fit, then scale and rotate
// about the view centre, shift, and tilt by moving the view corners.
cv::Mat view_from_image(const cv::Size& image, const cv::Size& view, double scale, double rotation_rad,
                        double shift_x, double shift_y, const std::array<cv::Point2f, 4>& corner_jitter) {
  const double fit = std::min(static_cast<double>(view.width) / image.width,
                              static_cast<double>(view.height) / image.height);
  const double s = fit * scale;
  const double c = std::cos(rotation_rad) * s;
  const double n = std::sin(rotation_rad) * s;
  const double cx = 0.5 * image.width;
  const double cy = 0.5 * image.height;
  const double vx = 0.5 * view.width + shift_x;
  const double vy = 0.5 * view.height + shift_y;
  // Similarity: image centre -> view centre (+shift).
  const cv::Matx33d similarity(c, -n, vx - c * cx + n * cy,  //
                               n, c, vy - n * cx - c * cy,   //
                               0, 0, 1);
  const std::array<cv::Point2f, 4> view_corners{
      cv::Point2f(0, 0), cv::Point2f(static_cast<float>(view.width), 0),
      cv::Point2f(static_cast<float>(view.width), static_cast<float>(view.height)),
      cv::Point2f(0, static_cast<float>(view.height))};
  std::array<cv::Point2f, 4> tilted;
  for (std::size_t i = 0; i < 4; ++i) tilted[i] = view_corners[i] + corner_jitter[i];
  const cv::Mat tilt = cv::getPerspectiveTransform(view_corners.data(), tilted.data());
  return tilt * cv::Mat(similarity);
}

}  // namespace

std::vector<cv::Mat> augmented_views(const cv::Mat& gray, const AugmentOptions& options, std::uint64_t seed) {
  options.validate();
  if (gray.empty() || gray.type() != CV_8UC1) throw Error("augmented_views: expected a non-empty CV_8UC1 image");
  const cv::Size view(options.width, options.height);
  const std::array<cv::Point2f, 4> no_jitter{};
  std::vector<cv::Mat> views;
  cv::Mat fitted;
  cv::warpPerspective(gray, fitted, view_from_image(gray.size(), view, 1.0, 0.0, 0.0, 0.0, no_jitter), view,
                      cv::INTER_AREA, cv::BORDER_REFLECT_101);
  views.push_back(fitted);

  Uniform uniform(seed);
  cv::RNG noise_rng(seed ^ 0x5bd1e995ull);
  for (int v = 0; v < options.views; ++v) {
    // Zoom drawn log-uniformly, so that zooming in and out are equally likely.
    const double scale = std::exp(uniform(std::log(options.min_scale), std::log(options.max_scale)));
    const double rotation = uniform(-options.max_rotation_deg, options.max_rotation_deg) * std::numbers::pi / 180.0;
    const double shift_x = uniform(-0.5, 0.5) * view.width * std::max(0.0, scale - 0.5);
    const double shift_y = uniform(-0.5, 0.5) * view.height * std::max(0.0, scale - 0.5);
    std::array<cv::Point2f, 4> jitter;
    for (auto& j : jitter) {
      j.x = static_cast<float>(uniform(-options.max_tilt, options.max_tilt) * view.width);
      j.y = static_cast<float>(uniform(-options.max_tilt, options.max_tilt) * view.height);
    }
    const double blur = uniform(0.0, options.max_blur_sigma);
    const double noise = uniform(0.0, options.max_noise_sigma);
    const double gain = uniform(options.min_gain, options.max_gain);
    const double bias = uniform(-options.max_bias, options.max_bias);

    cv::Mat warped;
    cv::warpPerspective(gray, warped, view_from_image(gray.size(), view, scale, rotation, shift_x, shift_y, jitter),
                        view, scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
    if (blur > 0.3) cv::GaussianBlur(warped, warped, cv::Size(), blur);
    cv::Mat pixels;
    warped.convertTo(pixels, CV_32F, gain, bias);
    if (noise > 0.0) {
      cv::Mat n(pixels.size(), CV_32F);
      noise_rng.fill(n, cv::RNG::NORMAL, 0.0, noise);
      pixels += n;
    }
    cv::Mat out;
    pixels.convertTo(out, CV_8U);  // saturating
    views.push_back(out);
  }
  return views;
}

cv::Mat orb_descriptors(const cv::Mat& gray, const OrbOptions& options) {
  options.validate();
  if (gray.empty() || gray.type() != CV_8UC1) throw Error("orb_descriptors: expected a non-empty CV_8UC1 image");
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(options.features, options.scale_factor, options.levels);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  orb->detectAndCompute(gray, cv::noArray(), keypoints, descriptors);
  return descriptors;
}

}  // namespace orslam::bow
