// libFuzzer entry: PCD files go through PCL (the dlopen'd tec-pcd.so module, this build's);
// any bytes must parse or raise tec::Error. "-" makes the reader copy them to $TMPDIR.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "tec/core/error.hpp"
#include "tec/io/cloud_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ::setenv("TEC_PLUGIN_DIR", TEC_FUZZ_PLUGIN_DIR, 0);
  ::setenv("TMPDIR", "/dev/shm", 1);  // the per-input copy: memory, not disk
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    (void)tec::io::parse_cloud(bytes, "-", tec::io::Format::pcd, size % 2 == 0);
  } catch (const tec::Error&) {
  }
  return 0;
}
