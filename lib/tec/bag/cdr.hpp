#pragma once
// ROS 2 messages as CDR (XCDR1, the encoding rmw_fastrtps and rmw_cyclonedds write), decoded
// into the ROS 1 message types tec reads, every length checked against the bytes that hold it.
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "tec/bag/source.hpp"

namespace tec::bag::detail {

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

// Plain little-endian CDR out, as rmw writes it: the encapsulation header, then each field
// aligned to its size from the end of that header.
class CdrWriter {
 public:
  CdrWriter() : bytes_("\x00\x01\x00\x00", 4) {}
  template <typename T>
  void put(T v) {
    while ((bytes_.size() - 4) % sizeof(T)) bytes_.push_back('\0');
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void string(const std::string& s) {
    put(std::uint32_t(s.size() + 1));
    bytes_.append(s);
    bytes_.push_back('\0');
  }
  void count(std::size_t n) { put(std::uint32_t(n)); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

std::shared_ptr<JointState> decode_joint_state(const std::string& bytes);
std::shared_ptr<WrenchStamped> decode_wrench(const std::string& bytes);
std::shared_ptr<PointCloud2> decode_cloud(const std::string& bytes);
std::shared_ptr<JointTrajectory> decode_trajectory(const std::string& bytes);
std::shared_ptr<Path> decode_path(const std::string& bytes);

}  // namespace tec::bag::detail
