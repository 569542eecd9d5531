// The SSE2 Adler-32 against zlib's on lengths around its 16-byte steps and its reduction
// blocks, on random bytes and on all-255 ones (the largest sums), and continued streams.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <zlib.h>

#include "io/adler32.h"

namespace orslam {
namespace {

std::uint32_t zlib_adler32(std::uint32_t adler, const std::vector<unsigned char>& bytes, std::size_t from, std::size_t n) {
  return static_cast<std::uint32_t>(adler32_z(adler, bytes.data() + from, n));
}

TEST(Adler32, MatchesZlib) {
  std::mt19937 rng(7);
  std::vector<unsigned char> random(3 << 20), full(3 << 20, 255);
  for (unsigned char& c : random) c = static_cast<unsigned char>(rng());
  std::vector<std::size_t> lengths = {0, 1, 15, 16, 17, 31, 32, 5551, 5552, 5553, 5568, 11104, 11105, 614400, 3 << 20};
  std::uniform_int_distribution<std::size_t> any(0, 200000);
  for (int i = 0; i < 40; ++i) lengths.push_back(any(rng));
  for (const std::vector<unsigned char>* bytes : {&random, &full}) {
    for (const std::size_t n : lengths) {
      const std::span<const unsigned char> all(bytes->data(), n);
      EXPECT_EQ(adler32(1, all), zlib_adler32(1, *bytes, 0, n)) << n;
      // Continued from a checksum of the bytes before, from an offset that is not 16-aligned.
      const std::size_t split = n / 3;
      const std::uint32_t head = adler32(1, all.first(split));
      EXPECT_EQ(adler32(head, all.subspan(split)), zlib_adler32(1, *bytes, 0, n)) << n << " split at " << split;
    }
  }
}

}  // namespace
}  // namespace orslam
