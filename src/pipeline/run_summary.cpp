#include "pipeline/run_summary.h"

#include <fmt/format.h>

#include "fusion/table_geometry.h"

namespace orslam::pipeline {

std::string format_run_summary(const nlohmann::json& m) {
  std::string s;
  if (m.contains("cameras")) {
    s += fmt::format("  {:<8} {:>7} {:>9} {:>10} {:>12} {:>9} {:>9} {:>9}\n", "camera", "tracked", "keyframes",
                     "ATE (mm)", "RPE (deg/s)", "DICE net", "DICE slam", "DICE fused");
    for (const auto& [name, c] : m["cameras"].items()) {
      const auto num = [](const nlohmann::json& j, double scale, const char* f) {
        return j.is_number() ? fmt::format(fmt::runtime(f), j.get<double>() * scale) : std::string("-");
      };
      const nlohmann::json none;
      const auto& ate = c.contains("ate") ? c["ate"]["rmse"] : none;
      const auto& rpe = c.contains("rpe") ? c["rpe"]["rot_rmse_deg"] : none;
      const bool dice = c.contains("dice");
      s += fmt::format("  {:<8} {:>7} {:>9} {:>10} {:>12} {:>9} {:>9} {:>9}\n", name,
                       fmt::format("{}/{}", c["tracked"].get<int>(), c["frames"].get<int>()), c["keyframes"].get<int>(),
                       num(ate, 1000.0, "{:.1f}"), num(rpe, 1.0, "{:.2f}"),
                       dice ? num(c["dice"]["network"]["mean"], 1.0, "{:.3f}") : "-",
                       dice ? num(c["dice"]["slam"]["mean"], 1.0, "{:.3f}") : "-",
                       dice ? num(c["dice"]["fused"]["mean"], 1.0, "{:.3f}") : "-");
    }
  }
  if (m.contains("fusion")) {
    // Each camera's final cloud against the fused one (the end of the paper's Fig. 6 curves).
    std::string own;
    if (m.contains("completeness") && !m["completeness"]["per_keyframe"].empty()) {
      for (const auto& [name, share] : m["completeness"]["per_keyframe"].back()["cameras"].items()) {
        own += fmt::format("{}{} {:.0f}%", own.empty() ? "" : ", ", name, 100.0 * share.get<double>());
      }
    }
    s += fmt::format("  fused table cloud: {} points{}\n", m["fusion"]["points"].get<std::size_t>(),
                     own.empty() ? "" : fmt::format(" (the cameras' own clouds: {} as many)", own));
  }
  if (m.contains("accuracy")) {
    s += fmt::format("  fused points within {:.0f} mm of the true table: {:.1f} %\n",
                     m["accuracy"]["tolerance"].get<double>() * 1000.0,
                     m["accuracy"]["fused_within_tolerance"].get<double>() * 100.0);
  }
  if (m.contains("no_table")) s += fmt::format("  table pose: none ({})\n", m["no_table"].get<std::string>());
  if (m.contains("table")) {
    const auto& size = m["table"]["box"]["size"];
    s += fmt::format("  table box: {:.2f} x {:.2f} x {:.2f} m\n", size[0].get<double>(), size[1].get<double>(),
                     size[2].get<double>());
    if (m["table"].contains("sides_seen")) {
      std::string seen, unseen;
      for (const char* side : fusion::kTableSideNames) {
        (m["table"]["sides_seen"].value(side, false) ? seen : unseen) += std::string(" ") + side;
      }
      s += fmt::format("  table sides seen to end:{}{}\n", seen.empty() ? " none" : seen,
                       unseen.empty() ? "" : fmt::format("; not{} (hidden or out of view in every keyframe used)", unseen));
    }
    if (m["table"].contains("error")) {
      const auto& e = m["table"]["error"];
      s += fmt::format("  table pose against the true table: centre {:.1f} mm, top {:.1f} mm, tilt {:.2f} deg, yaw {:.2f} deg\n",
                       e["centre"].get<double>() * 1000.0, e["top"].get<double>() * 1000.0, e["tilt_deg"].get<double>(),
                       e["yaw_deg"].get<double>());
    }
  }
  const auto& t = m["timing"];
  // Stage medians are wall clock on threads that share the cores (threaded mode), not CPU time.
  const bool threaded = m.value("mode", "") == "threaded";
  if (t.contains("latency_ms")) {
    s += fmt::format("  live: frames tracked {:.1f} ms after they arrived (median; 95% within {:.1f} ms)\n",
                     t["latency_ms"].get<double>(), t["latency_p95_ms"].get<double>());
  }
  if (t.contains("table_latency_ms")) {
    s += fmt::format("  live: table pose {:.0f} ms after its keyframe arrived (median; 95% within {:.0f} ms)\n",
                     t["table_latency_ms"].get<double>(), t["table_latency_p95_ms"].get<double>());
  }
  const double pipeline_s = t["pipeline_s"].get<double>(), recording_s = t.value("recording_s", 0.0);
  const std::string pace =
      recording_s > 0.0 && pipeline_s > 0.0
          ? fmt::format(" for {:.1f} s of recording ({:.2f}x real time)", recording_s, recording_s / pipeline_s)
          : "";
  s += fmt::format("  time: pipeline {:.2f} s{}, total {:.2f} s (wall medians{}: tracking {:.1f} ms/frame, "
                   "reconstruction {:.1f} ms/keyframe)\n",
                   pipeline_s, pace, t["total_s"].get<double>(),
                   threaded ? " on threads sharing the cores" : "", t["tracking_ms"].get<double>(),
                   t["recon_ms"].get<double>());
  // Figures taken beside other work are no measure of orslam alone: say so.
  if (t.contains("other_programs_cpu_s") &&
      t["other_programs_cpu_s"].get<double>() > 0.25 * t["pipeline_s"].get<double>()) {
    s += fmt::format("  (other programs took {:.1f} CPU s during the pipeline: the times above are not orslam's alone)\n",
                     t["other_programs_cpu_s"].get<double>());
  }
  if (m.value("stopped_early", false)) s += "  stopped early: the figures cover the frames read until then (run.log)\n";
  return s;
}

}  // namespace orslam::pipeline
