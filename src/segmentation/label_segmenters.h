#pragma once
// Segmenters that read labels computed elsewhere: label PNGs from a folder (a lab's
// own offline network) and the sequence's ground truth (oracle experiments).
#include <filesystem>
#include <map>

#include "segmentation/segmenter.h"

namespace orslam {

// Reads DIR/<timestamp>.png (io::timestamp_file_name). A frame whose exact name is
// absent takes the file with the nearest timestamp within max_difference seconds.
class LabelFileSegmenter : public Segmenter {
 public:
  // Throws InputError when the folder does not exist or holds no <timestamp>.png.
  explicit LabelFileSegmenter(std::filesystem::path dir, double max_difference = 0.02);

  // Throws InputError when no file matches the frame's timestamp or the file is no
  // 8-bit single-channel image of the colour image's size.
  cv::Mat segment(const SegmenterInput& input) override;
  SegmenterNeeds needs() const override { return {}; }
  std::string name() const override { return "labels"; }

 private:
  std::filesystem::path dir_;
  double max_difference_;
  std::map<double, std::filesystem::path> files_;  // by timestamp
};

// Returns the frame's own ground-truth labels (SegmenterInput::labels).
class GroundTruthSegmenter : public Segmenter {
 public:
  // Throws ConfigError naming the timestamp when the frame has no labels.
  cv::Mat segment(const SegmenterInput& input) override;
  SegmenterNeeds needs() const override;
  std::string name() const override { return "ground-truth"; }
};

}  // namespace orslam
