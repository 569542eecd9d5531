// Vocabulary file, little-endian, every section a multiple of 8 bytes:
//   header (32 bytes): magic "ORSLBOW\0", u32 version = 1, u32 k, u32 levels,
//                      u32 node_count, u32 word_count, u32 reserved = 0
//   u8 child_count[node_count], zero-padded to a multiple of 8 (nodes breadth-first)
//   u8 descriptor[node_count][32]          (node 0, the root, all zero)
//   f64 idf_weight[word_count]             (words = leaves in breadth-first order)
//   u64 checksum: FNV-1a over the 64-bit words of everything before it
// The tree is rebuilt from the child counts alone (see Vocabulary::index_tree).
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "bow/vocabulary.h"
#include "core/error.h"

namespace orslam::bow {

static_assert(std::endian::native == std::endian::little, "vocabulary files are read and written little-endian");

namespace {

constexpr std::array<char, 8> kMagic{'O', 'R', 'S', 'L', 'B', 'O', 'W', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 32;

std::size_t padded8(std::size_t n) { return (n + 7) / 8 * 8; }

std::uint64_t checksum(const std::uint8_t* data, std::size_t bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (std::size_t offset = 0; offset < bytes; offset += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, data + offset, 8);
    hash = (hash ^ word) * 0x100000001b3ull;
  }
  return hash;
}

std::size_t file_bytes(std::uint64_t nodes, std::uint64_t words) {
  return kHeaderBytes + padded8(nodes) + nodes * kDescriptorBytes + words * sizeof(double) + sizeof(std::uint64_t);
}

// Appends raw bytes; the buffer then holds the file in order.
void append(std::vector<std::uint8_t>& buffer, const void* data, std::size_t bytes) {
  const auto* begin = static_cast<const std::uint8_t*>(data);
  buffer.insert(buffer.end(), begin, begin + bytes);
}

void append_u32(std::vector<std::uint8_t>& buffer, std::size_t value) {
  const auto v = static_cast<std::uint32_t>(value);
  append(buffer, &v, sizeof(v));
}

template <typename T>
T get(const std::vector<std::uint8_t>& buffer, std::size_t offset) {
  T value;
  std::memcpy(&value, buffer.data() + offset, sizeof(T));
  return value;
}

}  // namespace

void Vocabulary::save(const std::filesystem::path& path) const {
  if (empty()) throw Error(fmt::format("{}: cannot save an empty vocabulary", path.string()));
  const std::size_t nodes = node_count();
  const std::size_t words = word_count();
  std::vector<std::uint8_t> buffer;
  buffer.reserve(file_bytes(nodes, words));
  append(buffer, kMagic.data(), kMagic.size());
  append_u32(buffer, kVersion);
  append_u32(buffer, static_cast<std::size_t>(k_));
  append_u32(buffer, static_cast<std::size_t>(levels_));
  append_u32(buffer, nodes);
  append_u32(buffer, words);
  append_u32(buffer, 0);
  append(buffer, child_count_.data(), nodes);
  buffer.resize(kHeaderBytes + padded8(nodes), 0);
  append(buffer, node_descriptors_.data(), nodes * kDescriptorBytes);
  append(buffer, word_weights_.data(), words * sizeof(double));
  const std::uint64_t sum = checksum(buffer.data(), buffer.size());
  append(buffer, &sum, sizeof(sum));

  std::error_code ignored;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ignored);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(buffer.data()), static_cast<std::streamsize>(buffer.size()));
  out.close();
  if (!out) throw InputError(path, "cannot write vocabulary file");
}

Vocabulary Vocabulary::load(const std::filesystem::path& path) {
  // A folder opens as a stream whose size reads as -1 (allocated as a huge buffer).
  if (std::filesystem::is_directory(path)) throw InputError(path, "is a folder, not a vocabulary file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path, "cannot open vocabulary file");
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError(path, "cannot read vocabulary file");
  if (size < static_cast<std::streamoff>(kHeaderBytes)) {
    throw InputError(path, fmt::format("not a vocabulary file: {} bytes, shorter than the header", size));
  }
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(size));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(buffer.data()), size);
  if (!in) throw InputError(path, "cannot read vocabulary file");

  if (std::memcmp(buffer.data(), kMagic.data(), kMagic.size()) != 0) {
    throw InputError(path, "not an orslam vocabulary file (wrong magic)");
  }
  const auto version = get<std::uint32_t>(buffer, 8);
  if (version != kVersion) {
    throw InputError(path, fmt::format("vocabulary file version {} not supported (expected {})", version, kVersion));
  }
  Vocabulary vocabulary;
  const auto k = get<std::uint32_t>(buffer, 12);
  const auto levels = get<std::uint32_t>(buffer, 16);
  const auto nodes = get<std::uint32_t>(buffer, 20);
  const auto words = get<std::uint32_t>(buffer, 24);
  if (k < 2 || k > 255 || levels < 1 || levels > 16 || nodes < 2 || words < 1 || words >= nodes) {
    throw InputError(path, fmt::format("invalid vocabulary header: k {}, levels {}, {} nodes, {} words", k, levels,
                                       nodes, words));
  }
  const std::size_t expected = file_bytes(nodes, words);
  if (buffer.size() != expected) {
    throw InputError(path, fmt::format("vocabulary file has {} bytes, its header says {} (truncated?)",
                                       buffer.size(), expected));
  }
  const std::size_t checksum_offset = expected - sizeof(std::uint64_t);
  if (get<std::uint64_t>(buffer, checksum_offset) != checksum(buffer.data(), checksum_offset)) {
    throw InputError(path, "vocabulary file is corrupt (checksum mismatch)");
  }

  vocabulary.k_ = static_cast<int>(k);
  vocabulary.levels_ = static_cast<int>(levels);
  std::size_t offset = kHeaderBytes;
  vocabulary.child_count_.assign(buffer.data() + offset, buffer.data() + offset + nodes);
  offset += padded8(nodes);
  vocabulary.node_descriptors_.resize(nodes);
  std::memcpy(vocabulary.node_descriptors_.data(), buffer.data() + offset, nodes * kDescriptorBytes);
  offset += nodes * kDescriptorBytes;
  vocabulary.word_weights_.resize(words);
  std::memcpy(vocabulary.word_weights_.data(), buffer.data() + offset, words * sizeof(double));
  for (const double w : vocabulary.word_weights_) {
    if (!std::isfinite(w) || w < 0.0) throw InputError(path, "vocabulary file has an invalid word weight");
  }
  if (!vocabulary.index_tree()) {
    throw InputError(path, "vocabulary file's child counts do not describe a tree with its word count");
  }
  return vocabulary;
}

}  // namespace orslam::bow
