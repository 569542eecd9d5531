#include <charconv>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/text_parse.h"
#include "core/testing/process_scratch.h"

namespace orslam {
namespace {

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto path = test::process_scratch("core") / name;
  std::ofstream(path) << text;
  return path;
}

TEST(TextParse, SplitsOnSpacesTabsAndCommas) {
  const auto fields = split_fields("  1.5,2\t 3 ,, 4\r");
  ASSERT_EQ(fields.size(), 4u);
  EXPECT_EQ(fields[0], "1.5");
  EXPECT_EQ(fields[3], "4");
}

TEST(TextParse, ParsesDoublesStrictly) {
  double v = 0;
  EXPECT_TRUE(parse_double("1.25e-3", v));
  EXPECT_DOUBLE_EQ(v, 1.25e-3);
  EXPECT_TRUE(parse_double("+2", v));
  EXPECT_DOUBLE_EQ(v, 2.0);
  EXPECT_FALSE(parse_double("1.2x", v));
  EXPECT_FALSE(parse_double("+-1", v));
  EXPECT_FALSE(parse_double("++1", v));
  EXPECT_FALSE(parse_double("", v));
  EXPECT_FALSE(parse_double("nan", v));
}

TEST(TextParse, FastDecimalPathIsBitExactWithFromChars) {
  // Random plain decimals of the shapes trajectory files hold, against std::from_chars.
  std::mt19937_64 rng(3);
  for (int i = 0; i < 200000; ++i) {
    const int int_digits = static_cast<int>(rng() % 11), frac_digits = static_cast<int>(rng() % 12);
    std::string text = (rng() % 2) ? "-" : "";
    for (int d = 0; d < int_digits; ++d) text += static_cast<char>('0' + rng() % 10);
    if (int_digits == 0) text += "0";
    if (frac_digits > 0) text += ".";
    for (int d = 0; d < frac_digits; ++d) text += static_cast<char>('0' + rng() % 10);
    double fast = 0.0, reference = 0.0;
    ASSERT_TRUE(parse_double(text, fast)) << text;
    std::from_chars(text.data(), text.data() + text.size(), reference);
    ASSERT_EQ(fast, reference) << text;
  }
  double v = 0;
  EXPECT_TRUE(parse_double("0.000000000000000000000000001", v));  // falls back to from_chars
  EXPECT_DOUBLE_EQ(v, 1e-27);
  EXPECT_FALSE(parse_double("-", v));
  EXPECT_FALSE(parse_double("1.2.3", v));
  EXPECT_FALSE(parse_double(".", v));
}

TEST(TextParse, SkipsCommentsAndBlankLinesAndKeepsLineNumbers) {
  const auto path = write_temp("lines.txt", "# header\n\n1 2\n  \n# x\n3 4\n");
  std::vector<std::size_t> lines;
  for_each_data_line(path, [&](std::size_t line, const std::vector<std::string_view>&) { lines.push_back(line); });
  EXPECT_EQ(lines, (std::vector<std::size_t>{3, 6}));
}

TEST(TextParse, BadNumberNamesFileLineAndColumn) {
  const auto path = write_temp("bad.txt", "1 2\n3 oops\n");
  try {
    for_each_data_line(path, [&](std::size_t line, const std::vector<std::string_view>& f) {
      field_as_double(path, line, f, 1);
    });
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_NE(std::string(e.what()).find("bad.txt:2: bad number 'oops' in column 2"), std::string::npos) << e.what();
  }
}

TEST(TextParse, MissingFileIsReported) {
  EXPECT_THROW(read_text_file("/nonexistent/orslam.txt"), InputError);
}

// A folder where a file belongs (its size read as -1 allocated without bound: bad_alloc).
TEST(TextParse, AFolderIsNoFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "orslam_text_parse_folder.txt";
  std::filesystem::create_directories(dir);
  try {
    read_text_file(dir);
    FAIL() << "read a folder";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder, not a file"), std::string::npos) << e.what();
  }
  std::filesystem::remove(dir);
}

// A written file reads back; a folder in its place or a missing parent is an InputError.
TEST(TextParse, WriteTextFileChecksTheWrite) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "orslam_text_parse_write";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "taken.json");
  write_text_file(dir / "a.txt", "first\n");
  write_text_file(dir / "a.txt", "second\n");
  EXPECT_EQ(read_text_file(dir / "a.txt"), "second\n");
  EXPECT_THROW(write_text_file(dir / "taken.json", "{}"), InputError);
  EXPECT_THROW(write_text_file(dir / "no_such_folder" / "b.txt", "x"), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace orslam
