// `orslam config`: the full configuration of `orslam run`, and a check of a config file.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/testing/process_scratch.h"
#include "core/testing/run_orslam.h"
#include "pipeline/pipeline_options.h"

namespace orslam::pipeline {
namespace {

class ConfigCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(ORSLAM_BINARY)) GTEST_SKIP() << "orslam binary not built";
    dir_ = test::process_scratch(std::string("config_cli_") +
                                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::filesystem::path dir_;
};

TEST_F(ConfigCli, PrintsEveryKeyWithItsDefault) {
  const auto r = test::run_orslam("config");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("semantic_map:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("outlier_k: 100"), std::string::npos) << r.output;  // the paper's k
  EXPECT_NE(r.output.find("keyframe_worker_heap_mb: 16"), std::string::npos) << r.output;
}

TEST_F(ConfigCli, CompletesAFileWithTheDefaultsAndRunReadsItBack) {
  const auto partial = dir_ / "partial.yaml", full = dir_ / "full.yaml";
  std::ofstream(partial) << "fusion:\n  every_keyframes: 3\ntracking:\n  max_speed: 0.4\n";
  const auto r = test::run_orslam("config --config " + partial.string() + " --out " + full.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const PipelineOptions o = read_pipeline_options(full);
  EXPECT_EQ(o.fusion_every_keyframes, 3);
  EXPECT_DOUBLE_EQ(o.slam.tracking.max_speed, 0.4);
  EXPECT_EQ(o.semantic_map.outlier_removal.k, PipelineOptions{}.semantic_map.outlier_removal.k);
}

TEST_F(ConfigCli, AMisspeltKeyFailsWithOneLineNamingIt) {
  const auto bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "fusion:\n  every_keyframe: 3\n";
  const auto r = test::run_orslam("config --config " + bad.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bad.yaml:2: unknown key 'fusion.every_keyframe'"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << r.output;  // one line
}

// An output path through a file is the user's input: one line and status 2 (an "internal
// error", status 3, before); a command-line mistake is status 2 too, --help 0.
TEST_F(ConfigCli, OutputThroughAFileAndCommandLineMistakesExitTwo) {
  const auto file = dir_ / "a_file";
  std::ofstream(file) << "x";
  const auto r = test::run_orslam("config --out " + (file / "config.yaml").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("orslam: error: "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << r.output;  // one line
  EXPECT_EQ(test::run_orslam("config --no-such-option").exit_code, 2);
  EXPECT_EQ(test::run_orslam("config --help").exit_code, 0);
}

// `orslam slam --config` reads the same file: a misspelt key outside its own sections
// fails there too, before any frame is read.
TEST_F(ConfigCli, SlamRejectsAMisspeltTopLevelKey) {
  const auto bad = dir_ / "slam_bad.yaml";
  std::ofstream(bad) << "trackng:\n  max_speed: 1\n";
  const std::string tum = std::string(ORSLAM_SHARED_DATA) + "/tum_fr1_xyz_head";
  const auto r = test::run_orslam("slam --tum " + tum + " --intrinsics fr1 --out " + (dir_ / "slam_out").string() +
                                  " --config " + bad.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("slam_bad.yaml:1: unknown key 'trackng'"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace orslam::pipeline
