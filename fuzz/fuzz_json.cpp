// libFuzzer entry: JSON summaries (tec-collect, tec-eval) and the depth checks guarding JSON and
// XML readers take files from anywhere: any text must be read or raise tec::Error.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tec/core/error.hpp"
#include "tec/core/limits.hpp"
#include "tec/eval/collect.hpp"

namespace {

// What tec-collect does with records: keys as columns, the first two as x and y.
void use(const std::vector<tec::eval::Record>& records) {
  std::vector<std::string> keys = {"file", "dir"};
  for (const auto& r : records)
    for (const auto& [k, v] : r.flat)
      if (keys.size() < 8) keys.push_back(k);
  for (const auto& r : records)
    for (const std::string& k : keys) (void)tec::eval::text_of(r, k);
  (void)tec::eval::results_index(records).dump();
  (void)tec::eval::table(records, keys);
  (void)tec::eval::xy_series(records, keys[keys.size() > 2 ? 2 : 0], {keys.back(), keys[1] + "=label"}, {keys[0]}, true);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)tec::limits::json_depth(text);
  (void)tec::limits::xml_depth(text);
  try {
    tec::limits::check_xml_depth(text, "fuzz.xml");
  } catch (const tec::Error&) {
  }
  try {
    // An object is one summary; an array of objects, several (as from a folder).
    const nlohmann::json j = tec::limits::parse_json(text, "fuzz.json");
    std::vector<tec::eval::Record> records;
    for (const nlohmann::json& s : j.is_array() ? j : nlohmann::json::array({j}))
      if (s.is_object()) records.push_back({"runs/a/fuzz.json", s, tec::eval::flatten(s)});
    use(records);
  } catch (const tec::Error&) {
  }
  // The reader itself takes paths: the bytes as a file, in memory, one per process.
  static const std::string path = "/dev/shm/tec-fuzz-json-" + std::to_string(::getpid()) + ".json";
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(text.data(), std::streamsize(text.size()));
  try {
    use(tec::eval::read_summaries({path}));
  } catch (const tec::Error&) {
  }
  ::unlink(path.c_str());  // a leak report ends the process before any destructor
  return 0;
}
