#include "tec/io/plugin.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <new>

#include "tec/core/paths.hpp"

namespace tec::io {

std::vector<std::string> plugin_dirs() { return search_dirs("TEC_PLUGIN_DIR", TEC_BIN_TO_PLUGINS, TEC_BUILD_PLUGINS); }

std::vector<void*> load_plugin(const std::string& file, const std::vector<const char*>& symbols, std::string& why) {
  for (const std::string& dir : plugin_dirs()) {
    const std::string path = (std::filesystem::path(dir) / file).string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) continue;
    void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      const char* e = ::dlerror();
      why = e ? e : path;
      continue;
    }
    std::vector<void*> found;
    for (const char* s : symbols)
      if (void* p = ::dlsym(h, s)) found.push_back(p);
    if (found.size() == symbols.size()) return found;
    why = path + " is not tec's module " + file;
  }
  return {};
}

void fail_without_plugin(const std::string& file, const std::string& needs, const std::string& why) {
  std::string dirs;
  for (const std::string& d : plugin_dirs()) dirs += (dirs.empty() ? "" : ", ") + d;
  fail(Exit::internal, file, needs + ", not found or not loadable in " + dirs + (why.empty() ? "" : " (" + why + ")") +
                                 " (set TEC_PLUGIN_DIR to its folder)");
}

void raise_plugin_error(int code, const std::string& message) {
  if (code != 0) fail(Exit(code), "", message);
}

void raise_plugin_out_of_memory(int code, const std::string& message) {
  if (code != 0 && message.find("bad_alloc") != std::string::npos) throw std::bad_alloc();
}

}  // namespace tec::io
