// orslam demo: simulates a dynamic two-camera 640x480 OR sequence and checkerboard
// captures of the same rig, calibrates X and Y from the captures, runs the whole
// pipeline with that calibration, prints the paper's Tables I (trajectory) and II
// (table DICE) beside our numbers and writes the run's report (report/run_report.h:
// its Fig. 6, trajectories, masks). Idempotent: complete simulations are reused.
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "command.h"
#include "core/error.h"
#include "core/text_parse.h"
#include "pipeline/pipeline.h"
#include "pipeline/run_summary.h"
#include "report/paper_results.h"
#include "report/run_report.h"
#include "sim/simulate.h"

namespace orslam::cli {
namespace {

struct DemoArgs {
  std::string out = "out/demo";
  int frames = 300;
  std::uint64_t seed = 7;
  std::string preset = "dynamic";
  bool quiet = false;
};

// A sequence is reused when it was completed with the same settings (its marker says so).
void ensure_sequence(const std::string& preset, int frames, const DemoArgs& args, const std::filesystem::path& dir) {
  // "uncompressed": sequences from before the simulator stored sensor PNGs uncompressed are remade.
  const std::string stamp =
      fmt::format("preset {} frames {} seed {} size 640x480 uncompressed\n", preset, frames, args.seed);
  const std::filesystem::path marker = dir / "demo_complete.txt";
  if (std::filesystem::exists(marker)) {
    std::ifstream in(marker);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text == stamp) {
      if (!args.quiet) fmt::print(stderr, "demo: reusing the sequence in {}\n", dir.string());
      return;
    }
  }
  // Only a folder this command made is replaced: one holding its marker (a finished or an
  // interrupted sequence) or an empty one, never a recording of the user's.
  namespace fs = std::filesystem;
  if (fs::exists(dir) && (!fs::is_directory(dir) || (!fs::exists(marker) && !fs::is_empty(dir)))) {
    throw InputError(dir, "exists and is not a demo sequence: give another --out or move it away");
  }
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_text_file(marker, "incomplete\n");
  sim::SimOptions options;
  options.preset = preset;
  options.frames = frames;
  options.seed = args.seed;
  options.width = 640;
  options.height = 480;
  options.quiet = args.quiet;
  const sim::SimSummary s = sim::simulate(options, dir);
  if (!args.quiet) {
    const std::string captures = s.captures > 0 ? fmt::format(" and {} checkerboard captures", s.captures) : "";
    fmt::print(stderr, "demo: simulated {} frames x {} cameras{} in {:.1f} s\n", s.frames, s.cameras, captures, s.seconds);
  }
  write_text_file(marker, stamp);
}

void print_tables(const nlohmann::json& metrics) {
  const std::vector<report::PaperRow> rows = report::paper_comparison(metrics);
  for (const int table : {1, 2}) {
    fmt::print("\n{}\n", table == 1 ? "Table I: camera trajectory (mean over cameras)"
                                     : "Table II: OR table DICE (mean over cameras and evaluated frames)");
    fmt::print("  {:<22} {:>18} {:>18}\n", "", "paper", "orslam");
    for (const report::PaperRow& row : rows) {
      if (row.table == table) fmt::print("  {:<22} {:>18} {:>18}\n", row.label, row.paper, row.ours);
    }
  }
  fmt::print("  segmenter: {}\n", metrics["segmenter"].get<std::string>());
  fmt::print("\nCalibration the fusion used (error against the simulation's truth)\n");
  const auto print_pose = [](const std::string& name, const nlohmann::json& c) {
    const std::string error = c.contains("error_mm") ? fmt::format("{:.2f} mm, {:.3f} deg", c["error_mm"].get<double>(),
                                                                   c["error_deg"].get<double>())
                                                     : "-";
    fmt::print("  {:<22} {:>18}   from {}\n", name, error, c["source"].get<std::string>());
  };
  for (const auto& [name, c] : metrics["calibration"].items()) {
    if (name != "cameras") print_pose(name, c);
  }
  if (metrics["calibration"].contains("cameras")) {
    for (const auto& [name, c] : metrics["calibration"]["cameras"].items()) print_pose(name, c);
  }
  fmt::print("\n");
}

const CommandRegistration kDemo{
    "demo",
    "Simulate a dynamic two-camera sequence and calibration captures, calibrate, run orslam, compare with the paper's "
    "tables",
    [](CLI::App& sub) {
      auto args = std::make_shared<DemoArgs>();
      sub.add_option("--out", args->out,
                     "output folder (sequence/, calibration_capture/ and run/ inside, run/calibration.yaml the "
                     "calibration; default out/demo)");
      sub.add_option("--frames", args->frames, "frames per camera (default 300: 10 s at 30 Hz)")
          ->check(cli::positive_number());
      sub.add_option("--seed", args->seed, "simulation seed (default 7)");
      sub.add_option("--preset", args->preset, "simulation preset (default dynamic)")
          ->check(CLI::IsMember({"static", "dynamic", "lowlight"}));
      sub.add_flag("--quiet", args->quiet, "no progress output");
      return [args]() {
        if (args->quiet) quiet_library_log_on_stderr();  // run.log still gets the libraries' warnings
        const std::filesystem::path out = args->out;
        ensure_sequence(args->preset, args->frames, *args, out / "sequence");
        // Only the checkerboard captures of this simulation are used, not its frames.
        ensure_sequence("calibration", 10, *args, out / "calibration_capture");
        pipeline::RunRequest request;
        request.rig = out / "sequence";
        request.out = out / "run";
        // The run calibrates X and Y from the captures first (run/calibration.yaml).
        request.calibrate.emplace();
        request.calibrate->dir = out / "calibration_capture";
        request.quiet = args->quiet;
        request.stop_early = stop_early_on_ctrl_c();
        const nlohmann::json metrics = pipeline::run_pipeline(request);
        fmt::print("demo: {} -> {}\n{}", request.rig.string(), request.out.string(),
                   pipeline::format_run_summary(metrics));
        print_tables(metrics);
        // The page with the paper's Fig. 6, trajectories and masks; what it cannot draw
        // (no gnuplot) it says, and the run's files are all there still.
        try {
          const report::ReportResult r = report::write_run_report(request.out);
          for (const std::string& note : r.left_out) fmt::print(stderr, "demo: report: left out {}\n", note);
          fmt::print("Report (these tables, the paper's Fig. 6, trajectories, masks): {}\n", r.html.string());
        } catch (const Error& e) {
          fmt::print(stderr, "demo: no report: {}\n", e.what());
        }
        return metrics["stopped_early"].get<bool>() ? kStoppedEarlyStatus : 0;
      };
    }};

}  // namespace
}  // namespace orslam::cli
