// The `orslam eval` command end to end: output format, JSON, exit codes, one-line errors.
#include <array>
#include <cstdio>
#include <fstream>
#include <sys/wait.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/testing/run_orslam.h"
#include <nlohmann/json.hpp>

#include "eval_test_util.h"
#include "io/images.h"
#include "../../io/tests/test_util.h"

namespace orslam {
namespace {

using test::CommandResult;

CommandResult run(const std::string& args) { return test::run_orslam(args); }

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(ORSLAM_BINARY)) GTEST_SKIP() << "orslam binary not built";
    // One folder per test: CTest runs the tests of this fixture in parallel processes.
    dir_ = test::scratch_dir(std::string("eval_cli_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    const Trajectory gt = test::smooth_trajectory(120);
    Trajectory est = gt;
    for (std::size_t i = 0; i < est.size(); ++i) est[i].pose.translation().x() += (i % 2 ? 0.003 : -0.003);
    write_trajectory(dir_ / "gt.txt", gt);
    write_trajectory(dir_ / "est.txt", est);
  }
  std::filesystem::path dir_;
};

TEST_F(EvalCli, AteJson) {
  const CommandResult r = run(fmt::format("eval ate --gt {} --est {} --json", (dir_ / "gt.txt").string(),
                                          (dir_ / "est.txt").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["ate"]["pairs"], 120);
  EXPECT_NEAR(j["ate"]["rmse"].get<double>(), 0.003, 2e-4);
  for (const char* key : {"rmse", "mean", "median", "std", "min", "max"}) EXPECT_TRUE(j["ate"].contains(key)) << key;
}

TEST_F(EvalCli, RpeJsonHasTheDocumentedKeys) {
  const CommandResult r = run(fmt::format("eval rpe --gt {} --est {} --delta 10 --unit f --json",
                                          (dir_ / "gt.txt").string(), (dir_ / "est.txt").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output)["rpe"];
  EXPECT_EQ(j["pairs"], 110);  // i + 10 up to the last index 119
  EXPECT_EQ(j["unit"], "f");
  for (const char* key : {"trans_rmse", "trans_mean", "rot_rmse_deg", "rot_mean_deg", "delta"}) EXPECT_TRUE(j.contains(key));
}

TEST_F(EvalCli, MalformedInputGivesOneLineErrorAndExitCode2) {
  test::write_file(dir_ / "bad.txt", "1 2 3\n");
  const CommandResult r =
      run(fmt::format("eval ate --gt {} --est {}", (dir_ / "gt.txt").string(), (dir_ / "bad.txt").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_NE(r.output.find("bad.txt:1: expected 8 columns"), std::string::npos) << r.output;
  test::write_file(dir_ / "empty.txt", "# timestamp tx ty tz qx qy qz qw\n");
  const CommandResult empty =
      run(fmt::format("eval rpe --gt {} --est {}", (dir_ / "gt.txt").string(), (dir_ / "empty.txt").string()));
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.output.find("empty.txt: holds no poses"), std::string::npos) << empty.output;
}

TEST_F(EvalCli, PlotWritesAnSvg) {
  const auto plot = dir_ / "ate.svg";
  const CommandResult r = run(fmt::format("eval ate --gt {} --est {} --plot {}", (dir_ / "gt.txt").string(),
                                          (dir_ / "est.txt").string(), plot.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(plot));
  std::ifstream in(plot);
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("ground truth"), std::string::npos);
}

// A run's metrics.json: a row per keyframe with each cloud's share; a file that is no
// run's metrics is a one-line error.
TEST_F(EvalCli, CompletenessPrintsARowPerKeyframe) {
  test::write_file(dir_ / "metrics.json", R"({"completeness": {"final_fused_points": 200, "per_keyframe": [
    {"timestamp": 10.0, "keyframe_of": "base", "cameras": {"base": 0.5, "op": 0.0}, "fused": 0.5},
    {"timestamp": 10.25, "keyframe_of": "op", "cameras": {"base": 0.5, "op": 0.75}, "fused": 1.0}]}})");
  const CommandResult r = run(fmt::format("eval completeness --metrics {}", (dir_ / "metrics.json").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("(200 points)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("    0.250           op     50.0%     75.0%    100.0%"), std::string::npos) << r.output;
  const CommandResult bad = run(fmt::format("eval completeness --metrics {}", (dir_ / "gt.txt").string()));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(std::count(bad.output.begin(), bad.output.end(), '\n'), 1) << bad.output;
  EXPECT_NE(bad.output.find("gt.txt: is not JSON"), std::string::npos) << bad.output;
}

// Several --pred folders: one summary each, and with --overlay one picture per frame.
TEST_F(EvalCli, DiceComparesSeveralPredictionsAndDrawsThem) {
  cv::Mat truth(8, 8, CV_8UC1, cv::Scalar(0)), half = truth.clone();
  truth(cv::Rect(0, 0, 4, 8)).setTo(1);
  half(cv::Rect(0, 0, 2, 8)).setTo(1);  // DICE 2 * 16 / (32 + 16)
  write_png(dir_ / "gt" / "1.000000.png", truth);
  write_png(dir_ / "a" / "1.000000.png", half);
  write_png(dir_ / "b" / "1.000000.png", truth);
  const CommandResult r = run(fmt::format("eval dice --pred {} --pred {} --gt {} --class 1 --json --overlay {}", (dir_ / "a").string(),
                                          (dir_ / "b").string(), (dir_ / "gt").string(), (dir_ / "overlay").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output)["dice"];
  ASSERT_EQ(j.size(), 2u);
  EXPECT_NEAR(j[0]["mean"].get<double>(), 2.0 / 3.0, 1e-9);
  EXPECT_EQ(j[1]["mean"].get<double>(), 1.0);
  EXPECT_EQ(j[1]["pred"], (dir_ / "b").string());
  EXPECT_TRUE(std::filesystem::exists(dir_ / "overlay" / "1.000000.png"));
}

}  // namespace
}  // namespace orslam
