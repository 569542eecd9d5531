#include "sim/texture.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace orslam::sim {
namespace {

// sRGB-ish 8-bit value to linear reflectance (gamma 2.2 keeps it cheap).
float to_linear(std::uint8_t v) { return std::pow(static_cast<float>(v) / 255.0f, 2.2f); }

cv::Scalar jitter(Rng& rng, const cv::Scalar& c, double amount) {
  return {std::clamp(c[0] + rng.uniform(-amount, amount), 0.0, 255.0),
          std::clamp(c[1] + rng.uniform(-amount, amount), 0.0, 255.0),
          std::clamp(c[2] + rng.uniform(-amount, amount), 0.0, 255.0)};
}

// Adds per-pixel grain (uniform, +-amplitude) so surfaces are never flat.
void add_grain(cv::Mat& img, Rng& rng, double amplitude) {
  const std::uint64_t key = rng.next();
  std::uint64_t i = 0;
  for (int y = 0; y < img.rows; ++y) {
    auto* row = img.ptr<cv::Vec3b>(y);
    for (int x = 0; x < img.cols; ++x, ++i) {
      const int d = static_cast<int>(std::lround((hash_uniform(key, i) * 2.0 - 1.0) * amplitude));
      for (int c = 0; c < 3; ++c) row[x][c] = cv::saturate_cast<std::uint8_t>(row[x][c] + d);
    }
  }
}

// Low-frequency blotches (dirt, wear, creases): smoothed noise added with amplitude.
void add_blotches(cv::Mat& img, Rng& rng, int cells, double amplitude) {
  cv::Mat noise(cells, cells, CV_32F);
  for (int y = 0; y < cells; ++y) {
    for (int x = 0; x < cells; ++x) noise.at<float>(y, x) = static_cast<float>(rng.uniform(-1.0, 1.0));
  }
  cv::Mat big;
  cv::resize(noise, big, img.size(), 0, 0, cv::INTER_CUBIC);
  for (int y = 0; y < img.rows; ++y) {
    auto* row = img.ptr<cv::Vec3b>(y);
    const float* n = big.ptr<float>(y);
    for (int x = 0; x < img.cols; ++x) {
      for (int c = 0; c < 3; ++c) row[x][c] = cv::saturate_cast<std::uint8_t>(row[x][c] + n[x] * amplitude);
    }
  }
}

std::string random_label(Rng& rng) {
  static const char* words[] = {"STERILE", "O2",   "N2O",  "AIR",   "VAC",    "SUCTION", "LOT",   "REF",
                                "CAUTION", "OR-3", "EXIT", "GAUZE", "SUTURE", "STAPLER", "SALINE", "12-B"};
  std::string s = words[rng.integer(0, 15)];
  if (rng.uniform() < 0.5) s += " " + std::to_string(rng.integer(1, 999));
  return s;
}

}  // namespace

Texture::Texture(const cv::Mat& bgr) {
  cv::Mat level = bgr;
  while (true) {
    Level l;
    l.width = level.cols;
    l.height = level.rows;
    l.rgb.resize(static_cast<std::size_t>(l.width) * l.height * 3);
    for (int y = 0; y < level.rows; ++y) {
      const auto* row = level.ptr<cv::Vec3b>(y);
      for (int x = 0; x < level.cols; ++x) {
        float* t = &l.rgb[(static_cast<std::size_t>(y) * l.width + x) * 3];
        t[0] = to_linear(row[x][2]);
        t[1] = to_linear(row[x][1]);
        t[2] = to_linear(row[x][0]);
      }
    }
    levels_.push_back(std::move(l));
    if (level.cols <= 4 || level.rows <= 4) break;
    cv::Mat half;
    cv::resize(level, half, cv::Size((level.cols + 1) / 2, (level.rows + 1) / 2), 0, 0, cv::INTER_AREA);
    level = half;
  }
}

