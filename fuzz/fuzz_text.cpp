// libFuzzer entry: XYZ/CSV (tec's parser) and OBJ/OFF/STL (assimp's module, from memory) clouds are
// users' files: any bytes must parse or raise tec::Error. The first byte picks the format.
#include <cstddef>
#include <cstdlib>
#include <cstdint>
#include <string>

#include "tec/core/error.hpp"
#include "tec/io/cloud_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ::setenv("TEC_PLUGIN_DIR", TEC_FUZZ_PLUGIN_DIR, 0);  // the mesh module (assimp) of this build
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tec::io::Format;
  if (size == 0) return 0;
  static const Format kFormats[] = {Format::xyz, Format::csv, Format::obj, Format::off, Format::stl};
  const Format f = kFormats[data[0] % 5];
  const bool require_finite = (data[0] / 5) % 2 == 0;
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    if (f == Format::xyz || f == Format::csv) {
      const tec::Cloud c = tec::io::parse_text_cloud(bytes, "fuzz.xyz", f, require_finite);
      (void)tec::io::format_text_cloud(c, f);  // whatever parses must write
    } else {
      (void)tec::io::parse_cloud(bytes, "fuzz", f, require_finite);  // no extension: from memory
    }
  } catch (const tec::Error&) {
  }
  return 0;
}
