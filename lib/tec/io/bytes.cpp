#include "tec/io/bytes.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sys/stat.h>

#include "tec/core/error.hpp"

namespace tec::io {

std::string read_all(const std::string& path) {
  const std::string name = display_input(path);
  std::FILE* f = nullptr;
  if (path == "-") {
    f = stdin;
  } else {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) fail(Exit::no_input, name, std::string("cannot open: ") + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) fail(Exit::no_input, name, "is a directory, not a file");
    f = std::fopen(path.c_str(), "rb");
    if (!f) fail(Exit::no_input, name, std::string("cannot open: ") + std::strerror(errno));
  }
  std::string out;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  const bool bad = std::ferror(f);
  const int err = errno;
  if (f != stdin) std::fclose(f);
  if (bad) fail(Exit::io, name, std::string("read error: ") + std::strerror(err));
  return out;
}

std::string read_head(const std::string& path, std::size_t n) {
  const std::string name = display_input(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(Exit::no_input, name, std::string("cannot open: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fail(Exit::no_input, name, "is a directory, not a file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(Exit::no_input, name, std::string("cannot open: ") + std::strerror(errno));
  std::string out(n, '\0');
  out.resize(std::fread(out.data(), 1, n, f));
  std::fclose(f);
  return out;
}

}  // namespace tec::io