void Texture::sample(float u, float v, int level, float rgb[3]) const {
  const Level& l = levels_[static_cast<std::size_t>(std::clamp(level, 0, levels() - 1))];
  const float x = (u - std::floor(u)) * static_cast<float>(l.width) - 0.5f;
  const float y = (v - std::floor(v)) * static_cast<float>(l.height) - 0.5f;
  const float fx0 = std::floor(x);
  const float fy0 = std::floor(y);
  const float ax = x - fx0;
  const float ay = y - fy0;
  int x0 = static_cast<int>(fx0);
  int y0 = static_cast<int>(fy0);
  int x1 = x0 + 1;
  int y1 = y0 + 1;
  if (x0 < 0) x0 += l.width;
  if (y0 < 0) y0 += l.height;
  if (x1 >= l.width) x1 -= l.width;
  if (y1 >= l.height) y1 -= l.height;
  const float* t00 = &l.rgb[(static_cast<std::size_t>(y0) * l.width + x0) * 3];
  const float* t10 = &l.rgb[(static_cast<std::size_t>(y0) * l.width + x1) * 3];
  const float* t01 = &l.rgb[(static_cast<std::size_t>(y1) * l.width + x0) * 3];
  const float* t11 = &l.rgb[(static_cast<std::size_t>(y1) * l.width + x1) * 3];
  const float w00 = (1 - ax) * (1 - ay), w10 = ax * (1 - ay), w01 = (1 - ax) * ay, w11 = ax * ay;
  for (int c = 0; c < 3; ++c) rgb[c] = w00 * t00[c] + w10 * t10[c] + w01 * t01[c] + w11 * t11[c];
}

cv::Mat make_plain(const cv::Scalar& bgr) { return cv::Mat(8, 8, CV_8UC3, bgr); }

cv::Mat make_floor_tiles(Rng& rng, int size) {
  cv::Mat img(size, size, CV_8UC3);
  const int tile = size / 2;
  for (int ty = 0; ty < 2; ++ty) {
    for (int tx = 0; tx < 2; ++tx) {
      const cv::Scalar base = jitter(rng, {150, 160, 150}, 14);
      cv::rectangle(img, cv::Rect(tx * tile, ty * tile, tile, tile), base, cv::FILLED);
    }
  }
  // Terrazzo chips of several sizes and colours.
  const int chips = size * size / 90;
  for (int i = 0; i < chips; ++i) {
    const cv::Point c(rng.integer(0, size - 1), rng.integer(0, size - 1));
    const double shade = rng.uniform();
    const cv::Scalar colour = shade < 0.45 ? cv::Scalar(60, 70, 65) : shade < 0.8 ? cv::Scalar(225, 230, 228)
                                                                                   : cv::Scalar(90, 120, 160);
    const int r = rng.integer(1, 4);
    cv::ellipse(img, c, cv::Size(r + rng.integer(0, 2), r), rng.uniform(0, 180), 0, 360, jitter(rng, colour, 20),
                cv::FILLED, cv::LINE_AA);
  }
  add_blotches(img, rng, 6, 12);
  for (int k = 0; k <= 2; ++k) {  // grout lines (wrap around at the texture edge)
    cv::line(img, {k * tile, 0}, {k * tile, size}, {70, 75, 72}, 5);
    cv::line(img, {0, k * tile}, {size, k * tile}, {70, 75, 72}, 5);
  }
  add_grain(img, rng, 6);
  return img;
}

cv::Mat make_wall_panels(Rng& rng, int size) {
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(205, 212, 200));
  const int panel = size / 2;
  for (int py = 0; py < 2; ++py) {
    for (int px = 0; px < 2; ++px) {
      const cv::Rect r(px * panel + 3, py * panel + 3, panel - 6, panel - 6);
      cv::rectangle(img, r, jitter(rng, {200, 214, 196}, 10), cv::FILLED);
      for (int s = 0; s < 4; ++s) {  // screws in the corners
        const cv::Point c(r.x + (s % 2 ? r.width - 12 : 12), r.y + (s / 2 ? r.height - 12 : 12));
        cv::circle(img, c, 4, {110, 115, 110}, cv::FILLED, cv::LINE_AA);
      }
      // Scuffs, marks and small signs so walls carry real corner features.
      for (int k = 0; k < 10; ++k) {
        const cv::Point a(r.x + rng.integer(15, r.width - 15), r.y + rng.integer(15, r.height - 15));
        const cv::Point b = a + cv::Point(rng.integer(-25, 25), rng.integer(-8, 8));
        cv::line(img, a, b, jitter(rng, {150, 160, 150}, 30), rng.integer(1, 3), cv::LINE_AA);
      }
      if (rng.uniform() < 0.7) {
        const cv::Point o(r.x + rng.integer(20, r.width / 2), r.y + rng.integer(40, r.height - 40));
        cv::rectangle(img, cv::Rect(o.x - 6, o.y - 26, rng.integer(80, 140), 36), jitter(rng, {40, 120, 200}, 40),
                      cv::FILLED);
        cv::putText(img, random_label(rng), o, cv::FONT_HERSHEY_SIMPLEX, 0.7, {20, 20, 20}, 2, cv::LINE_AA);
      }
    }
  }
  cv::rectangle(img, cv::Rect(0, size * 7 / 8, size, size / 8), {120, 130, 125}, cv::FILLED);  // skirting band
  add_blotches(img, rng, 5, 10);
  add_grain(img, rng, 5);
  return img;
}

