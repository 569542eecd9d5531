// `orslam demo`, the README's main command, on a short sequence: simulation, calibration
// from the captures, the run, the paper's tables and the run's report.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/testing/process_scratch.h"
#include "core/testing/run_orslam.h"

namespace orslam::pipeline {
namespace {

TEST(DemoCli, AShortDemoCalibratesRunsAndPrintsThePapersTables) {
  if (!std::filesystem::exists(ORSLAM_BINARY)) GTEST_SKIP() << "orslam binary not built";
  const std::filesystem::path out = test::process_scratch("demo_cli") / "demo";
  const test::CommandResult r = test::run_orslam("demo --frames 30 --quiet --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* line : {"Table I: camera trajectory", "Table II: OR table DICE", "fused cameras",
                           "X_cam_op_from_op", "Report (these tables, the paper's Fig. 6"}) {
    EXPECT_NE(r.output.find(line), std::string::npos) << line << "\n" << r.output;
  }
  EXPECT_NE(r.output.find((out / "run" / "calibration.yaml").string()), std::string::npos) << "calibrated from the captures";
  for (const char* file : {"run/calibration.yaml", "run/metrics.json", "run/global_table.ply", "run/report.html",
                           "run/report/completeness.svg", "run/report/op_worst.jpg"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  // A second demo reuses the simulations.
  const test::CommandResult again = test::run_orslam("demo --frames 30 --out " + out.string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("demo: reusing the sequence in"), std::string::npos) << again.output;
}

}  // namespace
}  // namespace orslam::pipeline
