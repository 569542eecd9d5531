#pragma once
// `orslam run` (issue 8): all cameras of a rig sequence, each on its own thread
// (camera_stage.h: SLAM, segmentation at keyframes, semantic map), then fusion in
// the robot-base frame (fusion_stage.h; live, the keyframes' fusions follow the cameras:
// live_fusion.h), reprojection of the clouds into the evaluated frames and, where
// ground truth exists, evaluation (evaluation.h, run_outputs.h).
// Writes DESIGN.md's run outputs: DIR/<camera>/{trajectory.txt, keyframes.txt,
// table.ply, masks/{network,slam,fused}/}, DIR/global_table.ply, DIR/metrics.json,
// DIR/run.log and DIR/config.yaml (the effective configuration).
#include <filesystem>
#include <functional>
#include <optional>

#include <nlohmann/json.hpp>

#include "pipeline/calibration_from_captures.h"
#include "pipeline/pipeline_options.h"

namespace orslam::pipeline {

struct RunRequest {
  std::filesystem::path rig;  // rig sequence folder
  std::filesystem::path out;  // output folder (created)
  PipelineOptions options;
  // A file with `calibration:` X and Y (orslam calibrate --out) that replace the rig.yaml's
  // (empty: the rig.yaml's own, else its ground truth).
  std::filesystem::path calibration;
  // Calibrate from these checkerboard captures first (calibration_from_captures.h) and
  // take that calibration; excludes `calibration`.
  std::optional<CalibrationCaptures> calibrate;
  bool quiet = false;  // no progress or information lines on the terminal
  // Asked before each frame of each camera, from the cameras' threads (empty: never). Once
  // true, every camera stops reading frames and the run finishes with the frames each
  // has read: fusion, reprojection, outputs and evaluation over those (a warning each,
  // metrics.json "stopped_early"). The CLI ties it to Ctrl-C (core/stop_request.h).
  std::function<bool()> stop_early;
};

// Returns metrics.json's content. Throws orslam::Error on unusable input or options.
nlohmann::json run_pipeline(const RunRequest& request);

}  // namespace orslam::pipeline
