#pragma once
// Choosing and configuring a segmenter. YAML (a file holding these keys, at the top
// level or under `segmenter:`; every key optional):
//   kind: onnx                 # onnx | labels | ground-truth
//   onnx:
//     model: models/segmenter.onnx   # default: default_segmenter_model_path()
//     input_channel: ir        # ir | rgb | gray
//     input_size: [256, 256]   # width, height
//     transform: log           # network input = (f(pixel * scale) - mean) / std,
//     scale: 0.01              #   f = log(1 + x) (log) or x (linear)
//     mean: [1.3]
//     std: [0.6]
//     class_map: [0, 1, 2, 3, 4, 5, 6, 7]  # network output index -> orslam label id
//   labels:
//     dir: /path/to/labels     # <timestamp>.png files
//     max_difference: 0.02     # seconds
//   refinement:
//     disc_radius_px: 10
#include <filesystem>
#include <memory>
#include <string>

#include <yaml-cpp/yaml.h>

#include "io/rig.h"
#include "io/yaml_section.h"
#include "segmentation/mask_refinement.h"
#include "segmentation/onnx_segmenter.h"

namespace orslam {

enum class SegmenterKind { onnx, labels, ground_truth };
SegmenterKind parse_segmenter_kind(const std::string& text);  // ConfigError on anything else
std::string to_string(SegmenterKind kind);

struct SegmenterConfig {
  SegmenterKind kind = SegmenterKind::onnx;
  OnnxSegmenterOptions onnx;  // model empty = default_segmenter_model_path()
  std::filesystem::path labels_dir;
  double labels_max_difference = 0.02;
  MaskRefinementOptions refinement;

  void validate() const;  // ConfigError naming the bad field
};

// Fills a config from one section of a file (its top level or its `segmenter:` mapping);
// unknown keys are errors; relative paths are resolved against the file's folder.
SegmenterConfig segmenter_config_from_yaml(YamlSection& section);
SegmenterConfig read_segmenter_config(const std::filesystem::path& file);
YAML::Node segmenter_config_to_yaml(const SegmenterConfig& config);

// Where the default model lives: <exe>/../models/segmenter.onnx, <exe>/models/segmenter.onnx,
// then the source tree's models/ folder (baked in at compile time). Throws ConfigError
// listing the places it looked when none holds the file.
std::filesystem::path default_segmenter_model_path();

std::unique_ptr<Segmenter> make_segmenter(const SegmenterConfig& config);

// Throws ConfigError when no frame of the camera stream has an image the segmenter
// reads (e.g. an IR network on a sequence without ir.txt).
void check_segmenter_inputs(const Segmenter& segmenter, const RigCameraStream& stream);

// Reads the images of a frame that the segmenter needs; InputError when one is not
// listed for the frame or cannot be read.
SegmenterInput load_segmenter_input(const RgbdFrame& frame, const SegmenterNeeds& needs, cv::Size color_size);

}  // namespace orslam
