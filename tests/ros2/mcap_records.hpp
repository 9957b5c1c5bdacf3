#pragma once
// MCAP records written by hand (opcode u8, length u64, content; fields little-endian), for the
// hostile files of tests/ros2/make_hostile.cpp and the CLI tests that build damaged ones.
#include <cstdint>
#include <string>

namespace mcap_records {

struct Bytes {
  std::string s;
  template <typename T>
  Bytes& num(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i) s += char((std::uint64_t(v) >> (8 * i)) & 0xFF);
    return *this;
  }
  Bytes& str(const std::string& t) {
    num(std::uint32_t(t.size()));
    s += t;
    return *this;
  }
  Bytes& raw(const std::string& t) {
    s += t;
    return *this;
  }
};

inline std::string record(std::uint8_t op, const std::string& content) {
  Bytes b;
  b.s += char(op);
  b.num(std::uint64_t(content.size())).raw(content);
  return b.s;
}

}  // namespace mcap_records
