#include "calib/captures.h"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <tbb/parallel_for.h>

#include "core/error.h"

namespace orslam::calib {

void DetectionOptions::validate() const {
  board.validate();
  if (!(max_rms_px > 0.0)) throw ConfigError("max reprojection error must be positive");
}

void HandEyeOptions::validate() const {
  degeneracy.validate();
  refinement.validate();
}

std::vector<DetectedCapture> detect_captures(const std::vector<std::string>& ids,
                                             const std::vector<std::filesystem::path>& images,
                                             const PinholeCamera& camera, const DetectionOptions& options) {
  options.validate();
  camera.validate();
  if (ids.size() != images.size()) throw Error("detect_captures: ids and images differ in number");
  // Each capture's image apart from the others, in parallel: the board search is most of
  // a calibration's time (0.9 s for 80 images of four cameras on one core).
  std::vector<DetectedCapture> out(ids.size());
  tbb::parallel_for(std::size_t{0}, ids.size(), [&](std::size_t i) {
    DetectedCapture& d = out[i];
    d.id = ids[i];
    // A camera that did not see the board in a capture may have no image of it.
    const bool present = std::filesystem::exists(images[i]);
    const cv::Mat gray = present ? cv::imread(images[i].string(), cv::IMREAD_GRAYSCALE) : cv::Mat();
    if (!present) {
      d.rejected = fmt::format("no image {}", images[i].string());
      d.no_image = true;
    } else if (gray.empty()) {
      d.rejected = fmt::format("cannot read image {}", images[i].string());
    } else if (gray.cols != camera.width || gray.rows != camera.height) {
      d.rejected = fmt::format("image is {}x{}, the intrinsics {}x{}", gray.cols, gray.rows, camera.width, camera.height);
    } else if (const auto corners = detect_board(gray, options.board); !corners) {
      d.rejected = fmt::format("{}x{} board not found", options.board.cols, options.board.rows);
    } else {
      BoardPose pose = estimate_board_pose(*corners, options.board, camera);
      if (pose.rms_px > options.max_rms_px) {
        d.rejected = fmt::format("reprojection error {:.2f} px above {:.2f} px", pose.rms_px, options.max_rms_px);
      } else {
        d.board = std::move(pose);
      }
    }
  });
  return out;
}

void update_residuals(HandEyeSolution& solution, const std::vector<DetectedCapture>& detections,
                      const std::vector<Pose>& hand_from_base, const PinholeCamera& camera, const BoardSpec& board) {
  HandEyeData data;
  for (std::size_t i : solution.used) {
    data.board_from_cam.push_back(detections[i].board->cam_from_board.inverse());
    data.hand_from_base.push_back(hand_from_base[i]);
  }
  solution.residuals.clear();
  solution.mean_pnp_rms_px = 0.0;
  solution.mean_chain_rms_px = 0.0;
  const std::vector<PoseResidual> consistent = consistency(data, solution.cam_from_hand, solution.Z);
  const Pose base_from_board = solution.Z.inverse();
  for (std::size_t k = 0; k < solution.used.size(); ++k) {
    const DetectedCapture& d = detections[solution.used[k]];
    CaptureResidual r;
    r.id = d.id;
    r.pnp_rms_px = d.board->rms_px;
    r.chain_rms_px = rms(reprojection_errors(d.board->corners, board, camera,
                                             solution.cam_from_hand * data.hand_from_base[k] * base_from_board));
    r.consistency = consistent[k];
    solution.mean_pnp_rms_px += r.pnp_rms_px / static_cast<double>(solution.used.size());
    solution.mean_chain_rms_px += r.chain_rms_px / static_cast<double>(solution.used.size());
    solution.residuals.push_back(r);
  }
}

void solve_linear_hand_eye(const HandEyeData& data, const HandEyeOptions& options, HandEyeSolution& solution) {
  check_motion_diversity(data, options.degeneracy);
  solution.methods.emplace_back(options.method, solve_hand_eye(data, options.method));
  if (options.compare_all) {
    for (HandEyeMethod m : all_hand_eye_methods()) {
      if (m != options.method) solution.methods.emplace_back(m, solve_hand_eye(data, m));
    }
  }
  solution.cam_from_hand = solution.methods.front().second;
  solution.Z = constant_transform(data, solution.cam_from_hand);
}

HandEyeSolution solve_hand_eye_captures(const std::vector<DetectedCapture>& detections,
                                        const std::vector<Pose>& hand_from_base, const PinholeCamera& camera,
                                        const BoardSpec& board, const HandEyeOptions& options) {
  options.validate();
  if (detections.size() != hand_from_base.size()) throw Error("captures and robot poses differ in number");
  HandEyeSolution solution;
  HandEyeData data;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    if (!detections[i].board) continue;
    solution.used.push_back(i);
    data.board_from_cam.push_back(detections[i].board->cam_from_board.inverse());
    data.hand_from_base.push_back(hand_from_base[i]);
  }
  solve_linear_hand_eye(data, options, solution);
  if (options.refine) {
    ReprojectionInput input;
    input.board = board;
    input.hand_camera = camera;
    for (std::size_t i : solution.used) input.hand_corners.push_back(detections[i].board->corners);
    input.hand_from_base = data.hand_from_base;
    solution.refinement = refine_reprojection(input, solution.cam_from_hand, solution.Z, std::nullopt, options.refinement);
    solution.cam_from_hand = solution.refinement->cam_from_hand;
    solution.Z = solution.refinement->board_from_base;
  }
  update_residuals(solution, detections, hand_from_base, camera, board);
  return solution;
}

}  // namespace orslam::calib
