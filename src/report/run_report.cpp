#include "report/run_report.h"

#include <algorithm>
#include <fstream>

#include <fmt/format.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "eval/ate.h"
#include "eval/completeness.h"
#include "eval/dice.h"
#include "eval/eval_json.h"
#include "io/ply.h"
#include "io/rig.h"
#include "io/trajectory.h"
#include "report/html.h"
#include "report/metrics_values.h"
#include "report/paper_results.h"
#include "report/report_figures.h"

namespace orslam::report {
namespace {

using nlohmann::json;

constexpr const char* kStyle =
    "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
    "table{border-collapse:collapse;margin:0.5em 0 1.5em}th,td{border:1px solid #ccc;padding:0.25em 0.6em;"
    "text-align:right}th{background:#f3f3f3}td:first-child,th:first-child{text-align:left}"
    "img{max-width:100%;margin:0.3em 0}h2{margin-top:1.6em;border-bottom:1px solid #ddd}"
    ".warn{color:#a40}.note{color:#666}";

std::string number(const json& j, const std::vector<std::string>& path, double scale, const char* format) {
  const json* at = number_at(j, path);
  return format_or_dash(at ? std::optional(at->get<double>()) : std::nullopt, scale, format);
}

std::string facts_section(const json& m, const std::filesystem::path& run_dir) {
  std::string html = "<ul>\n";
  const auto item = [&](const std::string& label, const std::string& value) {
    html += "<li>" + escape_html(label) + ": " + escape_html(value) + "</li>\n";
  };
  item("sequence", m.value("sequence", "?"));
  item("output", run_dir.string());
  item("cameras", std::to_string(m.at("cameras").size()));
  item("mode", m.value("mode", "?"));
  item("segmenter", m.value("segmenter", "?"));
  item("dynamic landmarks", m.value("dynamic_mode", "?"));
  if (m.contains("calibrated_from")) {
    const json& c = m.at("calibrated_from");
    item("calibrated from", fmt::format("{} (X from {} of {} captures, Y from {})", c.value("captures_dir", "?"),
                                        c.value("hand_eye_captures", 0), c.value("captures", 0), c.value("y_captures", 0)));
  }
  const json calibration = m.value("calibration", json::object());
  for (const auto& [pose, c] : calibration.items()) {
    if (pose == "cameras" || !c.contains("source")) continue;
    const std::string error = c.contains("error_mm") ? fmt::format(" ({:.2f} mm, {:.3f}° from the truth)",
                                                                   c.at("error_mm").get<double>(), c.at("error_deg").get<double>())
                                                     : "";
    item(pose, "from " + c.at("source").get<std::string>() + error);
  }
  if (m.value("stopped_early", false)) item("stopped early", "yes: the figures cover the frames read");
  return html + "</ul>\n";
}

std::string paper_section(const json& m) {
  HtmlTable t{{"", "paper", "this run (mean over cameras)"}, {}};
  for (const PaperRow& row : paper_comparison(m)) {
    t.rows.push_back({row.table == 2 ? "table DICE, " + row.label : row.label, row.paper, row.ours});
  }
  return t.render();
}

// "within 10 mm": the run's evaluation.truth_tolerance, as metrics.json records it.
std::string within_tolerance(const json& m) {
  const json* tolerance = number_at(m, {"accuracy", "tolerance"});
  return tolerance ? fmt::format("within {:g} mm", tolerance->get<double>() * 1000.0) : "within tolerance";
}

std::string cameras_section(const json& m) {
  HtmlTable t{{"camera", "tracked", "keyframes", "relocalized", "ATE (mm)", "RPE (deg/s)", "DICE network", "DICE SLAM",
               "DICE fused", "cloud points", within_tolerance(m)},
              {}};
  for (const auto& [name, c] : m.at("cameras").items()) {
    t.rows.push_back(
        {name, fmt::format("{}/{}", c.value("tracked", 0), c.value("frames", 0)), number(c, {"keyframes"}, 1, "{:.0f}"),
         number(c, {"relocalizations"}, 1, "{:.0f}"), number(c, {"ate", "rmse"}, 1000.0, "{:.1f}"),
         number(c, {"rpe", "rot_rmse_deg"}, 1.0, "{:.2f}"), number(c, {"dice", "network", "mean"}, 1.0, "{:.3f}"),
         number(c, {"dice", "slam", "mean"}, 1.0, "{:.3f}"), number(c, {"dice", "fused", "mean"}, 1.0, "{:.3f}"),
         number(c, {"table_points"}, 1, "{:.0f}"), number(m, {"accuracy", "cameras", name}, 100.0, "{:.1f}%")});
  }
  return t.render();
}

std::string table_section(const json& m) {
  if (!m.contains("table")) {
    return fmt::format("<p class=\"warn\">No table pose: {}</p>\n", escape_html(m.value("no_table", "no fused cloud")));
  }
  const json& table = m.at("table");
  HtmlTable t{{"", "value"}, {}};
  t.rows.push_back({"fused cloud", number(m, {"fusion", "points"}, 1.0, "{:.0f} points")});
  t.rows.push_back(
      {"fused points " + within_tolerance(m) + " of the true table", number(m, {"accuracy", "fused_within_tolerance"}, 100.0, "{:.1f}%")});
  const json& size = table.at("box").at("size");
  t.rows.push_back({"box (robot-base frame)", fmt::format("{:.2f} × {:.2f} × {:.2f} m", size.at(0).get<double>(),
                                                          size.at(1).get<double>(), size.at(2).get<double>())});
  const json& pose = table.at("pose");
  t.rows.push_back({"pose: base_from_table translation (m)", fmt::format("{:.3f} {:.3f} {:.3f}", pose.at(0).get<double>(),
                                                                         pose.at(1).get<double>(), pose.at(2).get<double>())});
  std::string seen;
  const json sides = table.value("sides_seen", json::object());
  for (const auto& [side, yes] : sides.items()) {
    seen += fmt::format("{}{}{}", seen.empty() ? "" : ", ", side, yes.get<bool>() ? "" : " (not seen to its end)");
  }
  if (!seen.empty()) t.rows.push_back({"sides", seen});
  if (table.contains("error")) {
    const json& e = table.at("error");
    t.rows.push_back(
        {"against the true table",
         fmt::format("centre {:.1f} mm, top {:.1f} mm, tilt {:.2f}°, yaw {:.2f}°", e.at("centre").get<double>() * 1000.0,
                     e.at("top").get<double>() * 1000.0, e.at("tilt_deg").get<double>(), e.at("yaw_deg").get<double>())});
  }
  return t.render();
}

std::string timing_section(const json& m) {
  const json& t = m.at("timing");
  HtmlTable table{{"", "value"}, {}};
  const double pipeline_s = t.value("pipeline_s", 0.0), recording_s = t.value("recording_s", 0.0);
  table.rows.push_back({"pipeline (wall)",
                        fmt::format("{:.2f} s for {:.1f} s of recording{}", pipeline_s, recording_s,
                                    pipeline_s > 0.0 ? fmt::format(" ({:.2f}× real time)", recording_s / pipeline_s) : "")});
  table.rows.push_back({"total with the evaluation", number(t, {"total_s"}, 1.0, "{:.2f} s")});
  table.rows.push_back({"tracking, median per frame", number(t, {"tracking_ms"}, 1.0, "{:.1f} ms")});
  table.rows.push_back({"reconstruction, median per keyframe", number(t, {"recon_ms"}, 1.0, "{:.1f} ms")});
  table.rows.push_back({"fusion, median per keyframe", number(t, {"fusion_ms"}, 1.0, "{:.1f} ms")});
  if (t.contains("latency_ms"))
    table.rows.push_back({"live: frame to its pose, median", number(t, {"latency_ms"}, 1.0, "{:.1f} ms")});
  if (t.contains("table_latency_ms")) {
    table.rows.push_back({"live: keyframe to the table's pose, median", number(t, {"table_latency_ms"}, 1.0, "{:.0f} ms")});
  }
  return table.render();
}

std::string warnings_section(const std::filesystem::path& log_file) {
  std::ifstream in(log_file);
  std::string line, items;
  std::size_t count = 0;
  while (std::getline(in, line)) {
    if (line.find("warning") == std::string::npos) continue;
    items += "<li>" + escape_html(line) + "</li>\n";
    ++count;
  }
  if (count == 0) return "<p>None.</p>\n";
  return "<ul class=\"warn\">\n" + items + "</ul>\n";
}

// Runs one figure's maker; any failure (gnuplot missing, a file unreadable, OpenCV's
// errors) leaves a note in the page and in left_out, not a page without the rest.
template <class Make>
std::string figure(const std::string& what, std::vector<std::string>& left_out, const Make& make) {
  try {
    const std::string file = make();
    return fmt::format("<p>{}</p>\n<img src=\"report/{}\" alt=\"{}\">\n", escape_html(what), escape_html(file),
                       escape_html(what));
  } catch (const std::exception& e) {
    left_out.push_back(fmt::format("{}: {}", what, e.what()));
    return fmt::format("<p class=\"note\">{}: not drawn ({})</p>\n", escape_html(what), escape_html(e.what()));
  }
}

// The fused cloud and the table's box from metrics.json's `table` (pose: tx ty tz qx qy qz qw).
std::string cloud_section(const json& m, const std::filesystem::path& run_dir, const std::filesystem::path& dir,
                          std::vector<std::string>& left_out) {
  return figure("the fused table cloud in the robot-base frame, coloured by height, with the table's box (red)", left_out, [&] {
    std::optional<TableBox> box;
    if (m.contains("table")) {
      const json& t = m.at("table");
      const json& q = t.at("pose");
      const json& centre = t.at("box").at("centre");
      const json& size = t.at("box").at("size");
      box = TableBox{{centre.at(0).get<double>(), centre.at(1).get<double>(), centre.at(2).get<double>()},
                     {size.at(0).get<double>(), size.at(1).get<double>(), size.at(2).get<double>()},
                     Eigen::Quaterniond(q.at(6).get<double>(), q.at(3).get<double>(), q.at(4).get<double>(), q.at(5).get<double>())
                         .normalized()
                         .toRotationMatrix()};
    }
    return cloud_figure(read_ply(run_dir / "global_table.ply").points, box, dir);
  });
}

// Each keyframe's table pose error, where the run knew the true table.
std::string table_pose_section(const json& m, const std::filesystem::path& dir, std::vector<std::string>& left_out) {
  if (!m.contains("table") || !m.at("table").contains("error")) return "";
  return figure("the table's pose at each keyframe against the true table's (logarithmic axes)", left_out, [&] {
    std::vector<TablePoseError> errors;
    const json steps = m.at("table").value("per_keyframe", json::array());
    for (const json& step : steps) {
      if (!step.contains("error")) continue;
      const json& e = step.at("error");
      errors.push_back({step.at("timestamp").get<double>(), e.at("centre").get<double>() * 1000.0,
                        e.at("top").get<double>() * 1000.0, e.at("tilt_deg").get<double>(), e.at("yaw_deg").get<double>()});
    }
    return table_pose_figure(errors, dir);
  });
}

// The evaluated frame whose fused DICE is the median, and the one where it is lowest.
std::pair<std::string, std::string> typical_and_worst(const DiceSummary& fused) {
  std::vector<FrameDice> scored;
  for (const FrameDice& f : fused.per_frame) {
    if (f.dice) scored.push_back(f);
  }
  if (scored.empty()) return {};
  std::sort(scored.begin(), scored.end(), [](const FrameDice& a, const FrameDice& b) { return *a.dice < *b.dice; });
  return {scored[scored.size() / 2].frame, scored.front().frame};
}

// The camera's DICE per evaluated frame: from metrics.json where the run stored it, else
// from its masks against the labels.
std::vector<MaskDice> camera_dice(const json& camera, const std::vector<std::filesystem::path>& mask_dirs,
                                  const std::filesystem::path& labels, int class_id) {
  std::vector<MaskDice> masks;
  const char* kinds[] = {"network", "slam", "fused"};
  const bool stored = std::all_of(std::begin(kinds), std::end(kinds), [&](const char* kind) {
    return camera.contains("dice") && camera.at("dice").contains(kind) && camera.at("dice").at(kind).contains("per_frame");
  });
  for (std::size_t k = 0; k < 3; ++k) {
    masks.push_back({kinds[k], stored ? dice_from_json(camera.at("dice").at(kinds[k]))
                                      : evaluate_dice_folders(mask_dirs[k], labels, class_id)});
  }
  return masks;
}

std::string camera_figures(const std::string& name, const json& camera, const std::filesystem::path& run_dir,
                           const std::filesystem::path& rig, int class_id, const std::filesystem::path& dir,
                           std::vector<std::string>& left_out) {
  std::string html = fmt::format("<h3>{}</h3>\n", escape_html(name));
  const std::filesystem::path camera_dir = rig_camera_dir(rig, name);
  html += figure(name + ": trajectory against the ground truth", left_out, [&] {
    const std::filesystem::path gt = camera_dir / "groundtruth.txt";
    if (!std::filesystem::exists(gt)) throw InputError(gt, "no ground truth");
    return ate_figure(name, compute_ate(read_trajectory(gt), read_trajectory(run_dir / name / "trajectory.txt")), dir);
  });
  const std::filesystem::path labels = camera_dir / "labels";
  std::vector<std::filesystem::path> mask_dirs;
  std::vector<MaskDice> masks;
  try {
    if (!std::filesystem::is_directory(labels)) throw InputError(labels, "no ground-truth labels");
    for (const char* kind : {"network", "slam", "fused"}) mask_dirs.push_back(run_dir / name / "masks" / kind);
    masks = camera_dice(camera, mask_dirs, labels, class_id);
  } catch (const std::exception& e) {
    left_out.push_back(fmt::format("{}: DICE figures: {}", name, e.what()));
    return html + fmt::format("<p class=\"note\">{}: no DICE figures ({})</p>\n", escape_html(name), escape_html(e.what()));
  }
  html += figure(name + ": table DICE of the evaluated frames", left_out, [&] { return dice_figure(name, masks, dir); });
  const auto [typical, worst] = typical_and_worst(masks.back().dice);
  if (typical.empty()) return html;
  const std::string legend = "network, SLAM and fused masks against the truth: green both, red only the mask, blue missed";
  html += figure(fmt::format("{}: a typical frame ({}, the median fused DICE); {}", name, typical, legend), left_out, [&] {
    return overlay_figure(name, "typical", typical, mask_dirs, labels, camera_dir / "ir", class_id, dir);
  });
  html += figure(fmt::format("{}: the frame where the fused mask errs most ({})", name, worst), left_out,
                 [&] { return overlay_figure(name, "worst", worst, mask_dirs, labels, camera_dir / "ir", class_id, dir); });
  return html;
}

json read_metrics(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot be read (not an orslam run's folder?)");
  json m = json::parse(in, nullptr, false);
  if (m.is_discarded() || !m.is_object() || !m.contains("cameras") || !m.contains("timing")) {
    throw InputError(file, "is not an orslam run's metrics.json");
  }
  return m;
}

std::string report_body(const json& m, const std::filesystem::path& run_dir, const std::filesystem::path& rig,
                        const std::filesystem::path& dir, int class_id, std::vector<std::string>& left_out) {
  std::string body = fmt::format("<h1>orslam run: {}</h1>\n", escape_html(m.value("sequence", run_dir.string())));
  body += facts_section(m, run_dir);
  const bool evaluated = camera_mean(m, {"ate", "rmse"}) || camera_mean(m, {"dice", "fused", "mean"});
  if (evaluated) body += "<h2>Against the paper (Tables I and II)</h2>\n" + paper_section(m);
  body += "<h2>Cameras</h2>\n" + cameras_section(m);
  body += "<h2>The table in the robot-base frame</h2>\n" + table_section(m) + cloud_section(m, run_dir, dir, left_out) +
          table_pose_section(m, dir, left_out);
  body += "<h2>Time</h2>\n" + timing_section(m);
  body += "<h2>Reconstruction completeness (the paper's Fig. 6)</h2>\n";
  body += figure("each camera's cloud and the fused cloud after each keyframe, as a share of the final fused cloud",
                 left_out, [&] { return completeness_figure(completeness_from_json(m, run_dir / "metrics.json"), dir); });
  if (!std::filesystem::is_directory(rig)) {
    left_out.push_back(
        fmt::format("per-camera figures: the sequence folder '{}' is not there (orslam report --rig DIR)", rig.string()));
    body += fmt::format("<p class=\"note\">{}</p>\n", escape_html(left_out.back()));
  } else {
    body += "<h2>Per camera</h2>\n";
    for (const auto& [name, camera] : m.at("cameras").items()) {
      body += camera_figures(name, camera, run_dir, rig, class_id, dir, left_out);
    }
  }
  body += "<h2>Warnings in run.log</h2>\n" + warnings_section(run_dir / "run.log");
  return body;
}

}  // namespace

ReportResult write_run_report(const std::filesystem::path& run_dir, const std::filesystem::path& rig_dir) {
  const json m = read_metrics(run_dir / "metrics.json");
  const std::filesystem::path rig = rig_dir.empty() ? std::filesystem::path(m.value("sequence", "")) : rig_dir;
  const std::filesystem::path dir = run_dir / "report";
  std::filesystem::create_directories(dir);
  ReportResult result;
  result.html = run_dir / "report.html";
  int class_id = 1;
  if (std::filesystem::exists(rig / "rig.yaml")) {
    try {
      class_id = read_rig_yaml(rig / "rig.yaml").class_id("or_table");
    } catch (const Error&) {
      // A rig without the class names keeps the default class 1 (or_table).
    }
  }

  std::string body;
  try {
    body = report_body(m, run_dir, rig, dir, class_id, result.left_out);
  } catch (const json::exception& e) {  // a key or value not where a run puts it
    throw InputError(run_dir / "metrics.json", fmt::format("is not an orslam run's metrics.json ({})", e.what()));
  }
  std::ofstream out(result.html);
  if (!out) throw InputError(result.html, "cannot be written");
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>orslam run report</title>\n<style>"
      << kStyle << "</style>\n</head>\n<body>\n"
      << body << "</body>\n</html>\n";
  return result;
}

}  // namespace orslam::report
