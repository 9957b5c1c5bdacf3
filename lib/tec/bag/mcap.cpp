#include "tec/bag/mcap.hpp"

#include <sys/stat.h>
#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

#include "tec/core/error.hpp"

namespace tec::bag::detail {
namespace {

// Over one MCAP record's content.
struct Reader {
  const std::string& s;
  std::size_t at = 0;
  void need(std::uint64_t k) const {
    if (k > s.size() - at) throw Damaged("a record shorter than its fields");
  }
  template <typename T>
  T get() {
    need(sizeof(T));
    const T v = little<T>(reinterpret_cast<const std::uint8_t*>(s.data()) + at);
    at += sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = get<std::uint32_t>();
    need(n);
    std::string out = s.substr(at, n);
    at += n;
    return out;
  }
  void skip(std::uint64_t n) {
    need(n);
    at += std::size_t(n);
  }
};

}  // namespace

Mcap::Mcap(const std::string& path) : f_(std::fopen(path.c_str(), "rb")) {
  if (!f_) fail(Exit::no_input, path, std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  ::fstat(fileno(f_.get()), &st);
  size_ = std::uint64_t(st.st_size);
  index();  // may throw: f_ closes itself
}

const std::string& Mcap::data(const Entry& e) {
  if (e.chunk < 0) {
    buffer_ = read_at(e.offset, e.size);
    return buffer_;
  }
  auto hit = std::find_if(recent_.begin(), recent_.end(), [&](const auto& c) { return c.first == e.chunk; });
  if (hit == recent_.end()) {
    remember(e.chunk, decompress(chunks_[std::size_t(e.chunk)]));
    hit = recent_.begin();
  } else if (hit != recent_.begin()) {
    recent_.splice(recent_.begin(), recent_, hit);
    hit = recent_.begin();
  }
  buffer_.assign(hit->second, e.offset, e.size);
  return buffer_;
}

void Mcap::remember(std::int64_t chunk, std::string bytes) {
  cached_bytes_ += bytes.size();
  recent_.emplace_front(chunk, std::move(bytes));
  while (recent_.size() > 1 && cached_bytes_ > kChunkCacheBytes) {
    cached_bytes_ -= recent_.back().second.size();
    recent_.pop_back();
  }
}

std::string Mcap::read_at(std::uint64_t offset, std::uint64_t n) {
  if (offset > size_ || n > size_ - offset) throw Damaged("a record runs past the end of the file (truncated?)");
  std::string s(n, '\0');
  if (::fseeko(f_.get(), off_t(offset), SEEK_SET) != 0 || std::fread(s.data(), 1, n, f_.get()) != n)
    throw Damaged("cannot read " + std::to_string(n) + " bytes at " + std::to_string(offset));
  return s;
}

void Mcap::schema_or_channel(std::uint8_t op, const std::string& content) {
  Reader r{content};
  if (op == 0x03) {
    const auto id = r.get<std::uint16_t>();
    schemas_[id] = r.str();  // its name: "sensor_msgs/msg/JointState"
  } else {
    const auto id = r.get<std::uint16_t>();
    const auto schema = r.get<std::uint16_t>();
    Channel c;
    c.topic = r.str();
    c.encoding = r.str();
    const auto it = schemas_.find(schema);
    c.type = it == schemas_.end() ? "" : it->second;
    channels[id] = c;
  }
}

// Records of the data section; for a chunk's records, `chunk` and offsets inside it.
void Mcap::records(const std::string& bytes, std::int64_t chunk, std::uint64_t base) {
  std::size_t at = 0;
  while (at < bytes.size()) {
    if (bytes.size() - at < 9) throw Damaged("a chunk ends inside a record header");
    const auto op = std::uint8_t(bytes[at]);
    const auto len = little<std::uint64_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()) + at + 1);
    if (len > bytes.size() - at - 9) throw Damaged("a record inside a chunk runs past it");
    const std::size_t content = at + 9;
    if (op == 0x03 || op == 0x04) schema_or_channel(op, bytes.substr(content, len));
    else if (op == 0x05) message(bytes.substr(content, std::min<std::uint64_t>(len, 22)), len, chunk, base + content);
    at = content + len;
  }
}

void Mcap::message(const std::string& head, std::uint64_t len, std::int64_t chunk, std::uint64_t content) {
  if (len < 22) throw Damaged("a message record of " + std::to_string(len) + " bytes");
  Reader r{head};
  const auto ch = r.get<std::uint16_t>();
  r.get<std::uint32_t>();  // sequence
  const auto log_time = r.get<std::uint64_t>();
  if (!channels.count(ch)) throw Damaged("a message on channel " + std::to_string(ch) + ", which no channel record defines");
  if (log_time > std::uint64_t(INT64_MAX)) throw Damaged("a message's log time is past 2262");
  entries.push_back({std::int64_t(log_time), ch, chunk, content + 22, len - 22});
}

std::string Mcap::decompress(const Chunk& c) {
  std::string out = expand(c);
  // A damaged byte inside a message would otherwise be read as a value.
  if (c.crc != 0 && crc32(out) != c.crc) throw Damaged("a chunk whose records do not match its CRC");
  return out;
}

