// ROS 2 bags: rosbag2's storage formats (MCAP, the default since Iron; sqlite3, Foxy to Humble)
// holding CDR-encoded messages. Debian packages no ROS 2 library, so the reader is tec's own:
// every length is checked against the bytes that hold it before anything is allocated.
#include <lz4frame.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <list>
#include <map>
#include <stdexcept>

#include "tec/bag/source.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"

namespace tec::bag::detail {
namespace {

namespace fs = std::filesystem;

// A damaged record or message: the caller names the file.
struct Damaged : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <typename T>
T little(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;  // x86-64 and aarch64 hosts are little-endian, as MCAP's fields are
}

// ---- CDR (XCDR1, the encoding rmw_fastrtps and rmw_cyclonedds write): a 4-byte
// encapsulation header, then fields aligned to their size from the end of that header.
class Cdr {
 public:
  explicit Cdr(const std::string& bytes) : p_(reinterpret_cast<const std::uint8_t*>(bytes.data())), n_(bytes.size()) {
    if (n_ < 4) throw Damaged("a CDR message of " + std::to_string(n_) + " bytes (no encapsulation header)");
    if (p_[0] != 0 || p_[1] > 1)
      throw Damaged("CDR encapsulation " + std::to_string(p_[0]) + "," + std::to_string(p_[1]) +
                    " (only plain CDR, big or little endian, is read)");
    swap_ = p_[1] == 0;  // 0: big endian
    at_ = 4;
  }
  template <typename T>
  T get() {
    align(sizeof(T));
    need(sizeof(T));
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, p_ + at_, sizeof(T));
    if (swap_) std::reverse(b, b + sizeof(T));
    at_ += sizeof(T);
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  // A sequence's length, checked against the bytes left at `element` bytes each at least.
  std::uint32_t count(std::size_t element) {
    const auto c = get<std::uint32_t>();
    if (element && std::uint64_t(c) * element > n_ - at_)
      throw Damaged("a sequence of " + std::to_string(c) + " elements in " + std::to_string(n_ - at_) + " bytes");
    return c;
  }
  template <typename S>
  void string(S& out) {
    const std::uint32_t len = count(1);  // with its terminating NUL
    out.assign(reinterpret_cast<const char*>(p_ + at_), len ? len - 1 : 0);
    at_ += len;
  }
  const std::uint8_t* bytes(std::size_t len) {
    need(len);
    const std::uint8_t* b = p_ + at_;
    at_ += len;
    return b;
  }

 private:
  void align(std::size_t a) {
    const std::size_t off = (at_ - 4 + a - 1) / a * a;
    at_ = std::min(n_, 4 + off);
  }
  void need(std::size_t k) const {
    if (k > n_ - at_) throw Damaged("the message ends " + std::to_string(k - (n_ - at_)) + " bytes early");
  }
  const std::uint8_t* p_;
  std::size_t n_, at_ = 0;
  bool swap_ = false;
};

template <typename H>
void header(Cdr& c, H& h) {
  const auto sec = c.get<std::int32_t>();
  const auto nsec = c.get<std::uint32_t>();
  if (sec < 0 || nsec >= 1000000000u) throw Damaged("a header stamp of " + std::to_string(sec) + " s " + std::to_string(nsec) + " ns");
  h.stamp.sec = std::uint32_t(sec);
  h.stamp.nsec = nsec;
  c.string(h.frame_id);
}

template <typename V>
void doubles(Cdr& c, V& v) {
  const std::uint32_t k = c.count(8);
  v.resize(k);
  for (std::uint32_t i = 0; i < k; ++i) v[i] = c.get<double>();
}

std::shared_ptr<JointState> decode_joint_state(const std::string& b) {
  Cdr c(b);
  auto m = std::make_shared<JointState>();
  header(c, m->header);
  const std::uint32_t names = c.count(4);
  m->name.resize(names);
  for (auto& n : m->name) c.string(n);
  doubles(c, m->position);
  doubles(c, m->velocity);
  doubles(c, m->effort);
  return m;
}

std::shared_ptr<WrenchStamped> decode_wrench(const std::string& b) {
  Cdr c(b);
  auto m = std::make_shared<WrenchStamped>();
  header(c, m->header);
  for (auto* v : {&m->wrench.force, &m->wrench.torque}) {
    v->x = c.get<double>();
    v->y = c.get<double>();
    v->z = c.get<double>();
  }
  return m;
}

std::shared_ptr<PointCloud2> decode_cloud(const std::string& b) {
  Cdr c(b);
  auto m = std::make_shared<PointCloud2>();
  header(c, m->header);
  m->height = c.get<std::uint32_t>();
  m->width = c.get<std::uint32_t>();
  const std::uint32_t fields = c.count(13);
  m->fields.resize(fields);
  for (auto& f : m->fields) {
    c.string(f.name);
    f.offset = c.get<std::uint32_t>();
    f.datatype = c.get<std::uint8_t>();
    f.count = c.get<std::uint32_t>();
  }
  m->is_bigendian = c.get<std::uint8_t>();
  m->point_step = c.get<std::uint32_t>();
  m->row_step = c.get<std::uint32_t>();
  const std::uint32_t k = c.count(1);
  const std::uint8_t* data = c.bytes(k);
  m->data.assign(data, data + k);
  m->is_dense = c.get<std::uint8_t>();
  return m;
}

struct Channel {
  std::string topic, type, encoding;
};

class Ros2Message : public Message {
 public:
  Ros2Message(const Channel& ch, std::int64_t ns, const std::string& bytes) : ch_(ch), ns_(ns), bytes_(bytes) {}
  const std::string& topic() const override { return ch_.topic; }
  std::int64_t receive_ns() const override { return ns_; }
  std::shared_ptr<JointState> joint_state() const override { return as("sensor_msgs/JointState", decode_joint_state); }
  std::shared_ptr<WrenchStamped> wrench() const override { return as("geometry_msgs/WrenchStamped", decode_wrench); }
  std::shared_ptr<PointCloud2> cloud() const override { return as("sensor_msgs/PointCloud2", decode_cloud); }