cv::Mat make_ceiling_tiles(Rng& rng, int size) {
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(225, 228, 230));
  const int tile = size / 2;
  for (int i = 0; i < size * size / 260; ++i) {
    cv::circle(img, {rng.integer(0, size - 1), rng.integer(0, size - 1)}, rng.integer(1, 2), {120, 125, 130},
               cv::FILLED, cv::LINE_AA);
  }
  for (int k = 0; k <= 2; ++k) {
    cv::line(img, {k * tile, 0}, {k * tile, size}, {150, 150, 155}, 6);
    cv::line(img, {0, k * tile}, {size, k * tile}, {150, 150, 155}, 6);
  }
  add_blotches(img, rng, 4, 10);
  add_grain(img, rng, 4);
  return img;
}

cv::Mat make_cabinet_front(Rng& rng, int size) {
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(190, 196, 200));
  const int cols = 2;
  const int rows = rng.integer(2, 4);
  const int w = size / cols;
  const int h = size / rows;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const cv::Rect door(c * w + 4, r * h + 4, w - 8, h - 8);
      cv::rectangle(img, door, jitter(rng, {205, 210, 214}, 12), cv::FILLED);
      cv::rectangle(img, door, {120, 125, 130}, 2, cv::LINE_AA);
      const int hx = c == 0 ? door.x + door.width - 30 : door.x + 14;
      cv::rectangle(img, cv::Rect(hx, door.y + door.height / 2 - 30, 14, 60), {70, 70, 75}, cv::FILLED, cv::LINE_AA);
      cv::putText(img, random_label(rng), {door.x + 20, door.y + 40}, cv::FONT_HERSHEY_SIMPLEX, 0.8, {30, 30, 30},
                  2, cv::LINE_AA);
      cv::putText(img, random_label(rng), {door.x + 20, door.y + 70}, cv::FONT_HERSHEY_PLAIN, 1.2, {60, 60, 160}, 1,
                  cv::LINE_AA);
    }
  }
  add_blotches(img, rng, 4, 8);
  add_grain(img, rng, 5);
  return img;
}

cv::Mat make_equipment_panel(Rng& rng, int size) {
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(60, 62, 65));
  cv::rectangle(img, cv::Rect(size / 10, size / 10, size * 8 / 10, size * 4 / 10), {30, 30, 25}, cv::FILLED);
  // A monitor-like display: waveforms and numbers.
  for (int k = 0; k < 3; ++k) {
    const cv::Scalar colour = k == 0 ? cv::Scalar(80, 230, 80) : k == 1 ? cv::Scalar(230, 230, 60) : cv::Scalar(60, 60, 240);
    std::vector<cv::Point> wave;
    const int y0 = size / 10 + (k + 1) * size * 4 / 10 / 4;
    for (int x = size / 10 + 5; x < size * 6 / 10; x += 4) {
      wave.emplace_back(x, y0 + static_cast<int>(12 * std::sin(x * 0.15 + k) * (rng.uniform() < 0.1 ? 2.5 : 1.0)));
    }
    cv::polylines(img, wave, false, colour, 2, cv::LINE_AA);
    cv::putText(img, std::to_string(rng.integer(40, 180)), {size * 65 / 100, y0 + 10}, cv::FONT_HERSHEY_SIMPLEX, 1.0,
                colour, 2, cv::LINE_AA);
  }
  for (int i = 0; i < 24; ++i) {  // buttons and knobs
    const cv::Point c(rng.integer(size / 10, size * 9 / 10), rng.integer(size * 55 / 100, size * 95 / 100));
    const cv::Scalar colour = jitter(rng, {120, 120, 120}, 100);
    if (rng.uniform() < 0.5) {
      cv::circle(img, c, rng.integer(6, 14), colour, cv::FILLED, cv::LINE_AA);
    } else {
      cv::rectangle(img, cv::Rect(c.x, c.y, rng.integer(12, 30), rng.integer(8, 16)), colour, cv::FILLED);
    }
  }
  cv::putText(img, random_label(rng), {size / 10, size * 53 / 100}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {220, 220, 220}, 2,
              cv::LINE_AA);
  add_grain(img, rng, 4);
  return img;
}

