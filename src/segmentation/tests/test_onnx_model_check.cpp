// The tensor check before OpenCV's importer: models written byte by byte (the protobuf
// wire format of onnx.proto3) with tensors whose dims and data disagree.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/testing/process_scratch.h"
#include "core/text_parse.h"
#include "segmentation/onnx_model_check.h"

namespace orslam {
namespace {

const std::filesystem::path kData = ORSLAM_SEGMENTATION_TEST_DATA;

std::string varint(std::uint64_t n) {
  std::string out;
  do {
    const auto low = static_cast<char>(n & 0x7f);
    n >>= 7;
    out += static_cast<char>(low | (n ? 0x80 : 0));
  } while (n);
  return out;
}
std::string number_field(int field, std::uint64_t value) { return varint(static_cast<std::uint64_t>(field) << 3) + varint(value); }
std::string bytes_field(int field, const std::string& bytes) {
  return varint((static_cast<std::uint64_t>(field) << 3) | 2) + varint(bytes.size()) + bytes;
}

// A FLOAT tensor (data_type 1) named w with the given dims and raw data bytes.
std::string tensor(const std::vector<std::int64_t>& dims, std::size_t raw_bytes) {
  std::string t;
  for (const std::int64_t d : dims) t += number_field(1, static_cast<std::uint64_t>(d));
  return t + number_field(2, 1) + bytes_field(8, "w") + bytes_field(9, std::string(raw_bytes, '\0'));
}

// A model whose graph holds the tensor as an initializer, or as a Constant node's attribute.
std::filesystem::path model_file(const std::string& name, const std::string& tensor_bytes, bool in_attribute = false) {
  const std::string graph = in_attribute ? bytes_field(1, bytes_field(4, "Constant") + bytes_field(5, bytes_field(1, "value") +
                                                                                                      bytes_field(5, tensor_bytes)))
                                         : bytes_field(5, tensor_bytes);
  const std::filesystem::path file = test::process_scratch("segmentation/onnx_check") / name;
  std::ofstream(file, std::ios::binary) << number_field(1, 7) + bytes_field(7, graph);
  return file;
}

std::string error_of(const std::filesystem::path& file) {
  try {
    check_onnx_tensors(read_text_file(file), file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OnnxModelCheck, ShippedAndTestModelsPass) {
  EXPECT_EQ(error_of(std::filesystem::path(ORSLAM_SOURCE_MODELS_DIR) / "segmenter.onnx"), "");
  EXPECT_EQ(error_of(kData / "tiny_gray_3class.onnx"), "");
  EXPECT_EQ(error_of(kData / "tiny_rgb_2class.onnx"), "");
  EXPECT_EQ(error_of(model_file("ok.onnx", tensor({2, 1, 3, 3}, 72))), "");
  EXPECT_EQ(error_of(model_file("ok_constant.onnx", tensor({2, 1, 3, 3}, 72), true)), "");
}

TEST(OnnxModelCheck, DimsTheDataDoesNotHoldAreInputErrors) {
  // 2^40 filters (SIGFPE inside OpenCV), a negative dim, raw data short of the dims (an over-read).
  EXPECT_NE(error_of(model_file("huge.onnx", tensor({std::int64_t{1} << 40, 1, 3, 3}, 16))).find("huge.onnx: not a loadable ONNX model: tensor 'w' has a dimension of 1099511627776"),
            std::string::npos);
  EXPECT_NE(error_of(model_file("negative.onnx", tensor({-2, 1, 3, 3}, 72))).find("has a dimension of -2"), std::string::npos);
  EXPECT_NE(error_of(model_file("short.onnx", tensor({2, 1, 3, 3}, 4))).find("holds 4 bytes of data for 18 elements"),
            std::string::npos);
  EXPECT_NE(error_of(model_file("short_constant.onnx", tensor({2, 1, 3, 3}, 4), true)).find("tensor 'w'"), std::string::npos);
  // Bytes cut off in the middle of a field.
  const std::filesystem::path cut = test::process_scratch("segmentation/onnx_check") / "cut.onnx";
  std::ofstream(cut, std::ios::binary) << number_field(1, 7) + bytes_field(7, bytes_field(5, tensor({2}, 8))).substr(0, 9);
  EXPECT_NE(error_of(cut).find("cut short"), std::string::npos);
}

}  // namespace
}  // namespace orslam
