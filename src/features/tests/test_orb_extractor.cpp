#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "features/descriptor_matching.h"
#include "features/orb_extractor.h"
#include "features/quadtree.h"

namespace orslam::features {
namespace {

// A textured synthetic image: random grey rectangles and circles, smoothed.
cv::Mat textured_image(int width, int height, unsigned seed) {
  cv::Mat image(height, width, CV_8UC1, cv::Scalar(128));
  cv::RNG rng(seed);
  for (int i = 0; i < width * height / 400; ++i) {
    const cv::Point p(rng.uniform(0, width), rng.uniform(0, height));
    const int r = rng.uniform(2, 14);
    if (i % 2 == 0) {
      cv::rectangle(image, p, p + cv::Point(r, r), cv::Scalar(rng.uniform(0, 255)), cv::FILLED);
    } else {
      cv::circle(image, p, r, cv::Scalar(rng.uniform(0, 255)), cv::FILLED);
    }
  }
  cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8);
  return image;
}

// The definition of detect_cell_corners, computed the slow way: FAST at the weak
// threshold over the whole image, and per cell only the strong corners if it has any.
std::set<std::pair<float, float>> cell_corners_by_definition(const cv::Mat& gray, const OrbOptions& o) {
  std::vector<cv::KeyPoint> all;
  cv::FAST(gray, all, o.min_fast_threshold, true);
  const int cols = gray.cols / o.cell_size, rows = gray.rows / o.cell_size;
  const auto cell_of = [&](const cv::KeyPoint& kp) {
    return std::min(rows - 1, static_cast<int>(kp.pt.y) * rows / gray.rows) * cols +
           std::min(cols - 1, static_cast<int>(kp.pt.x) * cols / gray.cols);
  };
  std::vector<char> strong(static_cast<std::size_t>(cols * rows), 0);
  for (const auto& kp : all) {
    if (kp.response >= static_cast<float>(o.fast_threshold)) strong[static_cast<std::size_t>(cell_of(kp))] = 1;
  }
  std::set<std::pair<float, float>> out;
  for (const auto& kp : all) {
    if (!strong[static_cast<std::size_t>(cell_of(kp))] || kp.response >= static_cast<float>(o.fast_threshold)) {
      out.emplace(kp.pt.x, kp.pt.y);
    }
  }
  return out;
}

TEST(OrbExtractor, CellCornersMatchTheirDefinition) {
  // Texture on the left, a faint one on the right: cells of both kinds.
  cv::Mat gray = textured_image(640, 480, 5);
  cv::Mat right = gray(cv::Rect(320, 0, 320, 480));
  right.convertTo(right, CV_8U, 0.12, 110);
  const OrbOptions o;
  const std::vector<cv::KeyPoint> corners = detect_cell_corners(gray, o);
  std::set<std::pair<float, float>> found;
  for (const auto& kp : corners) found.emplace(kp.pt.x, kp.pt.y);
  const auto expected = cell_corners_by_definition(gray, o);
  EXPECT_EQ(found.size(), corners.size());  // no corner twice
  EXPECT_EQ(found, expected);
  int weak = 0;
  for (const auto& kp : corners) weak += kp.response < static_cast<float>(o.fast_threshold) ? 1 : 0;
  EXPECT_GT(weak, 50);  // the faint half did use the weak threshold
}

TEST(OrbExtractor, FeatureBudgetGrowsWithTheAreaAboveVga) {
  OrbOptions options;
  EXPECT_EQ(options.features_for(640, 480), 1000);
  EXPECT_EQ(options.features_for(1280, 960), 4000);
  EXPECT_EQ(options.features_for(320, 240), 1000);
}

TEST(OrbExtractor, ExtractsAboutTheBudgetSpreadOverTheImage) {
  const cv::Mat image = textured_image(640, 480, 1);
  const OrbExtractor extractor;
  const OrbFeatures f = extractor.extract(image);
  EXPECT_GT(f.keypoints.size(), 900u);
  EXPECT_LE(f.keypoints.size(), 1000u);
  ASSERT_EQ(f.descriptors.rows, static_cast<int>(f.keypoints.size()));
  EXPECT_EQ(f.descriptors.cols, 32);
  // Even distribution: every cell of a 4 x 4 grid holds a fair share of level-0 features.
  int cells[16] = {};
  int levels_seen[8] = {};
  for (const auto& kp : f.keypoints) {
    cells[std::min(3, static_cast<int>(kp.pt.x / 160)) * 4 + std::min(3, static_cast<int>(kp.pt.y / 120))]++;
    ASSERT_GE(kp.octave, 0);
    ASSERT_LT(kp.octave, 8);
    levels_seen[kp.octave]++;
  }
  for (int c : cells) EXPECT_GT(c, 1000 / 16 / 3);
  for (int l : levels_seen) EXPECT_GT(l, 0);
}

TEST(OrbExtractor, DescriptorsMatchAcrossAShift) {
  const cv::Mat image = textured_image(700, 520, 2);
  const cv::Mat a = image(cv::Rect(0, 0, 640, 480)).clone();
  const cv::Mat b = image(cv::Rect(25, 13, 640, 480)).clone();
  const OrbExtractor extractor;
  const OrbFeatures fa = extractor.extract(a), fb = extractor.extract(b);
  const auto matches = match_brute_force(fa.descriptors, fb.descriptors, kMatchThresholdLow, 0.8);
  ASSERT_GT(matches.size(), 200u);
  int consistent = 0;
  for (const auto& m : matches) {
    const cv::Point2f d = fa.keypoints[static_cast<std::size_t>(m.query)].pt -
                          fb.keypoints[static_cast<std::size_t>(m.train)].pt;
    if (std::abs(d.x - 25.0f) < 3.0f && std::abs(d.y - 13.0f) < 3.0f) ++consistent;
  }
  EXPECT_GT(consistent, static_cast<int>(0.9 * static_cast<double>(matches.size())));
}

// Blobs of known sub-pixel centres, sized for every pyramid level: the keypoints of each
// level sit on their blobs in full-image pixels on average (pixel centres mapped through
// the levels' real sizes; pt * 1.2^l was 1-1.5 px up and left at levels 4-7).
TEST(OrbExtractor, CoarseLevelKeypointsLandOnTheirCorners) {
  OrbExtractor extractor;
  std::vector<double> sum_x(8, 0.0), sum_y(8, 0.0);
  std::vector<int> count(8, 0);
  cv::RNG rng(3);
  for (int trial = 0; trial < 24; ++trial) {
    cv::Mat image(480, 640, CV_32F, cv::Scalar(60));
    std::vector<cv::Point2d> centres;
    const double sigma = 1.0 + 0.25 * (trial % 12);
    for (int y = 45; y < 435; y += 44) {
      for (int x = 45; x < 595; x += 44) {
        const cv::Point2d c(x + rng.uniform(-10.0, 10.0), y + rng.uniform(-10.0, 10.0));
        centres.push_back(c);
        for (int v = -15; v <= 15; ++v) {
          for (int u = -15; u <= 15; ++u) {
            const int px = static_cast<int>(std::round(c.x)) + u, py = static_cast<int>(std::round(c.y)) + v;
            const double d2 = (px - c.x) * (px - c.x) + (py - c.y) * (py - c.y);
            image.at<float>(py, px) += static_cast<float>(180.0 * std::exp(-d2 / (2.0 * sigma * sigma)));
          }
        }
      }
    }
    cv::Mat gray;
    image.convertTo(gray, CV_8U);
    const OrbFeatures features = extractor.extract(gray);
    for (const cv::KeyPoint& kp : features.keypoints) {
      cv::Point2d nearest;
      double best = 1e9;
      for (const cv::Point2d& c : centres) {
        const cv::Point2d d(kp.pt.x - c.x, kp.pt.y - c.y);
        if (std::hypot(d.x, d.y) < best) best = std::hypot(d.x, d.y), nearest = d;
      }
      const auto l = static_cast<std::size_t>(kp.octave);
      if (best >= 1.5 * extractor.scales()[l]) continue;
      sum_x[l] += nearest.x, sum_y[l] += nearest.y, ++count[l];
    }
  }
  for (std::size_t l = 0; l < 8; ++l) {
    if (count[l] < 30) continue;
    EXPECT_LT(std::abs(sum_x[l] / count[l]), 0.35) << "level " << l << ", " << count[l] << " keypoints";
    EXPECT_LT(std::abs(sum_y[l] / count[l]), 0.35) << "level " << l << ", " << count[l] << " keypoints";
  }
  EXPECT_GE(std::count_if(count.begin() + 3, count.end(), [](int n) { return n >= 30; }), 3);
}

TEST(OrbExtractor, RejectsBadInputAndOptions) {
  const OrbExtractor extractor;
  EXPECT_THROW(extractor.extract(cv::Mat()), DegenerateInputError);
  EXPECT_THROW(extractor.extract(cv::Mat(480, 640, CV_8UC3)), DegenerateInputError);
  OrbOptions bad;
  bad.scale_factor = 1.0;
  EXPECT_THROW(bad.validate(), ConfigError);
  // A black image has no features but does not fail.
  EXPECT_TRUE(extractor.extract(cv::Mat::zeros(480, 640, CV_8UC1)).keypoints.empty());
  // Nor does an image smaller than the borders (its ROI had no pixels: cv::Exception).
  for (const int side : {20, 31, 32, 40}) {
    const OrbFeatures tiny = extractor.extract(textured_image(side, side, 5));
    EXPECT_TRUE(tiny.keypoints.empty()) << side;
    EXPECT_EQ(tiny.descriptors.rows, 0) << side;
  }
}

TEST(Quadtree, KeepsStrongestPerNodeAndRespectsTheCount) {
  std::vector<cv::KeyPoint> kps;
  for (int i = 0; i < 100; ++i) {
    kps.emplace_back(cv::Point2f(1.0f + 0.01f * static_cast<float>(i), 1.0f), 7.0f, -1.0f, static_cast<float>(i));
  }
  kps.emplace_back(cv::Point2f(90.0f, 90.0f), 7.0f, -1.0f, 5.0f);
  const auto out = distribute_quadtree(kps, 0, 100, 0, 100, 2);
  ASSERT_EQ(out.size(), 2u);
  // The cluster in one corner yields one point, its strongest; the isolated point survives.
  float responses[2] = {out[0].response, out[1].response};
  std::sort(responses, responses + 2);
  EXPECT_FLOAT_EQ(responses[0], 5.0f);
  EXPECT_FLOAT_EQ(responses[1], 99.0f);
}

// Keypoints at one position are one node (they split into a copy of their node forever).
TEST(Quadtree, CoincidentKeypointsEnd) {
  const std::vector<cv::KeyPoint> keypoints = {{{10.0f, 10.0f}, 7.0f, -1.0f, 1.0f},
                                               {{10.0f, 10.0f}, 7.0f, -1.0f, 5.0f},
                                               {{30.0f, 20.0f}, 7.0f, -1.0f, 2.0f}};
  const std::vector<cv::KeyPoint> kept = distribute_quadtree(keypoints, 0.0f, 40.0f, 0.0f, 40.0f, 3);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_TRUE(std::ranges::any_of(kept, [](const cv::KeyPoint& kp) { return kp.response == 5.0f; }));
}

}  // namespace
}  // namespace orslam::features
