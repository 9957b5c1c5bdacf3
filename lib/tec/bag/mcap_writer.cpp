#include "tec/bag/mcap_writer.hpp"

#include "tec/bag/mcap.hpp"

#include <algorithm>
#include <array>

namespace tec::bag::detail {
namespace {

// Little-endian fields, as every MCAP record is made of.
class McapFields {
 public:
  template <typename T>
  McapFields& num(T v) {
    s.append(reinterpret_cast<const char*>(&v), sizeof(T));  // x86-64 and aarch64 hosts are little-endian
    return *this;
  }
  McapFields& str(const std::string& v) {
    num(std::uint32_t(v.size()));
    s += v;
    return *this;
  }
  McapFields& bytes32(const std::string& v) { return str(v); }
  McapFields& raw(const std::string& v) {
    s += v;
    return *this;
  }
  std::string s;
};

std::string mcap_record(std::uint8_t opcode, const std::string& content) {
  McapFields r;
  r.num(opcode).num(std::uint64_t(content.size())).raw(content);
  return r.s;
}

// Record opcodes (named apart from the reader's, which a unity build puts beside these).
namespace op {
constexpr std::uint8_t header = 0x01, footer = 0x02, schema = 0x03, channel = 0x04, message = 0x05, chunk = 0x06,
                       message_index = 0x07, chunk_index = 0x08, statistics = 0x0B, summary_offset = 0x0E, data_end = 0x0F;
}  // namespace op

const std::string kWriterMagic("\x89MCAP0\r\n", 8);

}  // namespace

McapWriter::McapWriter(const std::string& library) {
  out_ = kWriterMagic;
  out_ += mcap_record(op::header, McapFields().str("ros2").str(library).s);
}

std::uint16_t McapWriter::schema(const std::string& name, const std::string& encoding, const std::string& data) {
  const std::uint16_t id = next_schema_++;
  const std::string r = mcap_record(op::schema, McapFields().num(id).str(name).str(encoding).bytes32(data).s);
  schemas_ += r;
  out_ += r;
  return id;
}

std::uint16_t McapWriter::channel(const std::string& topic, std::uint16_t schema, const std::string& message_encoding) {
  const std::uint16_t id = next_channel_++;
  // metadata: an empty map (rosbag2 puts its QoS profiles there; readers take none as defaults)
  const std::string r = mcap_record(op::channel, McapFields().num(id).num(schema).str(topic).str(message_encoding).num(std::uint32_t(0)).s);
  channels_ += r;
  out_ += r;
  counts_[id] = 0;
  return id;
}

void McapWriter::message(std::uint16_t channel, std::uint64_t log_ns, std::uint64_t publish_ns, const std::string& data) {
  if (chunk_.empty()) chunk_start_ = chunk_end_ = log_ns;
  chunk_start_ = std::min(chunk_start_, log_ns), chunk_end_ = std::max(chunk_end_, log_ns);
  chunk_index_[channel].emplace_back(log_ns, chunk_.size());
  chunk_ += mcap_record(op::message, McapFields().num(channel).num(sequence_[channel]++).num(log_ns).num(publish_ns).raw(data).s);
  if (messages_ == 0) first_ns_ = last_ns_ = log_ns;
  first_ns_ = std::min(first_ns_, log_ns), last_ns_ = std::max(last_ns_, log_ns);
  ++messages_, ++counts_[channel];
  if (chunk_.size() >= kChunkBytes) close_chunk();
}

void McapWriter::close_chunk() {
  if (chunk_.empty()) return;
  Index x;
  x.start_ns = chunk_start_, x.end_ns = chunk_end_, x.offset = out_.size(), x.size = chunk_.size();
  McapFields c;
  c.num(chunk_start_).num(chunk_end_).num(std::uint64_t(chunk_.size())).num(crc32(chunk_)).str("").num(std::uint64_t(chunk_.size())).raw(chunk_);
  out_ += mcap_record(op::chunk, c.s);
  x.length = out_.size() - x.offset;
  const std::uint64_t indexes_at = out_.size();
  for (const auto& [ch, entries] : chunk_index_) {
    McapFields e;
    for (const auto& [t, off] : entries) e.num(t).num(off);
    x.index_offsets[ch] = out_.size();
    out_ += mcap_record(op::message_index, McapFields().num(ch).str(e.s).s);
  }
  x.index_length = out_.size() - indexes_at;
  indexes_.push_back(x);
  chunk_.clear();
  chunk_index_.clear();
}

std::string McapWriter::finish() {
  close_chunk();
  out_ += mcap_record(op::data_end, McapFields().num(crc32(out_)).s);
  const std::uint64_t summary_start = out_.size();
  // Groups of the summary, each found again by a summary offset record.
  std::vector<std::array<std::uint64_t, 3>> groups;  // opcode, start, length
  const auto group = [&](std::uint8_t op, const std::string& records) {
    if (records.empty()) return;
    groups.push_back({op, out_.size(), records.size()});
    out_ += records;
  };
  group(op::schema, schemas_);
  group(op::channel, channels_);
  McapFields counts;
  for (const auto& [ch, n] : counts_) counts.num(ch).num(n);
  group(op::statistics, mcap_record(op::statistics, McapFields()
                                           .num(messages_)
                                           .num(std::uint16_t(next_schema_ - 1))
                                           .num(std::uint32_t(next_channel_))
                                           .num(std::uint32_t(0))  // attachments
                                           .num(std::uint32_t(0))  // metadata
                                           .num(std::uint32_t(indexes_.size()))
                                           .num(first_ns_)
                                           .num(last_ns_)
                                           .str(counts.s)
                                           .s));
  std::string chunk_indexes;
  for (const Index& x : indexes_) {
    McapFields offsets;
    for (const auto& [ch, at] : x.index_offsets) offsets.num(ch).num(at);
    chunk_indexes += mcap_record(op::chunk_index, McapFields()
                                             .num(x.start_ns)
                                             .num(x.end_ns)
                                             .num(x.offset)
                                             .num(x.length)
                                             .str(offsets.s)
                                             .num(x.index_length)
                                             .str("")
                                             .num(x.size)
                                             .num(x.size)
                                             .s);
  }
  group(op::chunk_index, chunk_indexes);
  const std::uint64_t offsets_start = out_.size();
  for (const auto& g : groups) out_ += mcap_record(op::summary_offset, McapFields().num(std::uint8_t(g[0])).num(g[1]).num(g[2]).s);
  // The footer's CRC covers the summary and the footer's own fields before it.
  std::string foot = McapFields().num(op::footer).num(std::uint64_t(20)).num(summary_start).num(offsets_start).s;
  const std::uint32_t crc = crc32(out_.substr(summary_start) + foot);
  out_ += foot + McapFields().num(crc).s + kWriterMagic;
  return std::move(out_);
}

}  // namespace tec::bag::detail
