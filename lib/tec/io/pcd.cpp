#include "tec/io/pcd.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <new>
#include <string_view>
#include <vector>

#include "tec/core/error.hpp"
#include "tec/core/limits.hpp"
#include "tec/core/paths.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/contain.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/plugin.hpp"
#include "tec/io/temp_file.hpp"

namespace tec::io {
namespace {

using ReadFn = int (*)(const std::string*, const std::string*, Cloud*, std::string*);
using WriteFn = int (*)(const std::string*, const Cloud*, int, int, std::string*);

struct Module {
  ReadFn read = nullptr;
  WriteFn write = nullptr;
};

const Module& module(const std::string& file) {
  static std::string why;
  static const Module loaded = [] {
    Module m;
#ifdef TEC_WITH_PCL
    const std::vector<void*> f = load_plugin("tec-pcd.so", {"tec_pcd_read_v1", "tec_pcd_write_v1"}, why);
    if (f.size() == 2) {
      m.read = reinterpret_cast<ReadFn>(f[0]);
      m.write = reinterpret_cast<WriteFn>(f[1]);
    }
#endif
    return m;
  }();
  if (!loaded.read) {
#ifdef TEC_WITH_PCL
    fail_without_plugin(file, "PCD needs tec's PCL module tec-pcd.so", "");
#else
    fail(Exit::usage, file, "this tec was built without PCD support (TEC_WITH_PCL=OFF); use PLY or HDF5");
#endif
  }
  return loaded;
}

// PCL 1.13 dereferences null on a header it cannot parse ("hello" segfaults loadPCDFile) and
// sizes its buffers by the header: the header is checked here first, against the file's size.
void check_pcd_header(const std::string& bytes, const std::string& name) {
  std::size_t pos = 0, fields = 0, point_bytes = 0, values = 0;
  std::int64_t width = -1, height = -1, points = -1;
  std::vector<std::int64_t> sizes, counts;
  std::string types, data;
  const auto bad = [&](const std::string& what) { fail(Exit::data, name, "not a PCD file: " + what); };
  while (pos < bytes.size() && data.empty()) {
    const std::size_t nl = bytes.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? bytes.size() : nl;
    if (end - pos > limits::kMaxLine) bad("a header line longer than 1 MiB");
    const std::string_view line = trim(std::string_view(bytes).substr(pos, end - pos));
    pos = end + 1;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string_view> t = split_tokens(line);
    const std::string key(t[0]);
    const auto integer = [&](std::string_view v) {
      const auto n = parse_int(v);
      if (!n || *n < 0) bad(key + " '" + std::string(v) + "' is not a count");
      return std::int64_t(*n);
    };
    if (key == "VERSION") continue;
    if (key == "FIELDS") fields = t.size() - 1;
    else if (key == "SIZE") for (std::size_t i = 1; i < t.size(); ++i) sizes.push_back(integer(t[i]));
    else if (key == "TYPE") for (std::size_t i = 1; i < t.size(); ++i) types += t[i].size() == 1 ? t[i][0] : '?';
    else if (key == "COUNT") for (std::size_t i = 1; i < t.size(); ++i) counts.push_back(integer(t[i]));
    else if (key == "WIDTH" && t.size() == 2) width = integer(t[1]);
    else if (key == "HEIGHT" && t.size() == 2) height = integer(t[1]);
    else if (key == "POINTS" && t.size() == 2) points = integer(t[1]);
    else if (key == "VIEWPOINT") continue;
    else if (key == "DATA" && t.size() == 2) data = std::string(t[1]);
    else bad("unexpected header line '" + std::string(line.substr(0, 40)) + "'");
  }
  if (data.empty()) bad("no DATA line");
  if (data != "ascii" && data != "binary" && data != "binary_compressed") bad("DATA " + data + " (ascii, binary or binary_compressed)");
  if (fields == 0 || sizes.size() != fields || types.size() != fields || (!counts.empty() && counts.size() != fields))
    bad("FIELDS, SIZE, TYPE and COUNT do not list the same number of fields");
  for (std::size_t i = 0; i < fields; ++i) {
    const std::int64_t s = sizes[i], c = counts.empty() ? 1 : counts[i];
    if (s != 1 && s != 2 && s != 4 && s != 8) bad("SIZE " + std::to_string(s) + " (1, 2, 4 or 8)");
    if (types[i] != 'F' && types[i] != 'I' && types[i] != 'U') bad("TYPE must be F, I or U");
    if (c < 1 || c > 4096) bad("COUNT " + std::to_string(c));
    point_bytes += std::size_t(s * c);
    values += std::size_t(c);
  }
  if (width < 0 || height < 0) bad("no WIDTH or HEIGHT");
  if (points < 0) points = width * height;
  if (width > (std::int64_t(1) << 40) || height > (std::int64_t(1) << 40) || points != width * height)
    bad("POINTS is not WIDTH × HEIGHT");
  const double body = double(bytes.size() - std::min(pos, bytes.size()));
  // Binary data is exactly POINTS records; compressed data at least its two sizes; text at
  // least two characters per value.
  const double need = data == "binary" ? double(points) * double(point_bytes)
                      : data == "ascii" ? double(points) * 2.0 * double(values) - 1.0
                                        : 8.0;
  if (body < need)
    bad("the header declares " + std::to_string(points) + " points but the file holds " + std::to_string(std::uint64_t(body)) +
        " bytes of data");
}

}  // namespace

Cloud read_pcd(const std::string& path, const std::string& bytes, bool require_finite) {
  const std::string name = display_input(path);
  if (bytes.empty()) fail(Exit::data, name, "empty file");
  const Module& m = module(name);
  check_pcd_header(bytes, name);
  // PCL reads by name: a stream (stdin, a FIFO) was read once already, so it goes through a copy.
  std::unique_ptr<TempFile> tmp;
  if (!is_regular_file(path)) {
    tmp = std::make_unique<TempFile>("tec-pcd", name);
    tmp->write(bytes);
    tmp->close();
  }
  const std::string file = tmp ? tmp->path() : path;
  Cloud c;
  std::string message;
  // PCL 1.13's reader is not safe on hostile bodies (use-after-free, SEGV, unbounded
  // allocations behind a header that passes the check above: fuzz/RESULTS.md): it reads once
  // in a child first.
  contain(name, "damaged PCD file: PCL", "reading it", [&] {
    Cloud probe;
    std::string why;
    raise_plugin_out_of_memory(m.read(&file, &name, &probe, &why), why);
  });
  raise_plugin_error(m.read(&file, &name, &c, &message), message);
  validate(c, name, require_finite);
  return c;
}

void write_pcd(const std::string& path, const Cloud& c, bool ascii, bool double_fields) {
  const Module& m = module(path);
  std::string message;
  raise_plugin_error(m.write(&path, &c, ascii ? 1 : 0, double_fields ? 1 : 0, &message), message);
}

}  // namespace tec::io
