#include "sim/random.h"

#include <array>

namespace orslam::sim {
namespace {

std::array<float, 65536> make_gaussian_table() {
  std::array<float, 65536> table{};
  Rng rng(0x6A09E667F3BCC909ull);
  for (float& v : table) v = static_cast<float>(rng.normal());
  return table;
}

}  // namespace

float hash_gaussian(std::uint64_t key, std::uint64_t index) {
  static const std::array<float, 65536> table = make_gaussian_table();
  return table[hash32(key, index) & 0xFFFFu];
}

}  // namespace orslam::sim
