#include "pipeline/pipeline_options.h"

#include <fmt/format.h>

#include "core/error.h"
#include "io/yaml_section.h"
#include "io/yaml_util.h"

namespace orslam::pipeline {
namespace {

// Field tables of the pipeline's own sections, shared by the reader and the writer. The
// steps Algorithms 1 and 2 share sit under the same keys in semantic_map: and fusion:.
template <typename CloudOptions, typename Visitor>
void visit_cloud_steps(CloudOptions& c, Visitor&& v) {
  v("voxel_size", c.voxel_grid.voxel_size);
  v("outlier_k", c.outlier_removal.k);
  v("outlier_std_ratio", c.outlier_removal.std_ratio);
  v("outlier_corner_floor", c.outlier_corner_floor);
  v("icp_iterations", c.icp.max_iterations);
  v("use_icp", c.use_icp);
  v("object_gap", c.objects.gap);
  v("min_object_fraction", c.objects.min_fraction);
  v("far_object_gap", c.objects.far_gap);
  v("far_min_object_fraction", c.objects.far_min_fraction);
  v("label_evidence", c.label_evidence.enabled);
}

template <typename Visitor>
void visit_semantic_map(recon::SemanticMapOptions& m, Visitor&& v) {
  visit_cloud_steps(m, v);
  v("pixel_stride", m.back_projection.pixel_stride);
  v("icp_min_rmse_reduction", m.icp_min_rmse_reduction);
  v("outlier_statistic_tolerance", m.outlier_statistic_tolerance);
  v("outlier_margin_fraction", m.outlier_margin_fraction);
  v("outlier_refresh_interval", m.outlier_refresh_interval);
  v("evidence_depth_tolerance", m.label_evidence.depth_tolerance);
  v("evidence_depth_tolerance_quadratic", m.label_evidence.depth_tolerance_quadratic);
}

template <typename Visitor>
void visit_fusion(PipelineOptions& o, Visitor&& v) {
  visit_cloud_steps(o.fusion, v);
  v("single_camera_object_gap", o.fusion.single_camera_object_gap);
  v("single_camera_min_object_fraction", o.fusion.single_camera_min_object_fraction);
  v("single_camera_outlier_removal", o.fusion.single_camera_outlier_removal);
  v("evidence_view_weighting", o.fusion.label_evidence.weight_by_view_angle);
  v("own_camera_votes", o.fusion.own_camera_votes);
  v("every_keyframes", o.fusion_every_keyframes);
  v("max_views_per_camera", o.fusion_max_views_per_camera);
}

template <typename Visitor>
void visit_reprojection(recon::ReprojectionOptions& r, Visitor&& v) {
  v("closing_radius", r.closing_radius);
  v("occlusion_tolerance", r.occlusion_tolerance);
  v("occlusion_tolerance_quadratic", r.occlusion_tolerance_quadratic);
  v("reject_seen_through", r.reject_seen_through);
  v("splat_depth_gap", r.splat_depth_gap);
}

template <typename Visitor>
void visit_table(fusion::TableSideOptions& t, Visitor&& v) {
  v("known_length", t.known_length);
  v("known_width", t.known_width);
  v("side_beyond", t.beyond);
  v("side_spacing", t.spacing);
  v("side_corner_margin", t.corner_margin);
  v("side_depth_margin", t.depth_margin);
  v("side_min_seen_fraction", t.min_seen_fraction);
}

template <typename Visitor>
void visit_evaluation(EvaluationOptions& e, Visitor&& v) {
  v("dice_stride", e.dice_stride);
  v("truth_tolerance", e.truth_tolerance);
  v("truth_frame_stride", e.truth_frame_stride);
}

// The top level's own keys (background_priority, a text, is read and written apart).
template <typename Visitor>
void visit_top_level(PipelineOptions& o, Visitor&& v) {
  v("semantic_label_stride", o.semantic_label_stride);
  v("keyframe_max_person_fraction", o.keyframe_max_person_fraction);
  v("final_keyframe", o.final_keyframe);
  v("sequential", o.sequential);
  v("live", o.live);
  v("fuse_during_run", o.fuse_during_run);
  v("fuse_during_run_beyond_s", o.fuse_during_run_beyond_s);
  v("keyframe_worker_heap_mb", o.keyframe_worker_heap_mb);
}

}  // namespace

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
  if (fusion_max_views_per_camera < 0) throw ConfigError("fusion.max_views_per_camera must be >= 0 (0: all keyframes)");
  if (semantic_label_stride < 0) throw ConfigError("semantic_label_stride must be >= 0 (0: keyframes only)");
  if (!(keyframe_max_person_fraction >= 0.0 && keyframe_max_person_fraction <= 1.0)) {
    throw ConfigError(fmt::format("keyframe_max_person_fraction = {} must lie in [0, 1]", keyframe_max_person_fraction));
  }
  if (live && sequential) throw ConfigError("live and sequential exclude each other (live runs the cameras threaded)");
  if (fuse_during_run && sequential) {
    throw ConfigError("fuse_during_run and sequential exclude each other (the fusion follows the cameras' threads)");
  }
  if (!(fuse_during_run_beyond_s >= 0.0)) {
    throw ConfigError(fmt::format("fuse_during_run_beyond_s = {} must be >= 0 (0: never on its own)", fuse_during_run_beyond_s));
  }
  background_priority.validate("background_priority");
  if (keyframe_worker_heap_mb < 0 || keyframe_worker_heap_mb > 4096) {
    throw ConfigError(fmt::format("keyframe_worker_heap_mb = {} must lie in [0, 4096]", keyframe_worker_heap_mb));
  }
  table.validate();
  table_sides.validate();
  reprojection.validate();
  evaluation.validate();
}

