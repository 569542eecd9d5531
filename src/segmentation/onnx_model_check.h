#pragma once
// A look at an ONNX file's tensors before OpenCV's importer reads it: OpenCV 4.6 trusts
// a tensor's dims against the data it carries, so a file with a dimension of 2^40 or
// raw data shorter than its dims say killed the process (SIGFPE) or read past a buffer.
#include <filesystem>
#include <string_view>

namespace orslam {

// Walks the protobuf of a model file's bytes (ModelProto -> graph -> initializers, and the
// tensors of node attributes, subgraphs included) and throws InputError naming the file and the tensor
// when the wire format is broken, a dimension is negative or too large, or a tensor's
// data does not hold as many elements as its dims say.
void check_onnx_tensors(std::string_view bytes, const std::filesystem::path& model);

}  // namespace orslam
