#include "bow/descriptor.h"

#include <cstring>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam::bow {

void check_descriptor_matrix(const cv::Mat& descriptors, const char* what) {
  if (descriptors.empty()) return;
  if (descriptors.type() != CV_8UC1 || descriptors.cols != static_cast<int>(kDescriptorBytes)) {
    throw Error(fmt::format("{}: expected N x 32 CV_8UC1 binary descriptors, got {} x {} of type {}", what,
                            descriptors.rows, descriptors.cols, descriptors.type()));
  }
}

Descriptor descriptor_from_row(const cv::Mat& descriptors, int row) {
  check_descriptor_matrix(descriptors, "descriptor_from_row");
  Descriptor d;
  std::memcpy(d.data(), descriptors.ptr<std::uint8_t>(row), kDescriptorBytes);
  return d;
}

namespace {

// spread_bits(byte) puts bit j of `byte` into byte lane j of a 64-bit word, so that
// adding spread words counts eight bits at once in eight 8-bit lanes.
constexpr std::array<std::uint64_t, 256> make_spread_table() {
  std::array<std::uint64_t, 256> table{};
  for (std::uint32_t value = 0; value < 256; ++value) {
    std::uint64_t lanes = 0;
    for (int bit = 0; bit < 8; ++bit) {
      if ((value >> bit) & 1u) lanes |= std::uint64_t{1} << (8 * bit);
    }
    table[value] = lanes;
  }
  return table;
}
constexpr std::array<std::uint64_t, 256> kSpread = make_spread_table();

}  // namespace

Descriptor majority_centroid(std::span<const Descriptor> all, std::span<const std::uint32_t> members) {
  std::array<std::uint32_t, 256> counts{};
  std::array<std::uint64_t, kDescriptorBytes> lanes{};
  std::size_t pending = 0;
  const auto flush = [&]() {
    for (std::size_t byte = 0; byte < kDescriptorBytes; ++byte) {
      for (std::size_t bit = 0; bit < 8; ++bit) counts[byte * 8 + bit] += (lanes[byte] >> (8 * bit)) & 0xffu;
      lanes[byte] = 0;
    }
    pending = 0;
  };
  for (const std::uint32_t index : members) {
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(all[index].data());
    for (std::size_t byte = 0; byte < kDescriptorBytes; ++byte) lanes[byte] += kSpread[bytes[byte]];
    if (++pending == 255) flush();  // 8-bit lanes hold at most 255
  }
  flush();
  Descriptor centroid{};
  auto* out = reinterpret_cast<std::uint8_t*>(centroid.data());
  const std::size_t n = members.size();
  for (std::size_t bit = 0; bit < 256; ++bit) {
    if (2 * static_cast<std::size_t>(counts[bit]) >= n) out[bit / 8] |= static_cast<std::uint8_t>(1u << (bit % 8));
  }
  return centroid;
}

}  // namespace orslam::bow
