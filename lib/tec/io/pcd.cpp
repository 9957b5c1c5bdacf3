#include "tec/io/pcd.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "tec/core/error.hpp"
#include "tec/core/paths.hpp"
#include "tec/io/cloud_io.hpp"

namespace tec::io {
namespace {

using ReadFn = int (*)(const std::string*, const std::string*, Cloud*, std::string*);
using WriteFn = int (*)(const std::string*, const Cloud*, int, int, std::string*);

struct Module {
  ReadFn read = nullptr;
  WriteFn write = nullptr;
};

const Module& module(const std::string& file) {
  static const Module loaded = [] {
    Module m;
#ifdef TEC_WITH_PCL
    std::string why;
    for (const std::string& dir : pcd_module_dirs()) {
      const std::string path = (std::filesystem::path(dir) / "tec-pcd.so").string();
      std::error_code ec;
      if (!std::filesystem::exists(path, ec)) continue;
      void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!h) {
        const char* e = ::dlerror();
        why = e ? e : path;
        continue;
      }
      m.read = reinterpret_cast<ReadFn>(::dlsym(h, "tec_pcd_read_v1"));
      m.write = reinterpret_cast<WriteFn>(::dlsym(h, "tec_pcd_write_v1"));
      if (m.read && m.write) return m;
      why = path + " is not tec's PCD module";
      m = Module{};
    }
#endif
    return m;
  }();
  if (!loaded.read) {
#ifdef TEC_WITH_PCL
    std::string dirs;
    for (const std::string& d : pcd_module_dirs()) dirs += (dirs.empty() ? "" : ", ") + d;
    fail(Exit::internal, file, "PCD needs tec's PCL module tec-pcd.so, not found or not loadable in " + dirs +
                                   " (set TEC_PLUGIN_DIR to its folder)");
#else
    fail(Exit::usage, file, "this tec was built without PCD support (TEC_WITH_PCL=OFF); use PLY or HDF5");
#endif
  }
  return loaded;
}

void raise(int code, const std::string& message) {
  if (code != 0) fail(Exit(code), "", message);
}

// PCL reads only named files: stdin goes through a private temporary.
class TempCopy {
 public:
  explicit TempCopy(const std::string& bytes) {
    path_ = temp_folder() + "/tec-pcd-XXXXXX";
    const int fd = ::mkstemp(path_.data());
    if (fd < 0) fail(Exit::io, "<stdin>", "cannot create a temporary file for PCD input");
    const bool ok = ::write(fd, bytes.data(), bytes.size()) == ssize_t(bytes.size());
    ::close(fd);
    if (!ok) fail(Exit::io, "<stdin>", "cannot write a temporary file for PCD input");
  }
  ~TempCopy() { ::unlink(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

std::vector<std::string> pcd_module_dirs() { return search_dirs("TEC_PLUGIN_DIR", TEC_BIN_TO_PLUGINS, TEC_BUILD_PLUGINS); }

Cloud read_pcd(const std::string& path, const std::string& bytes, bool require_finite) {
  const std::string name = display_input(path);
  if (bytes.empty()) fail(Exit::data, name, "empty file");
  const Module& m = module(name);
  std::unique_ptr<TempCopy> tmp;
  if (path == "-") tmp = std::make_unique<TempCopy>(bytes);
  const std::string file = tmp ? tmp->path() : path;
  Cloud c;
  std::string message;
  raise(m.read(&file, &name, &c, &message), message);
  validate(c, name, require_finite);
  return c;
}

void write_pcd(const std::string& path, const Cloud& c, bool ascii, bool double_fields) {
  const Module& m = module(path);
  std::string message;
  raise(m.write(&path, &c, ascii ? 1 : 0, double_fields ? 1 : 0, &message), message);
}

}  // namespace tec::io
