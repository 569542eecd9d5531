#pragma once
// What `orslam run` keeps of a finished run (DESIGN.md's run outputs): per camera its
// trajectory.txt, keyframes.txt, table.ply and masks/{network,slam,fused}/, then
// global_table.ply, and metrics.json's content: tracking counts, ATE and RPE, DICE
// where the sequence has labels, the completeness curve (the paper's Fig. 6), the
// table per keyframe, the fusion's alignment, the fused cloud's accuracy against the
// true table and the stages' timing (issue 8's keys).
#include <filesystem>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/rig.h"
#include "pipeline/camera_stage.h"
#include "pipeline/evaluation.h"
#include "pipeline/fusion_stage.h"
#include "pipeline/pipeline_options.h"
#include "pipeline/run_log.h"
#include "segmentation/segmenter.h"

namespace orslam::pipeline {

// The pipeline's results, per camera in rig order.
struct RunResults {
  const RigSequence& sequence;
  const std::vector<CameraResult>& cameras;
  const FusedMap& fused;
  const std::vector<std::vector<FrameMasks>>& masks;  // the evaluated frames
};

// A table's plane, box, pose and sides seen, as metrics.json's "table" holds them.
nlohmann::json table_json(const fusion::TableGeometry& table);

// Wall time of the pipeline's stages.
struct StageSeconds {
  double cameras = 0.0, fusion = 0.0, reprojection = 0.0;
  double pipeline = 0.0;  // all three
};

// Removes what an earlier run into out left that this one may not write again: the
// cameras' masks (another stride or sequence names other frames), report.html and
// report/ (written only with --report), tables.jsonl (only when fusing during the run).
void remove_earlier_run_outputs(const std::filesystem::path& out, const std::vector<std::string>& cameras);

// Writes the files into out and returns metrics.json's "cameras", "completeness",
// "table", "fusion", "accuracy" and "timing" (with the evaluation's own time in
// timing.evaluation_s), with a progress line (unless the log is quiet). segmenters: one
// per camera, for the network on evaluated frames that were no keyframes.
nlohmann::json write_run_outputs(const std::filesystem::path& out, const RunResults& results,
                                 const std::vector<std::unique_ptr<Segmenter>>& segmenters,
                                 const PipelineOptions& options, const StageSeconds& seconds, RunLog& log);

}  // namespace orslam::pipeline
