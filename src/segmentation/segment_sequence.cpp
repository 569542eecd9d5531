#include "segmentation/segment_sequence.h"

#include <chrono>
#include <ctime>

#include <fmt/format.h>

#include "core/error.h"
#include "core/progress.h"
#include "io/frame_list.h"
#include "io/images.h"
#include "segmentation/segmenter_config.h"

namespace orslam {

SegmentSequenceResult segment_sequence(const RigCameraStream& stream, Segmenter& segmenter,
                                       const MaskRefinementOptions& refinement,
                                       const std::map<int, std::string>& classes, const std::filesystem::path& out,
                                       bool quiet) {
  refinement.validate();
  check_segmenter_inputs(segmenter, stream);
  SegmenterNeeds needs = segmenter.needs();
  const bool score = segmenter.name() != "ground-truth";
  const cv::Size color_size(stream.camera.intrinsics.camera.width, stream.camera.intrinsics.camera.height);
  SegmentSequenceResult result;
  Progress progress("segment " + stream.camera.name, stream.frames.size(), quiet);
  for (const auto& frame : stream.frames) {
    SegmenterNeeds frame_needs = needs;
    frame_needs.labels = needs.labels || (score && !frame.labels.empty());
    try {
      const SegmenterInput input = load_segmenter_input(frame, frame_needs, color_size);
      const auto start = std::chrono::steady_clock::now();
      const std::clock_t cpu_start = std::clock();
      const cv::Mat raw = segmenter.segment(input);
      result.segment_cpu_ms.push_back(1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
      result.segment_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      const cv::Mat refined = refine_mask(raw, refinement);
      const std::string name = timestamp_file_name(frame.timestamp);
      write_png(out / "raw" / name, raw);
      write_png(out / "refined" / name, refined);
      if (score && !input.labels.empty()) {
        ++result.frames_with_ground_truth;
        for (const auto& [id, class_name] : classes) {
          if (id == kBackground) continue;
          result.dice_raw[id].push_back({name, dice_coefficient(raw, input.labels, id)});
          result.dice_refined[id].push_back({name, dice_coefficient(refined, input.labels, id)});
        }
      }
    } catch (const InputError& e) {
      result.skipped.push_back(fmt::format("frame {:.6f}: {}", frame.timestamp, e.what()));
    }
    progress.step();
  }
  progress.finish();
  return result;
}

}  // namespace orslam
