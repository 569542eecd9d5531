#include "pipeline/pipeline_options.h"

#include <fmt/format.h>

#include "core/error.h"
#include "io/yaml_section.h"
#include "io/yaml_util.h"

namespace orslam::pipeline {

void EvaluationOptions::validate() const {
  if (dice_stride < 1 || dice_stride > 5) throw ConfigError("evaluation.dice_stride must be 1..5 (issue 8: every fifth frame at least)");
  if (!(truth_tolerance > 0)) throw ConfigError("evaluation.truth_tolerance must be positive");
  if (truth_frame_stride < 1) throw ConfigError("evaluation.truth_frame_stride must be >= 1");
  if (!(truth_voxel_size > 0)) throw ConfigError("evaluation.truth_voxel_size must be positive");
  if (truth_erode_px < 0) throw ConfigError("evaluation.truth_erode_px must be >= 0");
}

void PipelineOptions::validate() const {
  slam.validate();
  segmenter.validate();
  semantic_map.validate();
  fusion.validate();
  if (fusion_every_keyframes < 1) throw ConfigError("fusion.every_keyframes must be >= 1");
  if (semantic_label_stride < 0) throw ConfigError("semantic_label_stride must be >= 0 (0: keyframes only)");
  if (!(keyframe_max_person_fraction >= 0.0 && keyframe_max_person_fraction <= 1.0)) {
    throw ConfigError(fmt::format("keyframe_max_person_fraction = {} must lie in [0, 1]", keyframe_max_person_fraction));
  }
  if (live && sequential) throw ConfigError("live and sequential exclude each other (live runs the cameras threaded)");
  background_priority.validate("background_priority");
  if (keyframe_worker_heap_mb < 0 || keyframe_worker_heap_mb > 4096) {
    throw ConfigError(fmt::format("keyframe_worker_heap_mb = {} must lie in [0, 4096]", keyframe_worker_heap_mb));
  }
  table.validate();
  reprojection.validate();
  evaluation.validate();
}

PipelineOptions read_pipeline_options(const std::filesystem::path& file) {
  PipelineOptions o;
  YamlSection root(load_yaml_file(file), file);
  o.slam = slam::read_slam_options(root, o.slam);
  YamlSection segmenter = root.section("segmenter");
  if (root.has("segmenter")) o.segmenter = segmenter_config_from_yaml(segmenter);
  YamlSection m = root.section("semantic_map"), f = root.section("fusion"), r = root.section("reprojection"),
              e = root.section("evaluation");
  m.read("voxel_size", o.semantic_map.voxel_grid.voxel_size);
  m.read("outlier_k", o.semantic_map.outlier_removal.k);
  m.read("outlier_std_ratio", o.semantic_map.outlier_removal.std_ratio);
  m.read("icp_iterations", o.semantic_map.icp.max_iterations);
  m.read("pixel_stride", o.semantic_map.back_projection.pixel_stride);
  m.read("use_icp", o.semantic_map.use_icp);
  m.read("icp_min_rmse_reduction", o.semantic_map.icp_min_rmse_reduction);
  m.read("outlier_statistic_tolerance", o.semantic_map.outlier_statistic_tolerance);
  m.read("outlier_margin_fraction", o.semantic_map.outlier_margin_fraction);
  m.read("outlier_refresh_interval", o.semantic_map.outlier_refresh_interval);
  m.read("object_gap", o.semantic_map.object_gap);
  m.read("min_object_fraction", o.semantic_map.min_object_fraction);
  m.read("label_evidence", o.semantic_map.label_evidence.enabled);
  m.read("evidence_depth_tolerance", o.semantic_map.label_evidence.depth_tolerance);
  m.read("evidence_depth_tolerance_quadratic", o.semantic_map.label_evidence.depth_tolerance_quadratic);
  f.read("voxel_size", o.fusion.voxel_grid.voxel_size);
  f.read("outlier_k", o.fusion.outlier_removal.k);
  f.read("outlier_std_ratio", o.fusion.outlier_removal.std_ratio);
  f.read("icp_iterations", o.fusion.icp.max_iterations);
  f.read("use_icp", o.fusion.use_icp);
  f.read("every_keyframes", o.fusion_every_keyframes);
  f.read("object_gap", o.fusion.object_gap);
  f.read("min_object_fraction", o.fusion.min_object_fraction);
  f.read("single_camera_object_gap", o.fusion.single_camera_object_gap);
  f.read("single_camera_min_object_fraction", o.fusion.single_camera_min_object_fraction);
  f.read("label_evidence", o.fusion.label_evidence.enabled);
  f.read("evidence_view_weighting", o.fusion.label_evidence.weight_by_view_angle);
  f.read("own_camera_votes", o.fusion.own_camera_votes);
  r.read("closing_radius", o.reprojection.closing_radius);
  r.read("occlusion_tolerance", o.reprojection.occlusion_tolerance);
  r.read("occlusion_tolerance_quadratic", o.reprojection.occlusion_tolerance_quadratic);
  r.read("reject_seen_through", o.reprojection.reject_seen_through);
  e.read("dice_stride", o.evaluation.dice_stride);
  e.read("truth_tolerance", o.evaluation.truth_tolerance);
  e.read("truth_frame_stride", o.evaluation.truth_frame_stride);
  root.read("semantic_label_stride", o.semantic_label_stride);
  root.read("keyframe_max_person_fraction", o.keyframe_max_person_fraction);
  root.read("sequential", o.sequential);
  root.read("live", o.live);
  if (root.has("background_nice")) {
    throw root.error_at("background_nice", "background_nice is now background_priority: idle or a nice value 0..19");
  }
  read_thread_priority(root, "background_priority", o.background_priority);
  root.read("keyframe_worker_heap_mb", o.keyframe_worker_heap_mb);
  for (const YamlSection* section : {&root, &m, &f, &r, &e}) section->reject_unknown_keys();
  o.reprojection.point_spacing = o.semantic_map.voxel_grid.voxel_size;
  try {
    o.validate();
  } catch (const ConfigError& error) {
    throw ConfigError(file.string() + ": " + error.what());
  }
  return o;
}

YAML::Node pipeline_options_to_yaml(const PipelineOptions& o) {
  YAML::Node root = slam::slam_options_to_yaml(o.slam);
  root["segmenter"] = segmenter_config_to_yaml(o.segmenter);
  YAML::Node m;
  m["voxel_size"] = o.semantic_map.voxel_grid.voxel_size;
  m["outlier_k"] = o.semantic_map.outlier_removal.k;
  m["outlier_std_ratio"] = o.semantic_map.outlier_removal.std_ratio;
  m["icp_iterations"] = o.semantic_map.icp.max_iterations;
  m["pixel_stride"] = o.semantic_map.back_projection.pixel_stride;
  m["use_icp"] = o.semantic_map.use_icp;
  m["outlier_statistic_tolerance"] = o.semantic_map.outlier_statistic_tolerance;
  m["outlier_margin_fraction"] = o.semantic_map.outlier_margin_fraction;
  m["outlier_refresh_interval"] = o.semantic_map.outlier_refresh_interval;
  m["icp_min_rmse_reduction"] = o.semantic_map.icp_min_rmse_reduction;
  m["object_gap"] = o.semantic_map.object_gap;
  m["min_object_fraction"] = o.semantic_map.min_object_fraction;
  m["label_evidence"] = o.semantic_map.label_evidence.enabled;
  m["evidence_depth_tolerance"] = o.semantic_map.label_evidence.depth_tolerance;
  m["evidence_depth_tolerance_quadratic"] = o.semantic_map.label_evidence.depth_tolerance_quadratic;
  root["semantic_map"] = m;
  YAML::Node f;
  f["voxel_size"] = o.fusion.voxel_grid.voxel_size;
  f["outlier_k"] = o.fusion.outlier_removal.k;
  f["outlier_std_ratio"] = o.fusion.outlier_removal.std_ratio;
  f["icp_iterations"] = o.fusion.icp.max_iterations;
  f["use_icp"] = o.fusion.use_icp;
  f["object_gap"] = o.fusion.object_gap;
  f["min_object_fraction"] = o.fusion.min_object_fraction;
  f["single_camera_object_gap"] = o.fusion.single_camera_object_gap;
  f["single_camera_min_object_fraction"] = o.fusion.single_camera_min_object_fraction;
  f["label_evidence"] = o.fusion.label_evidence.enabled;
  f["evidence_view_weighting"] = o.fusion.label_evidence.weight_by_view_angle;
  f["own_camera_votes"] = o.fusion.own_camera_votes;
  f["every_keyframes"] = o.fusion_every_keyframes;
  root["fusion"] = f;
  root["reprojection"]["closing_radius"] = o.reprojection.closing_radius;
  root["reprojection"]["occlusion_tolerance"] = o.reprojection.occlusion_tolerance;
  root["reprojection"]["occlusion_tolerance_quadratic"] = o.reprojection.occlusion_tolerance_quadratic;
  root["reprojection"]["reject_seen_through"] = o.reprojection.reject_seen_through;
  root["evaluation"]["dice_stride"] = o.evaluation.dice_stride;
  root["evaluation"]["truth_tolerance"] = o.evaluation.truth_tolerance;
  root["evaluation"]["truth_frame_stride"] = o.evaluation.truth_frame_stride;
  root["semantic_label_stride"] = o.semantic_label_stride;
  root["keyframe_max_person_fraction"] = o.keyframe_max_person_fraction;
  root["sequential"] = o.sequential;
  root["live"] = o.live;
  root["background_priority"] = o.background_priority.to_string();
  root["keyframe_worker_heap_mb"] = o.keyframe_worker_heap_mb;
  return root;
}

}  // namespace orslam::pipeline
