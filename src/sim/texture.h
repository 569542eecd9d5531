#pragma once
// Textures of the synthetic scene: an RGB mip pyramid sampled bilinearly with
// repeat (tiling) addressing, plus the procedural patterns of the operating room
// (floor tiles, wall panels, cabinet fronts, drapes, ...) and photographs loaded
// from disk for posters and monitors.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/random.h"

namespace orslam::sim {

class Texture {
 public:
  Texture() = default;
  // From a BGR 8-bit image; builds the mip pyramid (box-filtered halvings).
  explicit Texture(const cv::Mat& bgr);

  bool empty() const { return levels_.empty(); }
  int levels() const { return static_cast<int>(levels_.size()); }
  int width() const { return levels_.empty() ? 0 : levels_[0].width; }
  int height() const { return levels_.empty() ? 0 : levels_[0].height; }

  // Bilinear sample at normalized (u, v) (one repeat per unit, v down the image)
  // of mip level `level`; writes linear RGB in [0, 1].
  void sample(float u, float v, int level, float rgb[3]) const;

 private:
  struct Level {
    int width = 0;
    int height = 0;
    std::vector<float> rgb;  // row-major, 3 floats per texel
  };
  std::vector<Level> levels_;
};

// Procedural textures, each a deterministic function of the generator's state.
cv::Mat make_floor_tiles(Rng& rng, int size = 512);        // 2 x 2 terrazzo tiles with grout
cv::Mat make_wall_panels(Rng& rng, int size = 512);        // wall cladding panels, seams, screws, scuffs
cv::Mat make_ceiling_tiles(Rng& rng, int size = 512);      // perforated acoustic tiles, 2 x 2
cv::Mat make_cabinet_front(Rng& rng, int size = 512);      // doors, handles, labels
cv::Mat make_equipment_panel(Rng& rng, int size = 512);    // dark panel with buttons, displays, text
cv::Mat make_fabric(Rng& rng, const cv::Scalar& bgr, int size = 256);  // drape/scrub weave and creases
cv::Mat make_brushed_metal(Rng& rng, int size = 256);
cv::Mat make_plain(const cv::Scalar& bgr);

// Photographs from `dir` (jpg/png, sorted by name); empty when the folder is absent.
std::vector<cv::Mat> load_photos(const std::filesystem::path& dir);
// Stand-ins for photographs: random shapes, gradients and text.
cv::Mat make_poster(Rng& rng, int width = 512, int height = 384);

}  // namespace orslam::sim
