#include "segmentation/onnx_model_check.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam {
namespace {

// Field numbers of onnx.proto3 (ModelProto, GraphProto, NodeProto, AttributeProto, TensorProto).
constexpr int kModelGraph = 7;
constexpr int kGraphNode = 1, kGraphInitializer = 5;
constexpr int kNodeAttribute = 5;
constexpr int kAttributeTensor = 5, kAttributeGraph = 6, kAttributeTensors = 10, kAttributeGraphs = 11;
constexpr int kTensorDims = 1, kTensorDataType = 2, kTensorFloatData = 4, kTensorInt32Data = 5, kTensorInt64Data = 7,
              kTensorName = 8, kTensorRawData = 9, kTensorDoubleData = 10, kTensorUint64Data = 11,
              kTensorDataLocation = 14;
constexpr std::uint64_t kMaxElements = std::uint64_t{1} << 31;  // OpenCV's Mat counts in int

struct BrokenWire {};  // the bytes are no protobuf message (truncated, or not ONNX at all)

struct Field {
  int number = 0;
  int wire_type = 0;
  std::uint64_t value = 0;  // varint and fixed fields
  std::string_view bytes;   // length-delimited fields
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : at_(bytes.data()), end_(bytes.data() + bytes.size()) {}
  bool done() const { return at_ == end_; }

  std::uint64_t varint() {
    std::uint64_t value = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (at_ == end_) throw BrokenWire{};
      const auto byte = static_cast<std::uint8_t>(*at_++);
      value |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
      if ((byte & 0x80) == 0) return value;
    }
    throw BrokenWire{};
  }

  Field next() {
    Field f;
    const std::uint64_t key = varint();
    f.number = static_cast<int>(key >> 3);
    f.wire_type = static_cast<int>(key & 7);
    switch (f.wire_type) {
      case 0: f.value = varint(); break;
      case 1: f.bytes = take(8); break;
      case 2: {
        const std::uint64_t size = varint();
        if (size > static_cast<std::uint64_t>(end_ - at_)) throw BrokenWire{};
        f.bytes = take(static_cast<std::size_t>(size));
        break;
      }
      case 5: f.bytes = take(4); break;
      default: throw BrokenWire{};  // groups (3, 4) are not in ONNX; 6, 7 do not exist
    }
    return f;
  }

 private:
  std::string_view take(std::size_t n) {
    if (n > static_cast<std::size_t>(end_ - at_)) throw BrokenWire{};
    const std::string_view out(at_, n);
    at_ += n;
    return out;
  }
  const char* at_;
  const char* end_;
};

// Bytes per element of TensorProto.DataType, or 0 where raw_data's size says nothing (STRING, unknown).
std::size_t element_bytes(std::uint64_t data_type) {
  switch (data_type) {
    case 2: case 3: case 9: return 1;            // UINT8, INT8, BOOL
    case 4: case 5: case 10: case 16: return 2;  // UINT16, INT16, FLOAT16, BFLOAT16
    case 1: case 6: case 12: return 4;           // FLOAT, INT32, UINT32
    case 7: case 11: case 13: case 14: return 8;  // INT64, DOUBLE, UINT64, COMPLEX64
    case 15: return 16;                          // COMPLEX128
    default: return 0;
  }
}

// Elements a repeated numeric field holds: packed (one length-delimited run) or one per field.
std::uint64_t packed_count(const Field& f, std::size_t fixed_bytes) {
  if (f.wire_type != 2) return 1;
  if (fixed_bytes > 0) return f.bytes.size() / fixed_bytes;
  std::uint64_t n = 0;  // varints: one per byte without the continuation bit
  for (const char c : f.bytes) n += (static_cast<std::uint8_t>(c) & 0x80) == 0 ? 1 : 0;
  return n;
}

class TensorCheck {
 public:
  explicit TensorCheck(const std::filesystem::path& file) : file_(file) {}

  void model(std::string_view bytes) {
    Reader r(bytes);
    while (!r.done()) {
      const Field f = r.next();
      if (f.number == kModelGraph && f.wire_type == 2) graph(f.bytes);
    }
  }

 private:
  void graph(std::string_view bytes) {
    Reader r(bytes);
    while (!r.done()) {
      const Field f = r.next();
      if (f.wire_type != 2) continue;
      if (f.number == kGraphInitializer) tensor(f.bytes);
      if (f.number == kGraphNode) node(f.bytes);
    }
  }

  void node(std::string_view bytes) {
    Reader r(bytes);
    while (!r.done()) {
      const Field f = r.next();
      if (f.number == kNodeAttribute && f.wire_type == 2) attribute(f.bytes);
    }
  }

  void attribute(std::string_view bytes) {
    Reader r(bytes);
    while (!r.done()) {
      const Field f = r.next();
      if (f.wire_type != 2) continue;
      if (f.number == kAttributeTensor || f.number == kAttributeTensors) tensor(f.bytes);
      if (f.number == kAttributeGraph || f.number == kAttributeGraphs) graph(f.bytes);
    }
  }

  void tensor(std::string_view bytes) {
    std::string name = "(unnamed)";
    std::vector<std::uint64_t> dims;  // int64 on the wire: a negative one reads as a huge unsigned
    std::uint64_t data_type = 0, typed = 0;
    std::optional<std::size_t> raw;
    bool typed_present = false, external = false;
    Reader r(bytes);
    while (!r.done()) {
      const Field f = r.next();
      switch (f.number) {
        case kTensorDims:
          if (f.wire_type == 0) {
            dims.push_back(f.value);
          } else if (f.wire_type == 2) {  // packed
            Reader packed(f.bytes);
            while (!packed.done()) dims.push_back(packed.varint());
          }
          break;
        case kTensorDataType: data_type = f.value; break;
        case kTensorName: name = std::string(f.bytes); break;
        case kTensorRawData: raw = f.bytes.size(); break;
        case kTensorFloatData: typed += packed_count(f, 4), typed_present = true; break;
        case kTensorDoubleData: typed += packed_count(f, 8), typed_present = true; break;
        case kTensorInt32Data:
        case kTensorInt64Data:
        case kTensorUint64Data: typed += packed_count(f, 0), typed_present = true; break;
        case kTensorDataLocation: external = f.value == 1; break;
        default: break;
      }
    }
    std::uint64_t elements = 1;
    for (const std::uint64_t dim : dims) {
      if (dim > kMaxElements) throw problem(name, fmt::format("has a dimension of {}", static_cast<std::int64_t>(dim)));
      elements *= dim;
      if (elements > kMaxElements) throw problem(name, "has more than 2^31 elements");
    }
    if (external || element_bytes(data_type) == 0) return;  // data elsewhere, or strings
    if (raw) {
      if (*raw != elements * element_bytes(data_type)) {
        throw problem(name, fmt::format("holds {} bytes of data for {} elements of {} bytes", *raw, elements,
                                        element_bytes(data_type)));
      }
    } else if (typed_present || elements > 0) {
      if (typed != elements) throw problem(name, fmt::format("holds {} values for {} elements", typed, elements));
    }
  }

  InputError problem(const std::string& tensor, const std::string& what) const {
    return InputError(file_, fmt::format("not a loadable ONNX model: tensor '{}' {}", tensor, what));
  }

  const std::filesystem::path& file_;
};

}  // namespace

void check_onnx_tensors(std::string_view bytes, const std::filesystem::path& model) {
  try {
    TensorCheck(model).model(bytes);
  } catch (const BrokenWire&) {
    throw InputError(model, "not a loadable ONNX model (not a protobuf message, or cut short)");
  }
}

}  // namespace orslam
