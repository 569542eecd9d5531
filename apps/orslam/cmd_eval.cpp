// `orslam eval ate|rpe|dice`: the evaluation library on files (issue 2).
#include <cstdio>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "command.h"
#include "core/error.h"
#include "eval/ate.h"
#include "eval/ate_plot.h"
#include "eval/completeness.h"
#include "eval/dice.h"
#include "eval/dice_overlay.h"
#include "eval/eval_json.h"
#include "eval/rpe.h"
#include "io/trajectory.h"

namespace orslam::cli {
namespace {

struct EvalArgs {
  std::string gt, est, plot;
  bool json = false;
  AteOptions ate;
  RpeOptions rpe;
  std::string unit = "s";
  std::vector<std::string> pred_dirs;
  std::string gt_dir, overlay_dir, image_dir;
  std::string metrics;
  int class_id = 1;
};

// A trajectory file for --gt or --est; one with no pose (empty, or comments only) is an
// error naming it, not "only 0 of 0 poses associate".
Trajectory read_poses(const std::string& path) {
  Trajectory t = read_trajectory(path);
  if (t.empty()) throw InputError(path, "holds no poses");
  return t;
}

void print_ate(const EvalArgs& a, const AteResult& ate) {
  if (a.json) {
    fmt::print("{}\n", nlohmann::json{{"ate", ate_to_json(ate, a.ate.estimate_scale)}}.dump(2));
    return;
  }
  const ErrorStatistics& e = ate.error;
  fmt::print("compared_pose_pairs {} pairs\n", e.count);
  fmt::print("absolute_translational_error.rmse {:.6f} m\n", e.rmse);
  fmt::print("absolute_translational_error.mean {:.6f} m\n", e.mean);
  fmt::print("absolute_translational_error.median {:.6f} m\n", e.median);
  fmt::print("absolute_translational_error.std {:.6f} m\n", e.std);
  fmt::print("absolute_translational_error.min {:.6f} m\n", e.min);
  fmt::print("absolute_translational_error.max {:.6f} m\n", e.max);
  if (a.ate.estimate_scale) fmt::print("scale {:.6f}\n", ate.gt_from_est.scale);
}

// The plot comes after the figures are printed: a plot that cannot be written loses none.
int run_ate(const EvalArgs& a) {
  const AteResult ate = compute_ate(read_poses(a.gt), read_poses(a.est), a.ate);
  print_ate(a, ate);
  std::fflush(stdout);
  if (!a.plot.empty()) write_ate_plot(a.plot, ate, std::filesystem::path(a.est).filename().string());
  return 0;
}

int run_rpe(EvalArgs a) {
  a.rpe.unit = parse_rpe_unit(a.unit);
  const RpeResult rpe = compute_rpe(read_poses(a.gt), read_poses(a.est), a.rpe);
  if (a.json) {
    fmt::print("{}\n", nlohmann::json{{"rpe", rpe_to_json(rpe, a.rpe)}}.dump(2));
    return 0;
  }
  fmt::print("compared_pose_pairs {} pairs (delta {} {})\n", rpe.pairs, a.rpe.delta, a.unit);
  fmt::print("translational_error.rmse {:.6f} m\n", rpe.trans_rmse);
  fmt::print("translational_error.mean {:.6f} m\n", rpe.trans_mean);
  fmt::print("rotational_error.rmse {:.6f} deg\n", rpe.rot_rmse_deg);
  fmt::print("rotational_error.mean {:.6f} deg\n", rpe.rot_mean_deg);
  return 0;
}

nlohmann::json dice_json(const DiceSummary& dice, int class_id) {
  nlohmann::json j = dice_to_json(dice);
  j["class"] = class_id;
  j["per_frame"] = dice_per_frame_json(dice);
  return j;
}

// One --pred: as before; several: one summary each (JSON: a list, each with its "pred").
// The overlays come after the figures are printed: a bad --image folder loses none.
int run_dice(const EvalArgs& a) {
  std::vector<DiceSummary> summaries;
  for (const std::string& pred : a.pred_dirs) summaries.push_back(evaluate_dice_folders(pred, a.gt_dir, a.class_id));
  if (a.json) {
    nlohmann::json j;
    if (summaries.size() == 1) {
      j = dice_json(summaries.front(), a.class_id);
    } else {
      for (std::size_t i = 0; i < summaries.size(); ++i) {
        nlohmann::json one = dice_json(summaries[i], a.class_id);
        one["pred"] = a.pred_dirs[i];
        j.push_back(one);
      }
    }
    fmt::print("{}\n", nlohmann::json{{"dice", j}}.dump(2));
  } else {
    for (std::size_t i = 0; i < summaries.size(); ++i) {
      const DiceSummary& dice = summaries[i];
      const std::string prefix = summaries.size() > 1 ? a.pred_dirs[i] + ": " : "";
      if (dice.frames == 0) {
        fmt::print("{}class {}: no DICE: no frame has the class in either mask\n", prefix, a.class_id);
      } else {
        fmt::print("{}class {}: DICE mean {:.4f} std {:.4f} median {:.4f} over {} frames\n", prefix, a.class_id,
                   dice.mean, dice.std, dice.median, dice.frames);
      }
      fmt::print("{}frames left out: {} with the class in neither mask, {} without a prediction\n", prefix,
                 dice.frames_both_empty, dice.frames_missing_prediction);
    }
  }
  std::fflush(stdout);
  if (!a.overlay_dir.empty()) {
    const std::vector<std::filesystem::path> preds(a.pred_dirs.begin(), a.pred_dirs.end());
    const std::size_t overlays = write_dice_overlays(preds, a.gt_dir, a.image_dir, a.class_id, a.overlay_dir);
    if (!a.json) fmt::print("overlays of {} frames in {}\n", overlays, a.overlay_dir);
  }
  return 0;
}

// The paper's Fig. 6 from an orslam run's metrics.json: a row per keyframe, and a plot.
int run_completeness(const EvalArgs& a) {
  const CompletenessCurve curve = read_completeness(a.metrics);
  if (a.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const CompletenessStep& s : curve.steps) {
      nlohmann::json row = {{"timestamp", s.timestamp}, {"keyframe_of", s.keyframe_of}, {"fused", s.fused}};
      for (std::size_t c = 0; c < curve.cameras.size(); ++c) row["cameras"][curve.cameras[c]] = s.cameras[c];
      rows.push_back(row);
    }
    fmt::print("{}\n", nlohmann::json{{"completeness", {{"final_fused_points", curve.final_fused_points}, {"per_keyframe", rows}}}}.dump(2));
  } else {
    fmt::print("completeness: points after each keyframe, % of the final fused cloud ({} points)\n", curve.final_fused_points);
    fmt::print("{:>9} {:>12}", "t [s]", "keyframe of");
    for (const std::string& name : curve.cameras) fmt::print(" {:>9}", name);
    fmt::print(" {:>9}\n", "fused");
    for (const CompletenessStep& s : curve.steps) {
      fmt::print("{:9.3f} {:>12}", s.timestamp - curve.steps.front().timestamp, s.keyframe_of);
      for (double c : s.cameras) fmt::print(" {:8.1f}%", 100.0 * c);
      fmt::print(" {:8.1f}%\n", 100.0 * s.fused);
    }
  }
  std::fflush(stdout);
  if (!a.plot.empty()) {
    write_completeness_plot(a.plot, curve, std::filesystem::path(a.metrics).parent_path().filename().string());
    if (!a.json) fmt::print("plot: {}\n", a.plot);
  }
  return 0;
}

void add_trajectory_options(CLI::App& sub, EvalArgs& a) {
  sub.add_option("--gt", a.gt, "ground-truth trajectory (TUM format)")->required()->check(CLI::ExistingFile);
  sub.add_option("--est", a.est, "estimated trajectory (TUM format)")->required()->check(CLI::ExistingFile);
  sub.add_flag("--json", a.json, "print JSON");
}

const CommandRegistration kEval{
    "eval", "Evaluate trajectories (ATE, RPE), segmentations (DICE) and a run's reconstruction completeness", [](CLI::App& app) -> CommandAction {
      auto args = std::make_shared<EvalArgs>();
      app.require_subcommand(1);
      CLI::App* ate = app.add_subcommand("ate", "absolute trajectory error after rigid (or Sim(3)) alignment");
      add_trajectory_options(*ate, *args);
      ate->add_option("--max-diff", args->ate.max_difference, "max timestamp difference for association (s)")
          ->capture_default_str();
      ate->add_option("--offset", args->ate.offset, "time offset added to the estimate (s)")->capture_default_str();
      ate->add_flag("--scale", args->ate.estimate_scale, "estimate a Sim(3) alignment (monocular)");
      ate->add_option("--plot", args->plot, "write a plot (.svg or .png)");
      CLI::App* rpe = app.add_subcommand("rpe", "relative pose error over a fixed delta");
      add_trajectory_options(*rpe, *args);
      rpe->add_option("--delta", args->rpe.delta, "delta between compared poses")->capture_default_str();
      rpe->add_option("--unit", args->unit, "unit of delta: s (seconds), f (frames), m (metres travelled)")
          ->check(CLI::IsMember({"s", "f", "m"}))
          ->capture_default_str();
      rpe->add_option("--max-diff", args->rpe.max_difference, "max timestamp difference for association (s)")
          ->capture_default_str();
      rpe->add_option("--offset", args->rpe.offset, "time offset added to the estimate (s)")->capture_default_str();
      CLI::App* dice = app.add_subcommand("dice", "DICE of one class between folders of label PNGs");
      dice->add_option("--pred", args->pred_dirs, "predicted label PNGs (repeat to compare several, e.g. masks/network, masks/fused)")
          ->required();
      dice->add_option("--gt", args->gt_dir, "ground-truth label PNGs (same file names)")->required();
      dice->add_option("--class", args->class_id, "class id (1 = or_table, 2 = human)")->required();
      dice->add_flag("--json", args->json, "print JSON");
      CLI::Option* overlay = dice->add_option("--overlay", args->overlay_dir,
                       "write DIR/<frame>.png: each prediction against the ground truth (green: both, red: only predicted, "
                       "blue: missed), side by side");
      dice->add_option("--image", args->image_dir, "with --overlay: the frames' images beneath (e.g. cameras/<name>/ir)")
          ->needs(overlay);
      CLI::App* completeness = app.add_subcommand(
          "completeness", "reconstruction completeness after each keyframe (the paper's Fig. 6) of an orslam run");
      completeness->add_option("--metrics", args->metrics, "the run's metrics.json")->required();
      completeness->add_option("--plot", args->plot, "write a plot (.svg or .png)");
      completeness->add_flag("--json", args->json, "print JSON");
      return [args, ate, rpe, dice, completeness] {
        if (ate->parsed()) return run_ate(*args);
        if (rpe->parsed()) return run_rpe(*args);
        if (dice->parsed()) return run_dice(*args);
        if (completeness->parsed()) return run_completeness(*args);
        return 1;
      };
    }};

}  // namespace
}  // namespace orslam::cli
