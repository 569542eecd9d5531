#pragma once
// Deterministic randomness for the simulator. Scene construction draws from a
// seeded SplitMix64 stream (no std:: distributions, whose output differs between
// standard libraries); per-pixel sensor noise is a counter-based hash of
// (stream key, pixel index), so output never depends on evaluation order.
#include <cmath>
#include <cstdint>

namespace orslam::sim {

// SplitMix64 finalizer (Steele et al. 2014): a bijective 64-bit mixer.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Key of one noise stream, e.g. (seed, camera, frame, channel).
inline std::uint64_t noise_key(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0) {
  return mix64(mix64(mix64(seed ^ 0x5851F42D4C957F2Dull) ^ a) ^ (b * 0x2545F4914F6CDD1Dull)) ^ (c * 0x9E3779B97F4A7C15ull);
}

inline std::uint32_t hash32(std::uint64_t key, std::uint64_t index) {
  return static_cast<std::uint32_t>(mix64(key + index * 0xD1B54A32D192ED03ull) >> 32);
}

// Uniform in [0, 1).
inline float hash_uniform(std::uint64_t key, std::uint64_t index) {
  return static_cast<float>(hash32(key, index) >> 8) * (1.0f / 16777216.0f);
}

// Standard normal sample from a fixed table of 2^16 Box-Muller values.
float hash_gaussian(std::uint64_t key, std::uint64_t index);

// Sequential generator for scene construction.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(mix64(seed)) {}
  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    return mix64(state_);
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi_inclusive) {
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi_inclusive - lo + 1));
  }
  double normal() {
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace orslam::sim
