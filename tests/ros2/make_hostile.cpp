// Writes the hostile MCAP files of testdata/hostile/ros2 (issue 36): small files whose chunks
// expand to far more than a reader should hold. Built and run by hand, their outputs committed:
//   g++ -O2 -std=c++17 tests/ros2/make_hostile.cpp -lzstd -o /tmp/make_hostile && /tmp/make_hostile testdata/hostile/ros2
#include <zstd.h>

#include <cstdint>
#include <fstream>
#include <iostream>
#include <string>

#include "mcap_records.hpp"

namespace {

using mcap_records::Bytes;
using mcap_records::record;

std::string zstd(const std::string& in) {
  std::string out(ZSTD_compressBound(in.size()), '\0');
  out.resize(ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 19));
  return out;
}

// magic, header, a schema and a channel, one zstd chunk of `records`, data end, footer, magic.
std::string mcap(const std::string& records) {
  const std::string magic("\x89MCAP0\r\n", 8);
  std::string f = magic;
  f += record(0x01, Bytes().str("ros2").str("tec make_hostile").s);
  f += record(0x03, Bytes().num(std::uint16_t(1)).str("std_msgs/msg/Empty").str("ros2msg").str("").s);
  f += record(0x04, Bytes().num(std::uint16_t(1)).num(std::uint16_t(1)).str("/empty").str("cdr").num(std::uint32_t(0)).s);
  const std::string packed = zstd(records);
  f += record(0x06, Bytes()
                        .num(std::uint64_t(0))
                        .num(std::uint64_t(1))
                        .num(std::uint64_t(records.size()))
                        .num(std::uint32_t(0))
                        .str("zstd")
                        .num(std::uint64_t(packed.size()))
                        .raw(packed)
                        .s);
  f += record(0x0F, Bytes().num(std::uint32_t(0)).s);
  f += record(0x02, Bytes().num(std::uint64_t(0)).num(std::uint64_t(0)).num(std::uint32_t(0)).s);
  return f + magic;
}

void write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  std::cout << path << ": " << bytes.size() << " bytes\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  // 1 GiB of zero bytes (records of opcode 0, length 0): 36 KB that expand to 1.07 GB.
  write(dir + "/mcap-zeros-1gib.mcap", mcap(std::string(std::size_t(1) << 30, '\0')));
  // Four million empty messages (a CDR header only), all alike: one index entry each.
  std::string messages;
  for (std::uint32_t i = 0; i < 4000000; ++i) {
    Bytes m;
    m.num(std::uint16_t(1)).num(std::uint32_t(0)).num(std::uint64_t(0)).num(std::uint64_t(0)).raw(std::string("\0\1\0\0", 4));
    messages += record(0x05, m.s);
  }
  write(dir + "/mcap-empty-messages.mcap", mcap(messages));
}
