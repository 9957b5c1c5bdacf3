#include "tec/io/plugin.hpp"

#include <dlfcn.h>

#include <filesystem>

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

}  // namespace tec::io