std::string Mcap::expand(const Chunk& c) {
  const std::string packed = read_at(c.offset, c.size);
  if (c.compression.empty()) {
    if (c.uncompressed != c.size) throw Damaged("an uncompressed chunk whose sizes differ");
    return packed;
  }
  // The stated size bounds the allocation, and is itself bounded (tec-formats(5), LIMITS): a
  // chunk of at most kMaxChunkBytes expanded at most kMaxExpansion-fold (a recorder's chunks are
  // about a megabyte, sensor data compresses a few times); zstd's own frame header must agree
  // before anything is allocated, and the result is checked again after.
  if (c.uncompressed > kMaxChunkBytes)
    throw Damaged("a chunk claims " + std::to_string(c.uncompressed) + " bytes, more than the " + std::to_string(kMaxChunkBytes >> 20) +
                  " MiB a chunk may expand to");
  if (c.uncompressed > kMaxExpansion * c.size + 4096)
    throw Damaged("a chunk claims " + std::to_string(c.uncompressed) + " bytes from " + std::to_string(c.size) + ", more than " +
                  std::to_string(kMaxExpansion) + " times its size");
  if (c.compression == "zstd") {
    const unsigned long long framed = ZSTD_getFrameContentSize(packed.data(), packed.size());
    if (framed != ZSTD_CONTENTSIZE_UNKNOWN && framed != c.uncompressed)
      throw Damaged("a zstd chunk whose frame holds " + std::to_string(framed) + " bytes, not the " + std::to_string(c.uncompressed) +
                    " it states");
  }
  std::string out(c.uncompressed, '\0');
  if (c.compression == "zstd") {
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), packed.data(), packed.size());
    if (ZSTD_isError(n) || n != out.size()) throw Damaged("a zstd chunk does not decompress to its stated size");
    return out;
  }
  if (c.compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw Damaged("lz4 context");
    std::size_t in_at = 0, out_at = 0, ret = 1;
    while (ret != 0 && in_at < packed.size() && out_at < out.size()) {
      std::size_t in_n = packed.size() - in_at, out_n = out.size() - out_at;
      ret = LZ4F_decompress(ctx, out.data() + out_at, &out_n, packed.data() + in_at, &in_n, nullptr);
      if (LZ4F_isError(ret)) break;
      in_at += in_n;
      out_at += out_n;
    }
    LZ4F_freeDecompressionContext(ctx);
    if (LZ4F_isError(ret) || out_at != out.size()) throw Damaged("an lz4 chunk does not decompress to its stated size");
    return out;
  }
  throw Damaged("a chunk compressed with '" + c.compression + "' (zstd, lz4 or none are read)");
}

std::uint32_t crc32(const std::string& bytes, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (unsigned char b : bytes) crc = table[(crc ^ b) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

void Mcap::index() {
  static const char magic[] = "\x89MCAP0\r\n";
  const std::string head = read_at(0, std::min<std::uint64_t>(size_, 8));
  if (head.size() < 8 || head.compare(0, 8, magic, 8) != 0) throw Damaged("not an MCAP file (no magic)");
  std::uint64_t at = 8;
  bool ended = false;
  while (!ended) {
    if (size_ - at < 9) throw Damaged("the file ends inside the data section (a recording cut off? 'mcap recover' rewrites what it holds)");
    const std::string rh = read_at(at, 9);
    const auto op = std::uint8_t(rh[0]);
    const auto len = little<std::uint64_t>(reinterpret_cast<const std::uint8_t*>(rh.data()) + 1);
    if (len > size_ - at - 9)
      throw Damaged("a record at byte " + std::to_string(at) + " runs past the end of the file (a recording cut off? 'mcap recover' rewrites what it holds)");
    const std::uint64_t content = at + 9;
    switch (op) {
      case 0x03:
      case 0x04: schema_or_channel(op, read_at(content, len)); break;
      case 0x05: message(read_at(content, std::min<std::uint64_t>(len, 22)), len, -1, content); break;
      case 0x06: {
        if (len < 8 * 3 + 4 + 4) throw Damaged("a chunk record of " + std::to_string(len) + " bytes");
        const std::string fixed = read_at(content, std::min<std::uint64_t>(len, 8 * 3 + 4 + 4 + 64));
        Reader r{fixed};
        r.get<std::uint64_t>();  // message start time
        r.get<std::uint64_t>();  // message end time
        Chunk c;
        c.uncompressed = r.get<std::uint64_t>();
        c.crc = r.get<std::uint32_t>();
        c.compression = r.str();
        const auto records_len = r.get<std::uint64_t>();
        c.offset = content + r.at;
        if (records_len > len - r.at) throw Damaged("a chunk's records run past the chunk");
        c.size = records_len;
        chunks_.push_back(c);
        const std::int64_t k = std::int64_t(chunks_.size() - 1);
        std::string bytes = decompress(c);
        records(bytes, k, 0);
        remember(k, std::move(bytes));  // a bag under the cache's size is decompressed once
        break;
      }
      case 0x0F: ended = true; break;    // data end: the summary follows
      case 0x02: ended = true; break;    // a footer without data end (old writers)
      default: break;                    // header, indexes, attachments, metadata
    }
    at = content + len;
  }
}

}  // namespace tec::bag::detail
