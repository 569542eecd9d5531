#include "segmentation/segmenter_config.h"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "io/images.h"
#include "io/yaml_section.h"
#include "io/yaml_util.h"
#include "segmentation/label_segmenters.h"

namespace orslam {
namespace {

std::filesystem::path resolve(const std::filesystem::path& path, const std::filesystem::path& file) {
  if (path.empty() || path.is_absolute()) return path;
  return file.parent_path() / path;
}

std::filesystem::path executable_dir() {
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : exe.parent_path();
}

}  // namespace

SegmenterKind parse_segmenter_kind(const std::string& text) {
  if (text == "onnx") return SegmenterKind::onnx;
  if (text == "labels") return SegmenterKind::labels;
  if (text == "ground-truth") return SegmenterKind::ground_truth;
  throw ConfigError(fmt::format("segmenter must be onnx, labels or ground-truth, got '{}'", text));
}

std::string to_string(SegmenterKind kind) {
  switch (kind) {
    case SegmenterKind::onnx: return "onnx";
    case SegmenterKind::labels: return "labels";
    case SegmenterKind::ground_truth: return "ground-truth";
  }
  return "?";
}

void SegmenterConfig::validate() const {
  refinement.validate();
  switch (kind) {
    case SegmenterKind::onnx: {
      OnnxSegmenterOptions checked = onnx;
      if (checked.model.empty()) checked.model = "default";  // looked up by make_segmenter()
      checked.validate();
      break;
    }
    case SegmenterKind::labels:
      if (labels_dir.empty()) throw ConfigError("labels segmenter: no label folder given (labels.dir in the config, or --dir / --labels-dir)");
      if (!(labels_max_difference >= 0.0)) throw ConfigError("labels segmenter: max_difference must be >= 0");
      break;
    case SegmenterKind::ground_truth: break;
  }
}

SegmenterConfig segmenter_config_from_yaml(YamlSection& node) {
  const std::filesystem::path& file = node.path();
  SegmenterConfig config;
  node.read_parsed("kind", config.kind, parse_segmenter_kind);
  YamlSection onnx = node.section("onnx"), labels = node.section("labels"), refinement = node.section("refinement");
  auto& o = config.onnx;
  std::string text;
  if (onnx.read("model", text)) o.model = resolve(text, file);
  onnx.read_parsed("input_channel", o.input_channel, parse_input_channel);
  std::vector<int> size;
  if (onnx.read("input_size", size)) {
    if (size.size() != 2) throw onnx.error_at("input_size", "onnx.input_size must be [width, height]");
    o.input_width = size[0];
    o.input_height = size[1];
  }
  onnx.read_parsed("transform", o.transform, parse_input_transform);
  onnx.read("scale", o.scale);
  onnx.read("mean", o.mean);
  onnx.read("std", o.std);
  onnx.read("class_map", o.class_map);
  if (labels.read("dir", text)) config.labels_dir = resolve(text, file);
  labels.read("max_difference", config.labels_max_difference);
  refinement.read("disc_radius_px", config.refinement.disc_radius_px);
  for (const YamlSection* section : {&node, &onnx, &labels, &refinement}) section->reject_unknown_keys();
  try {
    config.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(file.string() + ": " + e.what());
  }
  return config;
}

SegmenterConfig read_segmenter_config(const std::filesystem::path& file) {
  YamlSection root(load_yaml_file(file), file);
  if (!root.has("segmenter")) return segmenter_config_from_yaml(root);
  YamlSection segmenter = root.section("segmenter");  // a pipeline file: its other keys are `orslam run`'s
  return segmenter_config_from_yaml(segmenter);
}

YAML::Node segmenter_config_to_yaml(const SegmenterConfig& config) {
  // Absolute: the reader resolves a relative path against the file's own folder, which
  // is rarely the folder the path was given from.
  const auto absolute = [](const std::filesystem::path& path) {
    return path.empty() ? std::string() : std::filesystem::absolute(path).lexically_normal().string();
  };
  YAML::Node node;
  node["kind"] = to_string(config.kind);
  YAML::Node onnx;
  onnx["model"] = absolute(config.onnx.model);
  onnx["input_channel"] = to_string(config.onnx.input_channel);
  onnx["input_size"] = yaml_flow_list(std::vector<int>{config.onnx.input_width, config.onnx.input_height});
  onnx["transform"] = to_string(config.onnx.transform);
  onnx["scale"] = yaml_number(config.onnx.scale);
  onnx["mean"] = yaml_number_list(config.onnx.mean);
  onnx["std"] = yaml_number_list(config.onnx.std);
  onnx["class_map"] = yaml_flow_list(config.onnx.class_map);
  node["onnx"] = onnx;
  node["labels"]["dir"] = absolute(config.labels_dir);
  node["labels"]["max_difference"] = yaml_number(config.labels_max_difference);
  node["refinement"]["disc_radius_px"] = config.refinement.disc_radius_px;
  return node;
}

std::filesystem::path default_segmenter_model_path() {
  std::vector<std::filesystem::path> candidates;
  if (const auto exe_dir = executable_dir(); !exe_dir.empty()) {
    candidates.push_back(exe_dir / ".." / "models" / "segmenter.onnx");
    candidates.push_back(exe_dir / "models" / "segmenter.onnx");
  }
  candidates.push_back(std::filesystem::path(ORSLAM_SOURCE_MODELS_DIR) / "segmenter.onnx");
  for (const auto& candidate : candidates) {
    if (std::filesystem::is_regular_file(candidate)) return std::filesystem::weakly_canonical(candidate);
  }
  std::vector<std::string> names;
  for (const auto& candidate : candidates) names.push_back(candidate.string());
  throw ConfigError(fmt::format("default segmentation model not found; looked in {}", fmt::join(names, ", ")));
}

std::unique_ptr<Segmenter> make_segmenter(const SegmenterConfig& config) {
  config.validate();
  switch (config.kind) {
    case SegmenterKind::onnx: {
      OnnxSegmenterOptions options = config.onnx;
      if (options.model.empty()) options.model = default_segmenter_model_path();
      return std::make_unique<OnnxSegmenter>(std::move(options));
    }
    case SegmenterKind::labels:
      return std::make_unique<LabelFileSegmenter>(config.labels_dir, config.labels_max_difference);
    case SegmenterKind::ground_truth: return std::make_unique<GroundTruthSegmenter>();
  }
  throw ConfigError("unknown segmenter kind");
}

void check_segmenter_inputs(const Segmenter& segmenter, const RigCameraStream& stream) {
  const SegmenterNeeds needs = segmenter.needs();
  // A camera without any such image is a configuration error; a frame without one is
  // skipped with a warning (load_segmenter_input), as an unreadable image is.
  const auto lacking = [&](const char* what, const char* list, auto member) {
    if (std::ranges::any_of(stream.frames, [&](const RgbdFrame& frame) { return !(frame.*member).empty(); })) return;
    throw ConfigError(fmt::format("segmenter '{}' reads {} images but camera '{}' has none (cameras/{}/{})", segmenter.name(),
                                  what, stream.camera.name, stream.camera.name, list));
  };
  if (needs.ir) lacking("IR", "ir.txt", &RgbdFrame::ir);
  if (needs.rgb) lacking("colour", "rgb.txt", &RgbdFrame::rgb);
  if (needs.labels) lacking("ground-truth label", "labels.txt", &RgbdFrame::labels);
}

SegmenterInput load_segmenter_input(const RgbdFrame& frame, const SegmenterNeeds& needs, cv::Size color_size) {
  const auto listed = [&](const std::filesystem::path& path, const char* list) {
    if (path.empty()) throw InputError(list, fmt::format("lists no image for frame {:.6f}", frame.timestamp));
    return path;
  };
  SegmenterInput input;
  input.timestamp = frame.timestamp;
  input.color_size = color_size;
  if (needs.ir) input.ir = read_ir_image(listed(frame.ir, "ir.txt"));
  if (needs.rgb) input.rgb = read_color_image(listed(frame.rgb, "rgb.txt"), color_size.width, color_size.height);
  if (needs.labels) input.labels = read_label_image(listed(frame.labels, "labels.txt"), color_size.width, color_size.height);
  return input;
}

}  // namespace orslam
