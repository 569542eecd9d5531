// The run report on a short simulated run: every section and figure, and a folder that
// holds no run.
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/testing/process_scratch.h"
#include "core/testing/run_orslam.h"
#include "pipeline/pipeline.h"
#include "report/html.h"
#include "report/metrics_values.h"
#include "report/paper_results.h"
#include "report/run_report.h"
#include "sim/simulate.h"

namespace orslam::report {
namespace {

const std::filesystem::path& scratch() { return test::process_scratch("run_report"); }

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A short dynamic sequence, simulated once per test process.
const std::filesystem::path& sequence() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = scratch() / "sequence";
    sim::SimOptions o;
    o.preset = "dynamic";
    o.frames = 20;
    o.seed = 31;
    o.width = 640;
    o.height = 480;
    o.quiet = true;
    o.texture_dir = std::filesystem::path(ORSLAM_SHARED_DATA) / "textures";
    sim::simulate(o, d);
    return d;
  }();
  return dir;
}

TEST(RunReport, ShowsTheRunsFiguresBesideThePapersAndItsPlots) {
  const std::filesystem::path& rig = sequence();
  pipeline::RunRequest request;
  request.rig = rig;
  request.out = scratch() / "run";
  request.options.sequential = true;
  request.options.segmenter.kind = SegmenterKind::ground_truth;
  request.options.evaluation.dice_stride = 5;
  request.quiet = true;
  const nlohmann::json metrics = pipeline::run_pipeline(request);
  EXPECT_EQ(metrics["cameras"]["op"]["dice"]["fused"]["per_frame"].size(), 4u) << "every fifth of 20 frames";

  const ReportResult r = write_run_report(request.out);
  EXPECT_TRUE(r.left_out.empty()) << r.left_out.front();
  const std::string html = read(r.html);
  for (const char* text : {"<h2>Against the paper (Tables I and II)</h2>", "11.4 ± 1.9", "0.902", "<h2>Cameras</h2>",
                           "<td>base</td>", "<td>op</td>", "against the true table", "real time", "report/completeness.svg",
                           "report/base_ate.svg", "report/op_dice.svg", "report/base_typical.jpg", "report/op_worst.jpg", "report/cloud.png", "report/table_pose.svg"}) {
    EXPECT_NE(html.find(text), std::string::npos) << text;
  }
  for (const char* file :
       {"completeness.svg", "base_ate.svg", "op_ate.svg", "base_dice.svg", "op_typical.jpg", "base_worst.jpg", "cloud.png", "table_pose.svg"}) {
    EXPECT_GT(std::filesystem::file_size(request.out / "report" / file), 1000u) << file;
  }
  EXPECT_NE(html.find("fused points within 10 mm of the true table"), std::string::npos);
  // The tolerance is the run's (evaluation.truth_tolerance), not a fixed 10 mm.
  nlohmann::json strict = metrics;
  strict["accuracy"]["tolerance"] = 0.002;
  const std::filesystem::path strict_run = scratch() / "strict_run";
  std::filesystem::create_directories(strict_run);
  std::ofstream(strict_run / "metrics.json") << strict.dump();
  const std::string strict_html = read(write_run_report(strict_run, rig).html);
  EXPECT_NE(strict_html.find("fused points within 2 mm of the true table"), std::string::npos);
  EXPECT_EQ(strict_html.find("within 10 mm"), std::string::npos);
  // Without the sequence the per-camera figures are left out, with why; the rest stays.
  const ReportResult without = write_run_report(request.out, scratch() / "moved_away");
  ASSERT_EQ(without.left_out.size(), 1u);
  EXPECT_NE(without.left_out.front().find("moved_away' is not there"), std::string::npos) << without.left_out.front();
  EXPECT_NE(read(without.html).find("<td>base</td>"), std::string::npos);
}

