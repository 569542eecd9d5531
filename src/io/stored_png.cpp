#include "io/stored_png.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <vector>

#include <zlib.h>

#include "core/error.h"
#include "io/adler32.h"

namespace orslam {
namespace {

std::uint32_t big_endian_32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

// The zlib stream, spread over the IDAT chunks, read in order.
class ChunkedStream {
 public:
  explicit ChunkedStream(std::vector<std::span<const unsigned char>> parts) : parts_(std::move(parts)) {}
  // Copies n bytes to out; false when the stream ends first.
  bool read(unsigned char* out, std::size_t n) {
    while (n > 0) {
      if (part_ == parts_.size()) return false;
      const std::span<const unsigned char> part = parts_[part_];
      const std::size_t take = std::min(n, part.size() - offset_);
      std::memcpy(out, part.data() + offset_, take);
      out += take, n -= take, offset_ += take;
      if (offset_ == part.size()) ++part_, offset_ = 0;
    }
    return true;
  }

 private:
  std::vector<std::span<const unsigned char>> parts_;
  std::size_t part_ = 0, offset_ = 0;
};

}  // namespace

bool read_file_bytes(const std::filesystem::path& path, std::vector<unsigned char>& bytes) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return false;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) return false;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return false;
  bytes.resize(static_cast<std::size_t>(size));
  const bool ok = std::fread(bytes.data(), 1, bytes.size(), file) == bytes.size();
  std::fclose(file);
  return ok;
}

std::optional<cv::Mat> decode_stored_png(std::span<const unsigned char> bytes, const std::filesystem::path& path) {
  thread_local std::vector<unsigned char> rows;
  static constexpr unsigned char kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (bytes.size() < 8 + 25 || std::memcmp(bytes.data(), kSignature, 8) != 0) return std::nullopt;
  const auto corrupt = [&](const std::string& what) { return InputError(path, "corrupt PNG: " + what); };

  // Chunks: IHDR first (its CRC checked), the IDAT payloads collected, up to IEND.
  std::size_t at = 8;
  std::uint32_t width = 0, height = 0;
  int bit_depth = 0, colour_type = -1;
  std::vector<std::span<const unsigned char>> idat;
  bool ended = false;
  while (!ended) {
    if (at + 12 > bytes.size()) throw corrupt("truncated chunk");
    const std::uint32_t length = big_endian_32(&bytes[at]);
    if (length > bytes.size() - at - 12) throw corrupt("truncated chunk");
    const unsigned char* type = &bytes[at + 4];
    const unsigned char* data = &bytes[at + 8];
    if (at == 8) {
      if (std::memcmp(type, "IHDR", 4) != 0 || length != 13) throw corrupt("no IHDR chunk first");
      const auto crc = static_cast<std::uint32_t>(crc32(0, type, 4 + length));
      if (crc != big_endian_32(data + length)) throw corrupt("IHDR checksum mismatch");
      width = big_endian_32(data);
      height = big_endian_32(data + 4);
      bit_depth = data[8];
      colour_type = data[9];
      if (data[10] != 0 || data[11] != 0 || data[12] != 0) return std::nullopt;  // interlaced or unknown methods
      const bool grey = colour_type == 0 && (bit_depth == 8 || bit_depth == 16);
      const bool rgb = colour_type == 2 && bit_depth == 8;
      if (!grey && !rgb) return std::nullopt;
      if (width == 0 || height == 0 || width > (1u << 16) || height > (1u << 16)) throw corrupt("bad image size");
    } else if (std::memcmp(type, "IDAT", 4) == 0) {
      idat.emplace_back(data, length);
    } else if (std::memcmp(type, "IEND", 4) == 0) {
      ended = true;
    }
    at += 12 + length;
  }
  if (idat.empty()) throw corrupt("no image data");

  // zlib header, then stored blocks (one header byte each, as zlib level 0 writes them:
  // byte-aligned since every block before is stored) up to the final one, then Adler-32.
  const std::size_t channels = colour_type == 2 ? 3 : 1, sample_bytes = static_cast<std::size_t>(bit_depth / 8);
  const std::size_t row_bytes = width * channels * sample_bytes, total = (row_bytes + 1) * height;
  ChunkedStream stream(std::move(idat));
  unsigned char header[5];
  if (!stream.read(header, 2)) throw corrupt("truncated image data");
  if ((header[0] & 0x0F) != 8 || ((header[0] << 8) | header[1]) % 31 != 0 || (header[1] & 0x20) != 0) {
    throw corrupt("bad zlib header");
  }
  std::size_t filled = 0;
  for (bool final_block = false; !final_block;) {
    if (!stream.read(header, 1)) throw corrupt("truncated image data");
    if ((header[0] & 0x06) != 0) return std::nullopt;  // a compressed block: not this kind of PNG
    // Stored blocks hold every byte of the rows, so the file must be larger than them
    // (checked before a forged size could allocate gigabytes).
    if (filled == 0 && total > bytes.size()) throw corrupt("truncated image data");
    if (filled == 0) rows.resize(total);
    final_block = (header[0] & 0x01) != 0;
    if (!stream.read(header + 1, 4)) throw corrupt("truncated image data");
    const std::uint32_t length = header[1] | (header[2] << 8), complement = header[3] | (header[4] << 8);
    if ((length ^ 0xFFFFu) != complement) throw corrupt("bad stored block length");
    if (length > total - filled) throw corrupt("more image data than the header says");
    if (!stream.read(rows.data() + filled, length)) throw corrupt("truncated image data");
    filled += length;
  }
  if (filled != total) throw corrupt("less image data than the header says");
  unsigned char adler[4];
  if (!stream.read(adler, 4)) throw corrupt("truncated image data");
  if (adler32(1, std::span<const unsigned char>(rows.data(), total)) != big_endian_32(adler)) {
    throw corrupt("image data checksum mismatch");
  }

  // Rows: a filter byte (0: none) and the samples, 16-bit ones big-endian.
  for (std::uint32_t r = 0; r < height; ++r) {
    if (rows[r * (row_bytes + 1)] != 0) return std::nullopt;  // filtered rows: not this kind of PNG
  }
  cv::Mat image(static_cast<int>(height), static_cast<int>(width),
                bit_depth == 16 ? CV_16UC1 : (channels == 3 ? CV_8UC3 : CV_8UC1));
  for (std::uint32_t r = 0; r < height; ++r) {
    const unsigned char* row = rows.data() + r * (row_bytes + 1);
    if (bit_depth == 8) {
      std::memcpy(image.ptr(static_cast<int>(r)), row + 1, row_bytes);
    } else {
      auto* out = image.ptr<std::uint16_t>(static_cast<int>(r));
      for (std::uint32_t x = 0; x < width; ++x) {
        out[x] = static_cast<std::uint16_t>((row[1 + 2 * x] << 8) | row[2 + 2 * x]);
      }
    }
  }
  return image;
}

}  // namespace orslam
