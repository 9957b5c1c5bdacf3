#include "tec/core/paths.hpp"

#include <cstdlib>
#include <filesystem>

namespace tec {

std::string executable_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::vector<std::string> search_dirs(const char* env_var, const char* from_executable, const char* fallback) {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv(env_var); env && *env) dirs.emplace_back(env);
  const std::string exe = executable_dir();
  if (!exe.empty()) dirs.push_back((std::filesystem::path(exe) / from_executable).lexically_normal().string());
  dirs.emplace_back(fallback);
  return dirs;
}

std::vector<std::string> data_dirs() { return search_dirs("TEC_SHARE", TEC_BIN_TO_DATA, TEC_SOURCE_DATA); }

std::string data_file(const std::string& relative) {
  const std::vector<std::string> dirs = data_dirs();
  for (const std::string& d : dirs) {
    std::error_code ec;
    if (std::filesystem::exists(std::filesystem::path(d) / relative, ec)) return (std::filesystem::path(d) / relative).string();
  }
  const std::string& installed = dirs.size() > 1 ? dirs[dirs.size() - 2] : dirs.front();
  return (std::filesystem::path(installed) / relative).string();
}

}  // namespace tec