 private:
  template <typename F>
  auto as(const char* type, F decode) const -> decltype(decode(std::string())) {
    if (common_type(ch_.type) != type) return nullptr;
    if (ch_.encoding != "cdr") throw Damaged(ch_.topic + " is encoded as '" + ch_.encoding + "', not cdr");
    try {
      return decode(bytes_);
    } catch (const Damaged& e) {
      throw Damaged("a message on " + ch_.topic + ": " + e.what());
    }
  }
  const Channel& ch_;
  std::int64_t ns_;
  const std::string& bytes_;
};

// ---- MCAP (mcap.dev/spec): magic, then records (opcode u8, length u64, content). Messages
// lie in the data section, bare or inside chunks (compressed with zstd or lz4, or not).
class Mcap {
 public:
  explicit Mcap(const std::string& path) : f_(std::fopen(path.c_str(), "rb")) {
    if (!f_) fail(Exit::no_input, path, std::string("cannot open: ") + std::strerror(errno));
    struct stat st {};
    ::fstat(fileno(f_.get()), &st);
    size_ = std::uint64_t(st.st_size);
    index();  // may throw: f_ closes itself
  }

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
  const std::string& data(const Entry& e) {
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

 private:
  void remember(std::int64_t chunk, std::string bytes) {
    cached_bytes_ += bytes.size();
    recent_.emplace_front(chunk, std::move(bytes));
    while (recent_.size() > 1 && cached_bytes_ > kChunkCacheBytes) {
      cached_bytes_ -= recent_.back().second.size();
      recent_.pop_back();
    }
  }

  struct Chunk {
    std::uint64_t offset, size, uncompressed;  // of the compressed records
    std::string compression;
  };

  std::string read_at(std::uint64_t offset, std::uint64_t n) {
    if (offset > size_ || n > size_ - offset) throw Damaged("a record runs past the end of the file (truncated?)");
    std::string s(n, '\0');
    if (::fseeko(f_.get(), off_t(offset), SEEK_SET) != 0 || std::fread(s.data(), 1, n, f_.get()) != n)
      throw Damaged("cannot read " + std::to_string(n) + " bytes at " + std::to_string(offset));
    return s;
  }

  struct Reader {  // over one record's content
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

  void schema_or_channel(std::uint8_t op, const std::string& content) {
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
  void records(const std::string& bytes, std::int64_t chunk, std::uint64_t base) {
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

  void message(const std::string& head, std::uint64_t len, std::int64_t chunk, std::uint64_t content) {
    if (len < 22) throw Damaged("a message record of " + std::to_string(len) + " bytes");
    Reader r{head};
    const auto ch = r.get<std::uint16_t>();
    r.get<std::uint32_t>();  // sequence
    const auto log_time = r.get<std::uint64_t>();
    if (!channels.count(ch)) throw Damaged("a message on channel " + std::to_string(ch) + ", which no channel record defines");
    if (log_time > std::uint64_t(INT64_MAX)) throw Damaged("a message's log time is past 2262");
    entries.push_back({std::int64_t(log_time), ch, chunk, content + 22, len - 22});
  }

  std::string decompress(const Chunk& c) {
    const std::string packed = read_at(c.offset, c.size);
    if (c.compression.empty()) {
      if (c.uncompressed != c.size) throw Damaged("an uncompressed chunk whose sizes differ");
      return packed;
    }
    // The stated size bounds the allocation: a chunk expands at most ~255× (lz4) to ~32000× (zstd
    // of zeros); a lying size is refused before allocating, and checked again after.
    if (c.uncompressed > (std::uint64_t(1) << 34) || c.uncompressed > 65536 * std::max<std::uint64_t>(c.size, 1))
      throw Damaged("a chunk claims " + std::to_string(c.uncompressed) + " bytes from " + std::to_string(c.size));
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

  void index() {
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
          r.get<std::uint32_t>();  // crc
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

  struct Close {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Close> f_;
  std::uint64_t size_ = 0;
  std::map<std::uint16_t, std::string> schemas_;
  std::vector<Chunk> chunks_;
  static constexpr std::uint64_t kChunkCacheBytes = 256ull << 20;
  std::string buffer_;
  std::list<std::pair<std::int64_t, std::string>> recent_;  // decompressed chunks, most recent first
  std::uint64_t cached_bytes_ = 0;
};

// ---- sqlite3 (rosbag2_storage_default_plugins): topics(id, name, type, serialization_format),
// messages(topic_id, timestamp, data).
class Db3 {
 public:
  explicit Db3(const std::string& path) {
    sqlite3* db = nullptr;
    const int rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
    db_.reset(db);  // closed however this ends, also when it throws
    if (rc != SQLITE_OK) throw Damaged(error());
    const Statement s = prepare("SELECT id, name, type, serialization_format FROM topics");
    while (step(s.get())) topics[sqlite3_column_int64(s.get(), 0)] = {text(s.get(), 1), text(s.get(), 2), text(s.get(), 3)};
  }

  std::map<std::int64_t, Channel> topics;

  template <typename F>
  void each(F&& visit) {
    const Statement s = prepare("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id");
    std::string data;
    while (step(s.get())) {
      const std::int64_t id = sqlite3_column_int64(s.get(), 0);
      const auto it = topics.find(id);
      if (it == topics.end()) throw Damaged("a message of topic id " + std::to_string(id) + ", which is not in the topics table");
      const auto* p = static_cast<const char*>(sqlite3_column_blob(s.get(), 2));
      data.assign(p ? p : "", std::size_t(sqlite3_column_bytes(s.get(), 2)));
      visit(it->second, std::int64_t(sqlite3_column_int64(s.get(), 1)), data);
    }
  }

 private:
  struct Close {
    void operator()(sqlite3* db) const { sqlite3_close(db); }
    void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
  };
  using Statement = std::unique_ptr<sqlite3_stmt, Close>;

  std::string error() const {
    return std::string("not a readable rosbag2 sqlite3 file: ") + (db_ ? sqlite3_errmsg(db_.get()) : "cannot open");
  }
  Statement prepare(const char* sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_.get(), sql, -1, &s, nullptr) != SQLITE_OK) {
      sqlite3_finalize(s);
      throw Damaged(error());
    }
    return Statement(s);
  }
  bool step(sqlite3_stmt* s) {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw Damaged(error());
  }
  static std::string text(sqlite3_stmt* s, int col) {
    const unsigned char* t = sqlite3_column_text(s, col);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  std::unique_ptr<sqlite3, Close> db_;
};

std::string head_of(const std::string& path, std::size_t n) {
  std::ifstream f(path, std::ios::binary);
  std::string s(n, '\0');
  f.read(s.data(), std::streamsize(n));
  s.resize(std::size_t(f.gcount()));
  return s;
}

bool is_mcap(const std::string& path) { return head_of(path, 8) == std::string("\x89MCAP0\r\n", 8); }
bool is_db3(const std::string& path) { return head_of(path, 16) == std::string("SQLite format 3\0", 16); }

// The storage files of a bag directory: metadata.yaml's relative_file_paths, or else every
// .mcap/.db3 file in it, by name.
std::vector<std::string> storage_files(const std::string& dir) {
  std::vector<std::string> files;
  const fs::path meta = fs::path(dir) / "metadata.yaml";
  if (fs::exists(meta)) {
    std::ifstream in(meta);
    std::string line;
    bool in_list = false;
    while (std::getline(in, line)) {
      const std::string_view t = trim(line);
      if (starts_with(t, "compression_mode:")) {
        std::string mode(trim(t.substr(17)));
        mode.erase(std::remove(mode.begin(), mode.end(), '"'), mode.end());
        mode.erase(std::remove(mode.begin(), mode.end(), '\''), mode.end());
        if (!mode.empty() && mode != "NONE" && mode != "none")
          fail(Exit::data, dir, "compressed by rosbag2 (compression_mode " + mode + "): run 'ros2 bag decompress' on it first");
      }
      if (starts_with(t, "relative_file_paths:")) {
        in_list = true;
        continue;
      }
      if (in_list) {
        if (starts_with(t, "- ")) {
          std::string name(trim(t.substr(2)));
          if (name.size() >= 2 && (name.front() == '"' || name.front() == '\'')) name = name.substr(1, name.size() - 2);
          files.push_back((fs::path(dir) / name).string());
          continue;
        }
        in_list = false;
      }
    }
  }
  if (files.empty()) {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && (e.path().extension() == ".mcap" || e.path().extension() == ".db3")) files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
  }
  if (files.empty()) fail(Exit::data, dir, "a directory without metadata.yaml or .mcap/.db3 files: not a ROS 2 bag");
  for (const std::string& f : files)
    if (!fs::exists(f)) fail(Exit::data, dir, "metadata.yaml names " + fs::path(f).filename().string() + ", which is not there");
  return files;
}

class Ros2Source : public Source {
 public:
  explicit Ros2Source(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) files_ = storage_files(path);
    else files_ = {path};
    for (const std::string& f : files_) {
      if (is_mcap(f)) kinds_.push_back("mcap");
      else if (is_db3(f)) kinds_.push_back("sqlite3");
      else fail(Exit::data, f, "neither MCAP nor sqlite3: not a ROS 2 bag's storage file");
    }
    mcaps_.resize(files_.size());
  }

  std::string format() const override {
    return "ROS 2 bag (" + kinds_[0] + (files_.size() > 1 ? ", " + std::to_string(files_.size()) + " files" : "") + ")";
  }

  std::vector<Connection> connections() override {
    std::vector<Connection> out;
    const auto add = [&](const Channel& c) {
      for (const Connection& o : out)
        if (o.topic == c.topic) return;
      out.push_back({c.topic, c.type});
    };
    for (std::size_t k = 0; k < files_.size(); ++k)
      guard(files_[k], [&] {
        if (kinds_[k] == "mcap") {
          for (const auto& [id, c] : mcap(k).channels) add(c);
        } else {
          const Db3 d(files_[k]);
          for (const auto& [id, c] : d.topics) add(c);
        }
      });
    return out;
  }

  void each(const std::vector<std::string>& topics, const std::function<void(const Message&)>& visit) override {
    const auto wanted = [&](const std::string& t) { return topics.empty() || std::find(topics.begin(), topics.end(), t) != topics.end(); };
    for (std::size_t k = 0; k < files_.size(); ++k)
      guard(files_[k], [&] {
        if (kinds_[k] == "mcap") {
          Mcap& m = mcap(k);
          std::vector<const Mcap::Entry*> order;
          for (const Mcap::Entry& e : m.entries)
            if (wanted(m.channels[e.channel].topic)) order.push_back(&e);
          std::stable_sort(order.begin(), order.end(), [](const Mcap::Entry* a, const Mcap::Entry* b) { return a->ns < b->ns; });
          for (const Mcap::Entry* e : order) visit(Ros2Message(m.channels[e->channel], e->ns, m.data(*e)));
        } else {
          Db3 d(files_[k]);
          d.each([&](const Channel& c, std::int64_t ns, const std::string& data) {
            if (wanted(c.topic)) visit(Ros2Message(c, ns, data));
          });
        }
      });
  }

 private:
  template <typename F>
  void guard(const std::string& file, F&& f) {
    try {
      f();
    } catch (const Damaged& e) {
      fail(Exit::data, file, std::string("damaged ROS 2 bag: ") + e.what());
    } catch (const std::bad_alloc&) {
      fail(Exit::data, file, "damaged ROS 2 bag: a length asks for more memory than there is");
    }
  }
  // An MCAP file's index is made once (a pass that decompresses every chunk) and kept for
  // the reads that follow (topics, then messages).
  Mcap& mcap(std::size_t k) {
    if (!mcaps_[k]) mcaps_[k] = std::make_unique<Mcap>(files_[k]);
    return *mcaps_[k];
  }
  std::vector<std::string> files_, kinds_;
  std::vector<std::unique_ptr<Mcap>> mcaps_;
};

}  // namespace

std::string common_type(const std::string& type) {
  const auto at = type.find("/msg/");
  return at == std::string::npos ? type : type.substr(0, at) + "/" + type.substr(at + 5);
}

bool is_ros2(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  if (S_ISDIR(st.st_mode)) return true;  // storage_files() says what is missing
  return is_mcap(path) || is_db3(path);
}

std::unique_ptr<Source> open_ros2(const std::string& path) { return std::make_unique<Ros2Source>(path); }

}  // namespace tec::bag::detail
