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

std::shared_ptr<JointState> decode_joint_state(const std::string& bytes);
std::shared_ptr<WrenchStamped> decode_wrench(const std::string& bytes);
std::shared_ptr<PointCloud2> decode_cloud(const std::string& bytes);

}  // namespace tec::bag::detail
