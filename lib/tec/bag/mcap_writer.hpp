#pragma once
// MCAP out (mcap.dev/spec), as a ROS 2 reader expects it: the "ros2" profile, schemas in the
// ros2msg encoding, CDR messages in uncompressed chunks, each chunk followed by its message
// indexes, and a summary (schemas, channels, statistics, chunk indexes, summary offsets) so
// that indexed readers (the mcap libraries, rosbag2's MCAP storage) find every message. CRCs
// are computed (chunks, data section, summary). The bytes go to a string: the caller commits
// them (tec/io/atomic).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace tec::bag::detail {

class McapWriter {
 public:
  explicit McapWriter(const std::string& library);
  std::uint16_t schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t channel(const std::string& topic, std::uint16_t schema, const std::string& message_encoding);
  void message(std::uint16_t channel, std::uint64_t log_ns, std::uint64_t publish_ns, const std::string& data);
  // The finished file (the last chunk, the data end, the summary, the footer).
  std::string finish();

  static constexpr std::size_t kChunkBytes = 1 << 20;  // a chunk is closed past this many record bytes

 private:
  struct Index {
    std::uint64_t start_ns = 0, end_ns = 0, offset = 0, length = 0, index_length = 0, size = 0;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void close_chunk();
  std::string out_;  // the file so far
  std::string schemas_, channels_;  // their records, repeated in the summary
  std::uint16_t next_schema_ = 1, next_channel_ = 0;
  std::string chunk_;  // records of the open chunk
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  // per channel: (time, offset)
  std::vector<Index> indexes_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::uint64_t messages_ = 0, first_ns_ = 0, last_ns_ = 0;
};

}  // namespace tec::bag::detail
