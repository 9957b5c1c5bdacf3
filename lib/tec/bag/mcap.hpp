#pragma once
// MCAP files (mcap.dev/spec), as rosbag2 writes them: magic, then records (opcode u8, length
// u64, content). Messages lie in the data section, bare or inside chunks (compressed with zstd
// or lz4, or not). Indexed once on opening; every length is checked against the file.
#include <cstdint>
#include <cstdio>
#include <list>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tec/bag/cdr.hpp"

namespace tec::bag::detail {

// CRC-32 (ISO-HDLC, zlib's): what MCAP's crc fields hold.
std::uint32_t crc32(const std::string& bytes, std::uint32_t crc = 0);

// A topic as a ROS 2 storage file declares it.
struct Channel {
  std::string topic, type, encoding;
};

class Mcap {
 public:
  explicit Mcap(const std::string& path);

  std::map<std::uint16_t, Channel> channels;
  struct Entry {
    std::int64_t ns;
    std::uint16_t channel;
    std::int64_t chunk;          // index into chunks_, or −1: a bare message at `offset` in the file
    std::uint64_t offset, size;  // of the message's data
  };
  std::vector<Entry> entries;  // in file order

  // The data of an entry. Messages are visited in log-time order, which in a file whose chunks
  // overlap in time (a writer that chunks per topic) alternates between chunks: the most
  // recently used decompressed chunks are kept, up to kChunkCacheBytes (always at least one).
  const std::string& data(const Entry& e);

 private:
  struct Chunk {
    std::uint64_t offset, size, uncompressed;  // of the compressed records
    std::uint32_t crc = 0;                     // of the uncompressed records (0: not computed)
    std::string compression;
  };
  void remember(std::int64_t chunk, std::string bytes);
  std::string read_at(std::uint64_t offset, std::uint64_t n);
  void schema_or_channel(std::uint8_t op, const std::string& content);
  void records(const std::string& bytes, std::int64_t chunk, std::uint64_t base);
  void message(const std::string& head, std::uint64_t len, std::int64_t chunk, std::uint64_t content);
  std::string decompress(const Chunk& c);  // expanded, its CRC checked
  std::string expand(const Chunk& c);
  void index();

  struct Close {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Close> f_;
  std::uint64_t size_ = 0;
  std::map<std::uint16_t, std::string> schemas_;
  std::vector<Chunk> chunks_;
  static constexpr std::uint64_t kChunkCacheBytes = 256ull << 20;
  static constexpr std::uint64_t kMaxChunkBytes = 256ull << 20;  // a chunk's records, expanded
  static constexpr std::uint64_t kMaxExpansion = 1100;           // times its compressed size, as HDF5's rule
  std::string buffer_;
  std::list<std::pair<std::int64_t, std::string>> recent_;  // decompressed chunks, most recent first
  std::uint64_t cached_bytes_ = 0;
};

}  // namespace tec::bag::detail
