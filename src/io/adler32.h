#pragma once
// Adler-32 (RFC 1950), the checksum closing a zlib stream, in 16-byte SSE2 steps: zlib's
// own loop (Debian's build) took 4% of a SLAM run's CPU over the stored PNGs' samples.
#include <cstdint>
#include <span>

namespace orslam {

// The checksum after `adler` continues over bytes (start a stream with 1), as zlib's adler32_z.
std::uint32_t adler32(std::uint32_t adler, std::span<const unsigned char> bytes);

}  // namespace orslam