// `orslam run --report`: the page comes with the run.
TEST(RunReport, RunWritesItWhenAsked) {
  if (!std::filesystem::exists(ORSLAM_BINARY)) GTEST_SKIP() << "orslam binary not built";
  const std::filesystem::path out = scratch() / "cli_run";
  const test::CommandResult r = test::run_orslam(fmt::format(
      "run --rig {} --out {} --sequential --segmenter ground-truth --quiet --report", sequence().string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("report: " + (out / "report.html").string()), std::string::npos) << r.output;
  EXPECT_NE(read(out / "report.html").find("<h2>Cameras</h2>"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(out / "report" / "completeness.svg"));
}

TEST(RunReport, AFolderWithoutARunNamesItsMetrics) {
  const std::filesystem::path empty = scratch() / "empty";
  std::filesystem::create_directories(empty);
  try {
    write_run_report(empty);
    FAIL() << "a report of no run";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((empty / "metrics.json").string()), std::string::npos) << e.what();
  }
}

// Valid JSON without a run's keys and values where a run puts them: an error naming the
// file (its const operator[] on a missing key was undefined behaviour: a segfault).
TEST(RunReport, AMetricsFileOfTheWrongShapeNamesIt) {
  const std::filesystem::path dir = scratch() / "wrong_shape";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "metrics.json") << R"({"cameras": {}, "timing": {}, "table": {"box": {"size": []}, "pose": []}})";
  try {
    write_run_report(dir);
    FAIL() << "a report of a malformed metrics.json";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "metrics.json").string() + ": is not an orslam run's metrics.json"),
              std::string::npos)
        << e.what();
  }
}

// Means over the cameras that have the number; "-" where none has.
TEST(MetricsValues, CameraMeansSkipCamerasWithoutTheNumber) {
  const nlohmann::json m = nlohmann::json::parse(
      R"({"cameras": {"a": {"ate": {"rmse": 0.002}}, "b": {"ate": {"rmse": 0.004}}, "c": {"ate": null}, "d": {}}})");
  ASSERT_TRUE(camera_mean(m, {"ate", "rmse"}).has_value());
  EXPECT_DOUBLE_EQ(*camera_mean(m, {"ate", "rmse"}), 0.003);
  EXPECT_FALSE(camera_mean(m, {"dice", "fused", "mean"}).has_value());
  EXPECT_EQ(format_or_dash(camera_mean(m, {"ate", "rmse"}), 1000.0, "{:.1f}"), "3.0");
  EXPECT_EQ(format_or_dash(std::nullopt, 1.0, "{:.1f}"), "-");
  EXPECT_EQ(number_at(m, {"cameras", "c", "ate"}), nullptr);
}

// The paper's Tables I and II beside a run's means, what the demo prints and the report shows.
TEST(PaperResults, RowsOfBothTablesWithTheRunsMeans) {
  const nlohmann::json m = nlohmann::json::parse(
      R"({"cameras": {"a": {"ate": {"rmse": 0.002, "std": 0.001}, "dice": {"fused": {"mean": 0.98}}},
                      "b": {"ate": {"rmse": 0.004, "std": 0.001}, "dice": {"fused": {"mean": 0.96}}}}})");
  const std::vector<PaperRow> rows = paper_comparison(m);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].table, 1);
  EXPECT_EQ(rows[0].label, "ATE (mm)");
  EXPECT_EQ(rows[0].paper, "11.4 ± 1.9");
  EXPECT_EQ(rows[0].ours, "3.0 ± 1.0");
  EXPECT_EQ(rows[1].ours, "- (rmse)");  // no camera has an RPE
  EXPECT_EQ(rows[4].table, 2);
  EXPECT_EQ(rows[4].label, "fused cameras");
  EXPECT_EQ(rows[4].paper, "0.902");
  EXPECT_EQ(rows[4].ours, "0.970");
}

TEST(Html, EscapesTextAndRendersTables) {
  EXPECT_EQ(escape_html("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
  const HtmlTable t{{"x", "y<"}, {{"1", "2&"}}};
  EXPECT_EQ(t.render(), "<table>\n<tr><th>x</th><th>y&lt;</th></tr>\n<tr><td>1</td><td>2&amp;</td></tr>\n</table>\n");
}

}  // namespace
}  // namespace orslam::report
