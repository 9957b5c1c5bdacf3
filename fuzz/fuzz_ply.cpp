// libFuzzer entry: any bytes given to the PLY reader and the cloud mapping must either parse
// or raise tec::Error — never crash, hang or allocate without bound.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tec/core/error.hpp"
#include "tec/io/cloud.hpp"
#include "tec/io/ply.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const tec::ply::File doc = tec::ply::parse(bytes, "fuzz.ply");
    try {
      const tec::Cloud c = tec::cloud_from_ply(doc, "fuzz.ply");
      (void)tec::ply::serialize(tec::cloud_to_ply(c));
    } catch (const tec::Error&) {
    }
    (void)tec::ply::serialize(doc);  // whatever parses must serialize
  } catch (const tec::Error&) {
  }
  return 0;
}
