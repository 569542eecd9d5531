// A run into the folder of an earlier one: what the earlier run wrote and this one may
// not write again goes; what the user may still need (a calibration the run reads) stays.
#include <fstream>

#include <gtest/gtest.h>

#include "core/testing/process_scratch.h"
#include "pipeline/run_outputs.h"

namespace orslam::pipeline {
namespace {

TEST(RunOutputs, AnEarlierRunsMasksAndReportGo) {
  const std::filesystem::path out = test::process_scratch("pipeline/run_outputs");
  const auto touch = [&](const std::filesystem::path& file) {
    std::filesystem::create_directories((out / file).parent_path());
    std::ofstream(out / file) << "x";
  };
  for (const char* file : {"base/masks/fused/1000.000000.png", "op/masks/slam/1000.033333.png", "report/cloud.png",
                           "report.html", "tables.jsonl", "calibration.yaml", "base/trajectory.txt", "notes/mine.txt"}) {
    touch(file);
  }
  remove_earlier_run_outputs(out, {"base", "op"});
  for (const char* gone : {"base/masks", "op/masks", "report", "report.html", "tables.jsonl"}) {
    EXPECT_FALSE(std::filesystem::exists(out / gone)) << gone;
  }
  for (const char* kept : {"calibration.yaml", "base/trajectory.txt", "notes/mine.txt"}) {
    EXPECT_TRUE(std::filesystem::exists(out / kept)) << kept;
  }
}

}  // namespace
}  // namespace orslam::pipeline
