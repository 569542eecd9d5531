#include "features/orb_extractor.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "features/quadtree.h"

namespace orslam::features {
namespace {

constexpr int kHalfPatch = 15;      // ORB patch 31 x 31
constexpr int kEdgeThreshold = 19;  // ORB-SLAM's EDGE_THRESHOLD: descriptors need this border
constexpr int kFastBorder = kEdgeThreshold - 3;

// Intensity-centroid orientation (Rublee et al. 2011, eq. 2-3) on a circular patch.
float ic_angle(const cv::Mat& image, cv::Point2f pt, const std::vector<int>& umax) {
  int m01 = 0, m10 = 0;
  const std::uint8_t* center = &image.at<std::uint8_t>(cvRound(pt.y), cvRound(pt.x));
  for (int u = -kHalfPatch; u <= kHalfPatch; ++u) m10 += u * center[u];
  const int step = static_cast<int>(image.step1());
  for (int v = 1; v <= kHalfPatch; ++v) {
    int v_sum = 0;
    const int d = umax[static_cast<std::size_t>(v)];
    for (int u = -d; u <= d; ++u) {
      const int plus = center[u + v * step], minus = center[u - v * step];
      v_sum += plus - minus;
      m10 += u * (plus + minus);
    }
    m01 += v * v_sum;
  }
  return cv::fastAtan2(static_cast<float>(m01), static_cast<float>(m10));
}

}  // namespace

// FAST at the strong threshold over the whole image first, then at the weak one only
// in the empty cells: the weak threshold over the whole image costs ~1.6x as much on
// textured scenes. Each weak cell is searched with a 4-pixel margin (FAST skips 3) so
// that its corners' non-maximum suppression sees the same neighbours as on the whole
// image; only corners inside the cell are kept.
std::vector<cv::KeyPoint> detect_cell_corners(const cv::Mat& image, const OrbOptions& options) {
  const int cols = std::max(1, image.cols / options.cell_size), rows = std::max(1, image.rows / options.cell_size);
  // Cell (cx, cy) holds the pixels with x * cols / width == cx (and likewise for y).
  const auto begin_x = [&](int cx) { return (cx * image.cols + cols - 1) / cols; };
  const auto begin_y = [&](int cy) { return (cy * image.rows + rows - 1) / rows; };
  std::vector<cv::KeyPoint> corners;
  cv::FAST(image, corners, options.fast_threshold, true);
  std::vector<char> strong(static_cast<std::size_t>(cols * rows), 0);
  for (const auto& kp : corners) {
    const int cx = std::min(cols - 1, static_cast<int>(kp.pt.x) * cols / image.cols);
    const int cy = std::min(rows - 1, static_cast<int>(kp.pt.y) * rows / image.rows);
    strong[static_cast<std::size_t>(cy * cols + cx)] = 1;
  }
  if (options.min_fast_threshold >= options.fast_threshold) return corners;
  const std::size_t strong_count = corners.size();
  constexpr int kMargin = 4;
  std::vector<cv::KeyPoint> weak;
  for (int cy = 0; cy < rows; ++cy) {
    for (int cx = 0; cx < cols; ++cx) {
      if (strong[static_cast<std::size_t>(cy * cols + cx)]) continue;
      const int x0 = begin_x(cx), x1 = begin_x(cx + 1), y0 = begin_y(cy), y1 = begin_y(cy + 1);
      const cv::Rect search = cv::Rect(x0 - kMargin, y0 - kMargin, x1 - x0 + 2 * kMargin, y1 - y0 + 2 * kMargin) &
                              cv::Rect(0, 0, image.cols, image.rows);
      weak.clear();
      cv::FAST(image(search), weak, options.min_fast_threshold, true);
      for (cv::KeyPoint kp : weak) {
        kp.pt.x += static_cast<float>(search.x);
        kp.pt.y += static_cast<float>(search.y);
        if (kp.pt.x >= x0 && kp.pt.x < x1 && kp.pt.y >= y0 && kp.pt.y < y1) corners.push_back(kp);
      }
    }
  }
  // Raster order, as one FAST pass gives them: the quadtree's choice among equals depends on it.
  // The strong pass is in raster order already; only the few weak corners need sorting
  // (sorting all of them took 5% of the tracking time; the extraction now runs 4% fewer
  // instructions, same keypoints).
  const auto raster = [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
    return a.pt.y < b.pt.y || (a.pt.y == b.pt.y && a.pt.x < b.pt.x);
  };
  const auto weak_begin = corners.begin() + static_cast<std::ptrdiff_t>(strong_count);
  std::sort(weak_begin, corners.end(), raster);
  if (std::is_sorted(corners.begin(), weak_begin, raster)) {
    std::inplace_merge(corners.begin(), weak_begin, corners.end(), raster);
  } else {
    std::sort(corners.begin(), corners.end(), raster);
  }
  return corners;
}

void OrbOptions::validate() const {
  if (features_at_vga < 50) throw ConfigError(fmt::format("orb.features_at_vga must be >= 50 (got {})", features_at_vga));
  if (levels < 1 || levels > 16) throw ConfigError(fmt::format("orb.levels must be in [1, 16] (got {})", levels));
  if (!(scale_factor > 1.0 && scale_factor < 2.0)) {
    throw ConfigError(fmt::format("orb.scale_factor must be in (1, 2) (got {})", scale_factor));
  }
  if (min_fast_threshold < 1 || fast_threshold < min_fast_threshold) {
    throw ConfigError("orb: need 1 <= min_fast_threshold <= fast_threshold");
  }
  if (cell_size < 10) throw ConfigError("orb.cell_size must be >= 10");
}

int OrbOptions::features_for(int width, int height) const {
  const double area = static_cast<double>(width) * static_cast<double>(height) / (640.0 * 480.0);
  return static_cast<int>(std::lround(features_at_vga * std::max(1.0, area)));
}

OrbExtractor::OrbExtractor(const OrbOptions& options) : options_(options) {
  options_.validate();
  for (int l = 0; l < options_.levels; ++l) {
    const double s = std::pow(options_.scale_factor, l);
    scales_.push_back(s);
    sigma2_.push_back(s * s);
    inv_sigma2_.push_back(1.0 / (s * s));
  }
  // Circle bounds of the orientation patch (as in OpenCV/ORB-SLAM).
  umax_.assign(kHalfPatch + 1, 0);
  const int vmax = static_cast<int>(std::floor(kHalfPatch * std::sqrt(2.0) / 2 + 1));
  const int vmin = static_cast<int>(std::ceil(kHalfPatch * std::sqrt(2.0) / 2));
  for (int v = 0; v <= vmax; ++v) {
    umax_[static_cast<std::size_t>(v)] = static_cast<int>(std::lround(std::sqrt(kHalfPatch * kHalfPatch - v * v)));
  }
  for (int v = kHalfPatch, v0 = 0; v >= vmin; --v) {
    while (umax_[static_cast<std::size_t>(v0)] == umax_[static_cast<std::size_t>(v0 + 1)]) ++v0;
    umax_[static_cast<std::size_t>(v)] = v0;
    ++v0;
  }
}

OrbFeatures OrbExtractor::extract(const cv::Mat& gray) const {
  if (gray.empty() || gray.type() != CV_8UC1) throw DegenerateInputError("ORB extraction needs a non-empty CV_8UC1 image");
  const int levels = options_.levels;
  const int total = options_.features_for(gray.cols, gray.rows);
  // Features per level in geometric progression over the level areas (ORB-SLAM).
  std::vector<int> per_level(static_cast<std::size_t>(levels));
  const double factor = 1.0 / options_.scale_factor;
  double n = total * (1.0 - factor) / (1.0 - std::pow(factor, levels));
  int sum = 0;
  for (int l = 0; l + 1 < levels; ++l) {
    per_level[static_cast<std::size_t>(l)] = static_cast<int>(std::lround(n));
    sum += per_level[static_cast<std::size_t>(l)];
    n *= factor;
  }
  per_level[static_cast<std::size_t>(levels - 1)] = std::max(total - sum, 0);

  cv::Ptr<cv::ORB> orb = cv::ORB::create(total, static_cast<float>(options_.scale_factor), 1, kEdgeThreshold, 0, 2,
                                         cv::ORB::HARRIS_SCORE, 2 * kHalfPatch + 1, options_.fast_threshold);
  OrbFeatures out;
  std::vector<cv::Mat> level_descriptors;
  cv::Mat level_image = gray;
  const auto too_small = [](cv::Size size) { return size.width < 2 * kEdgeThreshold + 10 || size.height < 2 * kEdgeThreshold + 10; };
  for (int l = 0; l < levels; ++l) {
    if (l == 0 && too_small(gray.size())) break;  // no pixel far enough from the border: no features
    if (l > 0) {
      const double s = scales_[static_cast<std::size_t>(l)];
      const cv::Size size(static_cast<int>(std::lround(gray.cols / s)), static_cast<int>(std::lround(gray.rows / s)));
      if (too_small(size)) break;
      cv::Mat next;
      cv::resize(level_image, next, size, 0, 0, cv::INTER_LINEAR);
      level_image = next;
    }
    const int w = level_image.cols, h = level_image.rows;
    const cv::Rect roi(kFastBorder, kFastBorder, w - 2 * kFastBorder, h - 2 * kFastBorder);
    const std::vector<cv::KeyPoint> fast = detect_cell_corners(level_image(roi), options_);
    std::vector<cv::KeyPoint> candidates;
    candidates.reserve(fast.size());
    const float lo = static_cast<float>(kEdgeThreshold + 1);
    for (auto kp : fast) {
      kp.pt.x += static_cast<float>(kFastBorder);
      kp.pt.y += static_cast<float>(kFastBorder);
      if (kp.pt.x < lo || kp.pt.y < lo || kp.pt.x >= static_cast<float>(w) - lo || kp.pt.y >= static_cast<float>(h) - lo) {
        continue;
      }
      candidates.push_back(kp);
    }
    std::vector<cv::KeyPoint> kept =
        distribute_quadtree(candidates, lo, static_cast<float>(w) - lo, lo, static_cast<float>(h) - lo,
                            per_level[static_cast<std::size_t>(l)]);
    if (kept.empty()) continue;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      kept[i].angle = ic_angle(level_image, kept[i].pt, umax_);
      kept[i].octave = 0;
    }
    cv::Mat desc;
    orb->compute(level_image, kept, desc);
    // cv::ORB drops keypoints it cannot describe; `kept` and the rows of desc stay aligned.
    // To full-image pixels: cv::resize maps pixel centres, x_0 = (x_l + 0.5) W_0 / W_l - 0.5
    // (composed over the chained levels), with each level's rounded size; pt * 1.2^l put
    // coarse levels' keypoints up to 2 px up and left of their corner.
    const double s = scales_[static_cast<std::size_t>(l)];
    const double sx = static_cast<double>(gray.cols) / w, sy = static_cast<double>(gray.rows) / h;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      cv::KeyPoint kp = kept[i];
      kp.octave = l;
      kp.pt.x = static_cast<float>((kp.pt.x + 0.5) * sx - 0.5);
      kp.pt.y = static_cast<float>((kp.pt.y + 0.5) * sy - 0.5);
      kp.size = static_cast<float>((2 * kHalfPatch + 1) * s);
      out.keypoints.push_back(kp);
    }
    if (!kept.empty()) level_descriptors.push_back(desc);
  }
  if (level_descriptors.empty()) {
    out.descriptors = cv::Mat(0, 32, CV_8U);
  } else {
    cv::vconcat(level_descriptors, out.descriptors);
  }
  return out;
}

}  // namespace orslam::features
