// `orslam vocab train|info` end to end: progress-free training, the written file,
// info output and one-line errors for bad files.
#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sys/wait.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/testing/run_orslam.h"

#include "bow/vocabulary.h"
#include "texture_data.h"
#include "core/testing/process_scratch.h"

namespace orslam::bow {
namespace {

using test::CommandResult;

CommandResult run(const std::string& args) { return test::run_orslam(args); }

class VocabCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(ORSLAM_BINARY)) GTEST_SKIP() << "orslam binary not built";
    dir_ = test::process_scratch("bow_cli");
  }
  std::filesystem::path dir_;
};

TEST_F(VocabCli, TrainWritesAVocabularyThatInfoDescribes) {
  const auto out = dir_ / "small.bin";
  const CommandResult train = run(fmt::format("vocab train --images {} --out {} --k 6 --levels 2 --features 300 "
                                              "--augment 1 --max-images 6 --quiet",
                                              testing::texture_folder().string(), out.string()));
  ASSERT_EQ(train.exit_code, 0) << train.output;
  EXPECT_NE(train.output.find("6 images (12 views"), std::string::npos) << train.output;
  const Vocabulary v = Vocabulary::load(out);
  EXPECT_EQ(v.branching(), 6);
  EXPECT_EQ(v.levels(), 2);
  EXPECT_EQ(v.word_count(), 36u);  // 12 views x ~300 descriptors fill a 6 x 6 tree

  const CommandResult info = run("vocab info " + out.string());
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("k 6, levels 2"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("36 words"), std::string::npos) << info.output;
}

TEST_F(VocabCli, FramesAreUsedWithoutAugmentation) {
  const auto out = dir_ / "frames.bin";
  const CommandResult train = run(fmt::format("vocab train --frames {} --out {} --k 4 --levels 2 --features 200 "
                                              "--augment 3 --max-images 5 --quiet",
                                              testing::texture_folder().string(), out.string()));
  ASSERT_EQ(train.exit_code, 0) << train.output;
  EXPECT_NE(train.output.find("5 images (5 views"), std::string::npos) << train.output;
  EXPECT_NE(run("vocab train --out " + out.string()).exit_code, 0);  // neither --images nor --frames
}

TEST_F(VocabCli, BadFileIsAOneLineErrorNamingIt) {
  const auto bad = dir_ / "not_a_vocabulary.bin";
  std::ofstream(bad) << "this is not a vocabulary file, but it is longer than the header\n";
  const CommandResult r = run("vocab info " + bad.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(bad.string() + ": not an orslam vocabulary file"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST_F(VocabCli, FolderWithoutImagesIsAnError) {
  const auto empty = dir_ / "empty";
  std::filesystem::create_directories(empty);
  const CommandResult r = run(fmt::format("vocab train --images {} --out {} --quiet", empty.string(),
                                          (dir_ / "never.bin").string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no image files"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "never.bin"));
}

}  // namespace
}  // namespace orslam::bow
