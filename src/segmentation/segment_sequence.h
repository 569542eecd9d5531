#pragma once
// Segments every frame of one camera stream, refines the masks by opening and
// writes OUT/raw/<timestamp>.png and OUT/refined/<timestamp>.png; scores both
// against the stream's ground-truth labels where it has them.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "io/rig.h"
#include "eval/dice.h"
#include "segmentation/mask_refinement.h"
#include "segmentation/segmenter.h"

namespace orslam {

struct SegmentSequenceResult {
  std::vector<double> segment_ms;      // per segmented frame, segment() only (no file I/O), wall clock
  std::vector<double> segment_cpu_ms;  // the same in process CPU time (all threads): on a shared
                                       // machine the wall clock also counts other processes' turns
  std::vector<std::string> skipped;  // one message per frame that could not be read
  // Per-frame DICE by label id (eval/dice.h; summarize_dice gives mean/median).
  std::map<int, std::vector<FrameDice>> dice_raw;
  std::map<int, std::vector<FrameDice>> dice_refined;
  std::size_t frames_with_ground_truth = 0;
};

// DICE is counted for every non-background id of `classes` (rig.yaml's classes).
// Throws ConfigError when the stream lacks an input the segmenter reads. A frame
// whose images cannot be read is skipped and named in `skipped`.
SegmentSequenceResult segment_sequence(const RigCameraStream& stream, Segmenter& segmenter,
                                       const MaskRefinementOptions& refinement,
                                       const std::map<int, std::string>& classes, const std::filesystem::path& out,
                                       bool quiet = false);

}  // namespace orslam
