// libFuzzer entry: ROS 2 bag storage files (MCAP, or sqlite3 by their first bytes) are read by
// tec's own parser (lib/tec/bag/ros2.cpp), with no child process around it: any bytes must
// list, and decode every message as each of the three types, or raise tec::Error.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "tec/bag/source.hpp"
#include "tec/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The bytes as a file, in memory, one per process.
  static const std::string path = "/dev/shm/tec-fuzz-ros2-" + std::to_string(::getpid()) + ".mcap";
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  try {
    const auto bag = tec::bag::detail::open_ros2(path);
    (void)bag->connections();
    bag->each({}, [](const tec::bag::detail::Message& m) {
      (void)m.receive_ns();
      (void)m.joint_state();
      (void)m.wrench();
      (void)m.cloud();
    });
  } catch (const tec::Error&) {
  }
  ::unlink(path.c_str());  // a leak report ends the process before any destructor
  return 0;
}