PipelineOptions read_pipeline_options(const std::filesystem::path& file) {
  PipelineOptions o;
  YamlSection root(load_yaml_file(file), file);
  o.slam = slam::read_slam_options(root, o.slam);
  YamlSection segmenter = root.section("segmenter");
  o.segmenter = segmenter_config_from_yaml(segmenter);  // absent: the defaults
  YamlSection m = root.section("semantic_map"), f = root.section("fusion"), r = root.section("reprojection"),
              e = root.section("evaluation"), t = root.section("table");
  visit_semantic_map(o.semantic_map, yaml_reader(m));
  visit_fusion(o, yaml_reader(f));
  visit_reprojection(o.reprojection, yaml_reader(r));
  visit_evaluation(o.evaluation, yaml_reader(e));
  visit_table(o.table_sides, yaml_reader(t));
  visit_top_level(o, yaml_reader(root));
  if (root.has("background_nice")) {
    throw root.error_at("background_nice", "background_nice is now background_priority: idle or a nice value 0..19");
  }
  read_thread_priority(root, "background_priority", o.background_priority);
  for (const YamlSection* section : {&root, &m, &f, &r, &e, &t}) section->reject_unknown_keys();
  o.reprojection.point_spacing = o.semantic_map.voxel_grid.voxel_size;
  try {
    o.validate();
  } catch (const ConfigError& error) {
    throw ConfigError(file.string() + ": " + error.what());
  }
  return o;
}

YAML::Node pipeline_options_to_yaml(const PipelineOptions& options) {
  PipelineOptions o = options;  // the field tables take mutable fields
  YAML::Node root = slam::slam_options_to_yaml(o.slam);
  root["segmenter"] = segmenter_config_to_yaml(o.segmenter);
  YAML::Node m, f, r, e, t;
  visit_semantic_map(o.semantic_map, yaml_writer(m));
  visit_fusion(o, yaml_writer(f));
  visit_reprojection(o.reprojection, yaml_writer(r));
  visit_evaluation(o.evaluation, yaml_writer(e));
  visit_table(o.table_sides, yaml_writer(t));
  root["semantic_map"] = m;
  root["fusion"] = f;
  root["reprojection"] = r;
  root["table"] = t;
  root["evaluation"] = e;
  visit_top_level(o, yaml_writer(root));
  root["background_priority"] = o.background_priority.to_string();
  return root;
}

}  // namespace orslam::pipeline
