#include "io/adler32.h"

#include <algorithm>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace orslam {
namespace {

constexpr std::uint64_t kModulus = 65521;
// zlib's NMAX rounded down to whole 16-byte steps (5552 = 347 * 16): how many bytes a
// block sums before its reduction, so that the 32-bit weighted lanes cannot overflow.
constexpr std::size_t kStepsPerBlock = 347;

}  // namespace

std::uint32_t adler32(std::uint32_t adler, std::span<const unsigned char> bytes) {
  std::uint64_t a = adler & 0xffff, b = adler >> 16;
  const unsigned char* data = bytes.data();
  std::size_t n = bytes.size();
#ifdef __SSE2__
  // Over a block of 16-byte steps x_k: a grows by the sum of its bytes, b by 16 a for each
  // step, plus 16 times the sum of the steps before each, plus sum_j (16 - j) x_k[j].
  const __m128i zero = _mm_setzero_si128();
  const __m128i first_weights = _mm_setr_epi16(16, 15, 14, 13, 12, 11, 10, 9);
  const __m128i last_weights = _mm_setr_epi16(8, 7, 6, 5, 4, 3, 2, 1);
  while (n >= 16) {
    const std::size_t steps = std::min(n / 16, kStepsPerBlock);
    __m128i sum = zero, sums_before = zero, weighted = zero;  // 64-, 64- and 32-bit lanes
    for (std::size_t k = 0; k < steps; ++k, data += 16) {
      const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(data));
      sums_before = _mm_add_epi64(sums_before, sum);
      sum = _mm_add_epi64(sum, _mm_sad_epu8(x, zero));
      weighted = _mm_add_epi32(weighted, _mm_madd_epi16(_mm_unpacklo_epi8(x, zero), first_weights));
      weighted = _mm_add_epi32(weighted, _mm_madd_epi16(_mm_unpackhi_epi8(x, zero), last_weights));
    }
    n -= steps * 16;
    alignas(16) std::uint64_t sum_lanes[2], before_lanes[2];
    alignas(16) std::uint32_t weighted_lanes[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(sum_lanes), sum);
    _mm_store_si128(reinterpret_cast<__m128i*>(before_lanes), sums_before);
    _mm_store_si128(reinterpret_cast<__m128i*>(weighted_lanes), weighted);
    const std::uint64_t block_sum = sum_lanes[0] + sum_lanes[1];
    const std::uint64_t weighted_sum = std::uint64_t{weighted_lanes[0]} + weighted_lanes[1] + weighted_lanes[2] + weighted_lanes[3];
    b = (b + 16 * steps * a + 16 * (before_lanes[0] + before_lanes[1]) + weighted_sum) % kModulus;
    a = (a + block_sum) % kModulus;
  }
#endif
  // The rest (all of it without SSE2), reduced every kStepsPerBlock * 16 bytes as zlib does.
  while (n > 0) {
    const std::size_t block = std::min(n, kStepsPerBlock * 16);
    for (std::size_t i = 0; i < block; ++i) {
      a += data[i];
      b += a;
    }
    data += block;
    n -= block;
    a %= kModulus;
    b %= kModulus;
  }
  return static_cast<std::uint32_t>((b << 16) | a);
}

}  // namespace orslam
