// orslam calibrate: hand-eye X and robot-world Y of a rig sequence (DESIGN.md, issue 5), and
// `calibrate handeye` for any robot from checkerboard images or plain pose pairs.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <regex>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "calib/captures.h"
#include "calib/handeye_io.h"
#include "calib/refine.h"
#include "calib/rig_calibration.h"
#include "command.h"
#include "core/error.h"
#include "core/text_parse.h"
#include "io/rig.h"

namespace {

using namespace orslam;
using namespace orslam::calib;
using nlohmann::json;

constexpr double kDeg = 180.0 / std::numbers::pi;

json tq_json(const Pose& pose) {
  const auto tq = pose_to_tq(pose);
  return json(std::vector<double>(tq.begin(), tq.end()));
}

void print_transform(const std::string& name, const Pose& pose) {
  const Eigen::Matrix4d m = pose.matrix();
  fmt::print("{} =\n", name);
  for (int r = 0; r < 4; ++r) fmt::print("  [{:12.8f} {:12.8f} {:12.8f} {:12.8f}]\n", m(r, 0), m(r, 1), m(r, 2), m(r, 3));
  const auto tq = pose_to_tq(pose);
  fmt::print("  translation [m]        {:.6f} {:.6f} {:.6f}\n", tq[0], tq[1], tq[2]);
  fmt::print("  quaternion [x y z w]   {:.8f} {:.8f} {:.8f} {:.8f}\n", tq[3], tq[4], tq[5], tq[6]);
  // Z-Y-X (yaw about z, then pitch about y, then roll about x): R = Rz(yaw) Ry(pitch) Rx(roll).
  const Eigen::Matrix3d r = pose.linear();
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  fmt::print("  roll pitch yaw [deg]   {:.4f} {:.4f} {:.4f}   (R = Rz(yaw) Ry(pitch) Rx(roll))\n", roll * kDeg,
             pitch * kDeg, yaw * kDeg);
}

HandEyeMethod method_from_cli(const std::string& name) {
  if (name == "all") return HandEyeMethod::andreff;
  return parse_hand_eye_method(name);
}

void print_rejections(const std::vector<DetectedCapture>& detections, const std::string& camera) {
  for (const DetectedCapture& d : detections) {
    if (!d.rejected.empty()) fmt::print("left out: {} capture {}: {}\n", camera, d.id, d.rejected);
  }
}

void print_capture_table(const HandEyeSolution& s) {
  fmt::print("{:>12} {:>12} {:>14} {:>12} {:>12}\n", "capture", "pnp rms px", "chain rms px", "AX-XB deg", "AX-XB mm");
  for (const CaptureResidual& r : s.residuals) {
    fmt::print("{:>12} {:12.3f} {:14.3f} {:12.4f} {:12.3f}\n", r.id, r.pnp_rms_px, r.chain_rms_px, r.consistency.rotation_deg,
               r.consistency.translation_mm);
  }
  fmt::print("{:>12} {:12.3f} {:14.3f}\n", "mean", s.mean_pnp_rms_px, s.mean_chain_rms_px);
}

// Methods side by side, each as the output transform (`invert`: X^-1) and its difference to the first.
json print_method_table(const std::vector<std::pair<HandEyeMethod, Pose>>& methods, const Pose& chosen,
                        const std::string& output_name, bool quiet) {
  json out = json::array();
  if (!quiet) {
    fmt::print("{:>12} {:>10} {:>10} {:>10} {:>12} {:>12}   ({} translation; difference to the result)\n", "method", "tx",
               "ty", "tz", "diff deg", "diff mm", output_name);
  }
  for (const auto& [method, x] : methods) {
    const Pose t = x.inverse();
    const PoseResidual d = pose_error(t, chosen.inverse());
    if (!quiet) {
      fmt::print("{:>12} {:10.5f} {:10.5f} {:10.5f} {:12.4f} {:12.3f}\n", method_name(method), t.translation().x(),
                 t.translation().y(), t.translation().z(), d.rotation_deg, d.translation_mm);
    }
    out.push_back({{"method", method_name(method)}, {output_name, tq_json(t)}, {"diff_rotation_deg", d.rotation_deg},
                   {"diff_translation_mm", d.translation_mm}});
  }
  return out;
}

json residuals_json(const HandEyeSolution& s) {
  json out = json::array();
  for (const CaptureResidual& r : s.residuals) {
    out.push_back({{"id", r.id}, {"pnp_rms_px", r.pnp_rms_px}, {"chain_rms_px", r.chain_rms_px},
                   {"axxb_rotation_deg", r.consistency.rotation_deg}, {"axxb_translation_mm", r.consistency.translation_mm}});
  }
  return out;
}

// Per capture of a camera placed through the board (Y, or a further camera's pose): its
// corners' rms through the chain, and how far that capture's sample lies from the mean.
void print_chain_captures(const std::vector<std::string>& ids, const std::vector<double>& chain_rms_px,
                          const std::vector<PoseResidual>& consistency, const char* sample) {
  fmt::print("{:>12} {:>14} {:>12} {:>12}\n", "capture", "chain rms px", fmt::format("{} deg", sample),
             fmt::format("{} mm", sample));
  for (std::size_t k = 0; k < ids.size(); ++k) {
    fmt::print("{:>12} {:14.3f} {:12.4f} {:12.3f}\n", ids[k], chain_rms_px[k], consistency[k].rotation_deg,
               consistency[k].translation_mm);
  }
}

json chain_captures_json(const std::vector<std::string>& ids, const std::vector<double>& chain_rms_px,
                         const std::vector<PoseResidual>& consistency) {
  json out = json::array();
  for (std::size_t k = 0; k < ids.size(); ++k) {
    out.push_back({{"id", ids[k]}, {"chain_rms_px", chain_rms_px[k]}, {"rotation_deg", consistency[k].rotation_deg},
                   {"translation_mm", consistency[k].translation_mm}});
  }
  return out;
}

json rejected_json(const std::vector<DetectedCapture>& detections) {
  json out = json::array();
  for (const DetectedCapture& d : detections) {
    if (!d.rejected.empty()) out.push_back({{"id", d.id}, {"reason", d.rejected}});
  }
  return out;
}

// --- orslam calibrate --rig -------------------------------------------------------------

struct RigArgs {
  std::string rig, out, board, method = "andreff";
  double square = 0.0;
  double max_rms_px = 1.0;
  bool refine = false;
};

int run_rig(const RigArgs& a) {
  if (a.rig.empty()) throw ConfigError("calibrate needs --rig DIR (or the handeye subcommand)");
  if (a.out.empty()) throw ConfigError("calibrate --rig needs --out rig.yaml");
  // Before the work, not after it: --out names the file to write.
  if (std::filesystem::is_directory(a.out)) throw InputError(a.out, "is a folder; --out names the rig.yaml to write");
  const std::filesystem::path dir = a.rig;
  RigConfig config = read_rig_yaml(dir / "rig.yaml");
  RigCalibrationOptions options;
  // Board: --board/--square, else rig.yaml's ground_truth, else 9x6 of 25 mm.
  const auto& gt = config.ground_truth;
  options.detection.board = rig_board(config, a.board, a.square);
  options.detection.max_rms_px = a.max_rms_px;
  options.hand_eye.method = method_from_cli(a.method);
  options.hand_eye.compare_all = a.method == "all";
  options.hand_eye.refine = a.refine;
  const RigCalibrationResult r = calibrate_rig(dir, config, options);

  fmt::print("board {}x{} inner corners, {:.4f} m squares; {} captures\n", options.detection.board.cols,
             options.detection.board.rows, options.detection.board.square, r.captures.size());
  print_rejections(r.op_detections, r.op_camera);
  if (r.base_camera) print_rejections(r.base_detections, *r.base_camera);
  fmt::print("\nhand-eye X from camera '{}' ({} of {} captures):\n", r.op_camera, r.hand_eye.used.size(), r.captures.size());
  print_capture_table(r.hand_eye);
  if (r.hand_eye.methods.size() > 1) {
    fmt::print("\n");
    print_method_table(r.hand_eye.methods, r.hand_eye.methods.front().second, "op_from_cam_op", false);
  }
  if (r.hand_eye.refinement) {
    fmt::print("\nrefinement (Ceres, all corners, robot poses as noisy measurements): rms through the measured kinematics {:.3f} px -> {:.3f} px{}\n", r.hand_eye.refinement->initial_rms_px,
               r.hand_eye.refinement->final_rms_px, r.hand_eye.refinement->converged ? "" : " (not converged)");
  }
  fmt::print("\n");
  print_transform("X_cam_op_from_op", r.hand_eye.cam_from_hand);
  if (r.Y) {
    fmt::print("\nrobot-world Y from camera '{}' ({} shared captures):\n", *r.base_camera, r.y_capture_ids.size());
    print_chain_captures(r.y_capture_ids, r.base_chain_rms_px, r.y_consistency, "Y_i");
    print_transform("Y_cam_base_from_base", *r.Y);
  } else if (r.base_camera) {
    fmt::print("\nno robot-world Y: '{}' saw the board in none of the captures '{}' used; X written alone\n",
               *r.base_camera, r.op_camera);
  }
  for (const MountCameraCalibration& c : r.others) {
    print_rejections(c.detections, c.camera);
    const char* mount = c.mount == Mount::op ? "op" : "base";
    if (!c.cam_from_mount) {
      fmt::print("\ncamera '{}' ({}) saw the board in no capture: it gets no pose (it takes no part in the fusion)\n",
                 c.camera, mount);
      continue;
    }
    fmt::print("\ncamera '{}' on mount {} through board_from_base ({} captures):\n", c.camera, mount, c.capture_ids.size());
    print_chain_captures(c.capture_ids, c.chain_rms_px, c.consistency, "sample");
    print_transform(fmt::format("{}: cam_from_{}", c.camera, mount), *c.cam_from_mount);
  }
  json truth_errors;
  if (gt) {
    fmt::print("\nerror against ground truth:\n");
    const auto report = [&](const std::string& name, const std::optional<Pose>& estimate, const std::optional<Pose>& truth) {
      if (!estimate || !truth) return;
      const PoseResidual e = pose_error(*estimate, *truth);
      fmt::print("  {:<22} {:8.3f} mm {:8.4f} deg\n", name, e.translation_mm, e.rotation_deg);
      truth_errors[name] = {{"translation_mm", e.translation_mm}, {"rotation_deg", e.rotation_deg}};
    };
    report("X_cam_op_from_op", r.hand_eye.cam_from_hand, gt->X_cam_op_from_op);
    report("Y_cam_base_from_base", r.Y, gt->Y_cam_base_from_base);
    for (const MountCameraCalibration& c : r.others) {
      const auto truth = gt->cam_from_mount.find(c.camera);
      if (truth != gt->cam_from_mount.end()) report(c.camera, c.cam_from_mount, std::optional<Pose>(truth->second));
    }
  }

  config.calibration = rig_extrinsics(r);
  const std::filesystem::path out = a.out;
  write_rig_yaml(out, config);
  json residuals = {{"op_camera", r.op_camera},
                    {"method", a.method},
                    {"refined", a.refine},
                    {"X_cam_op_from_op", tq_json(r.hand_eye.cam_from_hand)},
                    {"board_from_base", tq_json(r.hand_eye.Z)},
                    {"captures", residuals_json(r.hand_eye)},
                    {"left_out", rejected_json(r.op_detections)},
                    {"mean_pnp_rms_px", r.hand_eye.mean_pnp_rms_px},
                    {"mean_chain_rms_px", r.hand_eye.mean_chain_rms_px}};
  if (r.hand_eye.methods.size() > 1) residuals["methods"] = print_method_table(r.hand_eye.methods, r.hand_eye.cam_from_hand, "op_from_cam_op", true);
  if (r.Y) {
    residuals["base_camera"] = *r.base_camera;
    residuals["Y_cam_base_from_base"] = tq_json(*r.Y);
    residuals["y_captures"] = chain_captures_json(r.y_capture_ids, r.base_chain_rms_px, r.y_consistency);
    residuals["base_left_out"] = rejected_json(r.base_detections);
  }
  for (const MountCameraCalibration& c : r.others) {
    json& entry = residuals["cameras"][c.camera] = {{"mount", c.mount == Mount::op ? "op" : "base"},
                                                   {"left_out", rejected_json(c.detections)}};
    if (!c.cam_from_mount) continue;
    entry["cam_from_mount"] = tq_json(*c.cam_from_mount);
    entry["captures"] = chain_captures_json(c.capture_ids, c.chain_rms_px, c.consistency);
  }
  if (!truth_errors.is_null()) residuals["error_vs_ground_truth"] = truth_errors;
  const std::filesystem::path residual_path = out.parent_path() / (out.stem().string() + "_residuals.json");
  write_text_file(residual_path, residuals.dump(2) + "\n");
  fmt::print("\nwrote {} and {}\n", out.string(), residual_path.string());
  return 0;
}

// --- orslam calibrate handeye -------------------------------------------------------------

struct HandEyeArgs {
  std::string captures, intrinsics, pairs, board = "9x6", method = "andreff";
  double square = 0.0;
  double max_rms_px = 1.0;
  bool eye_to_hand = false;
  bool eye_in_hand = false;
  bool refine = false;
  bool json_out = false;
  PoseNoise noise;
};

// ViSP folders may say "square size: 0.0236 m" in chessboard-data.txt.
std::optional<double> visp_square_size(const std::filesystem::path& dir) {
  const auto file = dir / "chessboard-data.txt";
  if (!std::filesystem::exists(file)) return std::nullopt;
  const std::string text = read_text_file(file);
  std::smatch m;
  double v = 0.0;
  if (std::regex_search(text, m, std::regex(R"(square size:\s*([0-9.eE+-]+))")) && parse_double(m[1].str(), v)) return v;
  return std::nullopt;
}

// Eye-in-hand: S_i = board_from_cam, T_i = flange_from_base, X = cam_from_flange.
// Eye-to-hand: S_i = board_from_cam, T_i = base_from_flange, X = cam_from_base.
Pose hand_from_base_of(const Pose& base_from_flange, bool eye_to_hand) {
  return eye_to_hand ? base_from_flange : base_from_flange.inverse();
}

int run_handeye(const HandEyeArgs& a) {
  if (a.eye_in_hand && a.eye_to_hand) throw ConfigError("choose one of --eye-in-hand and --eye-to-hand");
  if (a.pairs.empty() == a.captures.empty()) throw ConfigError("calibrate handeye needs exactly one of --captures LIST and --pairs FILE");
  const bool to_hand = a.eye_to_hand;
  const std::string output_name = to_hand ? "base_from_cam" : "flange_from_cam";
  const std::string board_name = to_hand ? "flange_from_board" : "base_from_board";
  const bool quiet = a.json_out;
  HandEyeOptions options;
  options.method = method_from_cli(a.method);
  options.compare_all = a.method == "all";
  options.refine = a.refine;
  json out = {{"mode", to_hand ? "eye_to_hand" : "eye_in_hand"}, {"method", a.method}, {"refined", a.refine}};
  HandEyeSolution solution;

  if (!a.pairs.empty()) {
    const std::vector<PosePair> pairs = read_pose_pairs(a.pairs);
    HandEyeData data;
    for (const PosePair& p : pairs) {
      data.board_from_cam.push_back(p.cam_from_board.inverse());
      data.hand_from_base.push_back(hand_from_base_of(p.base_from_flange, to_hand));
    }
    solve_linear_hand_eye(data, options, solution);
    if (a.refine) {
      const PosePairRefinement r = refine_pose_pairs(data, solution.cam_from_hand, a.noise);
      solution.cam_from_hand = r.cam_from_hand;
      solution.Z = r.Z;
      out["refinement"] = {{"initial_cost", r.initial_cost}, {"final_cost", r.final_cost}};
    }
    const auto consistent = consistency(data, solution.cam_from_hand, solution.Z);
    for (std::size_t i = 0; i < consistent.size(); ++i) {
      solution.residuals.push_back({fmt::format("{}", i + 1), 0.0, 0.0, consistent[i]});
    }
    if (!quiet) {
      fmt::print("{} pose pairs ({})\n{:>8} {:>12} {:>12}\n", pairs.size(), to_hand ? "eye-to-hand" : "eye-in-hand", "pair",
                 "AX-XB deg", "AX-XB mm");
      for (const CaptureResidual& r : solution.residuals) {
        fmt::print("{:>8} {:12.4f} {:12.3f}\n", r.id, r.consistency.rotation_deg, r.consistency.translation_mm);
      }
    }
    json res = json::array();
    for (const CaptureResidual& r : solution.residuals) {
      res.push_back({{"id", r.id}, {"axxb_rotation_deg", r.consistency.rotation_deg},
                     {"axxb_translation_mm", r.consistency.translation_mm}});
    }
    out["residuals"] = res;
  } else {
    if (a.intrinsics.empty()) throw ConfigError("calibrate handeye --captures needs --intrinsics FILE");
    const PinholeCamera camera = read_camera_file(a.intrinsics);
    const bool visp = is_visp_capture_folder(a.captures);
    const std::vector<RobotCapture> captures = visp ? read_visp_captures(a.captures) : read_capture_list(a.captures);
    double square = a.square;
    if (!(square > 0.0) && visp) square = visp_square_size(a.captures).value_or(0.0);
    if (!(square > 0.0)) throw ConfigError("calibrate handeye needs --square M (the board's square size in metres)");
    DetectionOptions detection;
    detection.board = parse_board_size(a.board, square);
    detection.max_rms_px = a.max_rms_px;
    std::vector<std::string> ids;
    std::vector<std::filesystem::path> images;
    std::vector<Pose> hand_from_base;
    for (const RobotCapture& c : captures) {
      ids.push_back(c.id);
      images.push_back(c.image);
      hand_from_base.push_back(hand_from_base_of(c.base_from_flange, to_hand));
    }
    const std::vector<DetectedCapture> detections = detect_captures(ids, images, camera, detection);
    if (!quiet) {
      fmt::print("{} captures ({}), board {}x{} of {:.4f} m\n", captures.size(), to_hand ? "eye-to-hand" : "eye-in-hand",
                 detection.board.cols, detection.board.rows, square);
      print_rejections(detections, "camera");
    }
    solution = solve_hand_eye_captures(detections, hand_from_base, camera, detection.board, options);
    if (!quiet) print_capture_table(solution);
    out["residuals"] = residuals_json(solution);
    out["left_out"] = rejected_json(detections);
    out["mean_pnp_rms_px"] = solution.mean_pnp_rms_px;
    out["mean_reprojection_px"] = solution.mean_chain_rms_px;
    if (solution.refinement) {
      out["refinement"] = {{"initial_rms_px", solution.refinement->initial_rms_px},
                           {"final_rms_px", solution.refinement->final_rms_px},
                           {"converged", solution.refinement->converged}};
      if (!quiet) {
        fmt::print("refinement (Ceres, all corners, robot poses as noisy measurements): rms through the measured kinematics {:.3f} px -> {:.3f} px\n", solution.refinement->initial_rms_px,
                   solution.refinement->final_rms_px);
      }
    }
  }
  if (!quiet) fmt::print("\n");
  out["methods"] = print_method_table(solution.methods, solution.cam_from_hand, output_name, quiet || solution.methods.size() < 2);
  const Pose result = solution.cam_from_hand.inverse();
  out[output_name] = tq_json(result);
  out[board_name] = tq_json(solution.Z.inverse());
  if (quiet) {
    fmt::print("{}\n", out.dump(2));
  } else {
    fmt::print("\n");
    print_transform(output_name, result);
    print_transform(board_name + " (board pose)", solution.Z.inverse());
  }
  return 0;
}

const orslam::cli::CommandRegistration kCalibrate{
    "calibrate", "Hand-eye X, robot-world Y and further cameras' poses from checkerboard captures (rig or any robot)", [](CLI::App& sub) {
      auto rig = std::make_shared<RigArgs>();
      sub.add_option("--rig", rig->rig, "rig sequence folder (rig.yaml, calibration/captures.txt, calibration/<camera>/<id>.png)");
      sub.add_option("--board", rig->board, "inner corners COLSxROWS (default: rig.yaml ground_truth, else 9x6)");
      sub.add_option("--square", rig->square, "square size in metres (default: rig.yaml ground_truth, else 0.025)")
          ->check(cli::positive_number());
      sub.add_option("--method", rig->method, "andreff|tsai|park|horaud|cv_andreff|daniilidis|all")->capture_default_str();
      sub.add_flag("--refine", rig->refine, "joint Ceres refinement of X, Y and the board pose on all corners");
      sub.add_option("--max-reproj", rig->max_rms_px, "leave out captures whose PnP rms error (px) is above this")
          ->capture_default_str();
      sub.add_option("--out", rig->out, "output rig.yaml (a copy with calibration:), plus <stem>_residuals.json");

      CLI::App* he = sub.add_subcommand("handeye", "Hand-eye calibration of any robot from images or pose pairs");
      auto h = std::make_shared<HandEyeArgs>();
      he->add_option("--captures", h->captures,
                     "list 'image_path tx ty tz qx qy qz qw' (base_from_flange) or a ViSP folder (*_pose_rPe_N.yaml)");
      he->add_option("--intrinsics", h->intrinsics, "intrinsics YAML, or a ViSP camera .xml");
      he->add_option("--pairs", h->pairs, "14 numbers per line: base_from_flange tq, cam_from_board tq");
      he->add_option("--board", h->board, "inner corners COLSxROWS")->capture_default_str();
      he->add_option("--square", h->square, "square size in metres (ViSP folders: read from chessboard-data.txt)")
          ->check(cli::positive_number());
      he->add_flag("--eye-in-hand", h->eye_in_hand, "camera on the flange (default)");
      he->add_flag("--eye-to-hand", h->eye_to_hand, "camera fixed on the base, board on the flange");
      he->add_option("--method", h->method, "andreff|tsai|park|horaud|cv_andreff|daniilidis|all")->capture_default_str();
      he->add_flag("--refine", h->refine, "Ceres refinement (reprojection with images; noise-weighted AX=XB with --pairs)");
      he->add_option("--max-reproj", h->max_rms_px, "leave out captures whose PnP rms error (px) is above this")
          ->capture_default_str();
      he->add_option("--sigma-target-rot", h->noise.target_rotation_rad, "--pairs noise: target rotation (rad)")->capture_default_str();
      he->add_option("--sigma-target-trans", h->noise.target_translation_m, "--pairs noise: target translation (m)")->capture_default_str();
      he->add_option("--sigma-robot-rot", h->noise.robot_rotation_rad, "--pairs noise: robot rotation (rad)")->capture_default_str();
      he->add_option("--sigma-robot-trans", h->noise.robot_translation_m, "--pairs noise: robot translation (m)")->capture_default_str();
      he->add_flag("--json", h->json_out, "print the result as JSON");
      return [rig, h, he]() { return he->parsed() ? run_handeye(*h) : run_rig(*rig); };
    }};

}  // namespace