cv::Mat make_fabric(Rng& rng, const cv::Scalar& bgr, int size) {
  cv::Mat img(size, size, CV_8UC3, bgr);
  for (int y = 0; y < size; y += 2) cv::line(img, {0, y}, {size, y}, jitter(rng, bgr, 10), 1);  // weave
  for (int i = 0; i < 14; ++i) {  // creases
    const cv::Point a(rng.integer(0, size - 1), rng.integer(0, size - 1));
    const cv::Point b = a + cv::Point(rng.integer(-60, 60), rng.integer(-60, 60));
    const double k = rng.uniform() < 0.5 ? 0.7 : 1.3;
    cv::line(img, a, b, bgr * k, rng.integer(2, 5), cv::LINE_AA);
  }
  add_blotches(img, rng, 5, 18);
  add_grain(img, rng, 6);
  return img;
}

cv::Mat make_brushed_metal(Rng& rng, int size) {
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(175, 178, 180));
  for (int y = 0; y < size; ++y) cv::line(img, {0, y}, {size, y}, jitter(rng, {175, 178, 180}, 18), 1);
  for (int i = 0; i < 12; ++i) {
    cv::circle(img, {rng.integer(0, size - 1), rng.integer(0, size - 1)}, rng.integer(2, 5), {90, 92, 95}, cv::FILLED,
               cv::LINE_AA);
  }
  add_blotches(img, rng, 4, 12);
  return img;
}

cv::Mat make_poster(Rng& rng, int width, int height) {
  cv::Mat img(height, width, CV_8UC3, jitter(rng, {200, 200, 200}, 50));
  for (int i = 0; i < 30; ++i) {
    const cv::Point c(rng.integer(0, width - 1), rng.integer(0, height - 1));
    const cv::Scalar colour = jitter(rng, {128, 128, 128}, 127);
    if (rng.uniform() < 0.5) {
      cv::circle(img, c, rng.integer(8, 60), colour, cv::FILLED, cv::LINE_AA);
    } else {
      cv::rectangle(img, cv::Rect(c.x, c.y, rng.integer(10, 120), rng.integer(10, 90)), colour, cv::FILLED);
    }
  }
  for (int i = 0; i < 6; ++i) {
    cv::putText(img, random_label(rng), {rng.integer(0, width / 2), rng.integer(20, height - 10)},
                cv::FONT_HERSHEY_SIMPLEX, rng.uniform(0.6, 1.4), jitter(rng, {40, 40, 40}, 40), 2, cv::LINE_AA);
  }
  add_grain(img, rng, 5);
  return img;
}

std::vector<cv::Mat> load_photos(const std::filesystem::path& dir) {
  std::vector<cv::Mat> photos;
  if (!std::filesystem::is_directory(dir)) return photos;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".jpg" || ext == ".png" || ext == ".jpeg") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    cv::Mat img = cv::imread(f.string(), cv::IMREAD_COLOR);
    if (img.empty()) continue;
    const double scale = std::min(1.0, 1024.0 / std::max(img.cols, img.rows));  // bound memory
    if (scale < 1.0) cv::resize(img, img, cv::Size(), scale, scale, cv::INTER_AREA);
    photos.push_back(img);
  }
  return photos;
}

}  // namespace orslam::sim
