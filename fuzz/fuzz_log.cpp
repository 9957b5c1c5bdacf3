// libFuzzer entry: replay logs (CSV, or HDF5 by their first bytes) are a robot's recordings:
// any bytes must give a log of the Panda's 7 joints or raise tec::Error. read_log takes a path.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "tec/core/error.hpp"
#include "tec/robot/replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The bytes as a file, in memory, one per process.
  static const std::string path = "/dev/shm/tec-fuzz-log-" + std::to_string(::getpid()) + ".csv";
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  try {
    (void)tec::robot::read_log(path, 7);
  } catch (const tec::Error&) {
  }
  ::unlink(path.c_str());  // a leak report ends the process before any destructor
  return 0;
}
