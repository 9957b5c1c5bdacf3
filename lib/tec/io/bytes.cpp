#include "tec/io/bytes.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "tec/core/error.hpp"
#include "tec/core/limits.hpp"

namespace tec::io {
namespace {

std::string size_text(std::uint64_t bytes) {
  char buf[64];
  if (bytes >= (std::uint64_t(1) << 30)) std::snprintf(buf, sizeof buf, "%.1f GiB", double(bytes) / double(1 << 30));
  else if (bytes >= (std::uint64_t(1) << 20)) std::snprintf(buf, sizeof buf, "%.0f MiB", double(bytes) / double(1 << 20));
  else if (bytes >= 1024 && bytes % 1024 == 0) std::snprintf(buf, sizeof buf, "%llu KiB", static_cast<unsigned long long>(bytes >> 10));
  else std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(bytes));
  return buf;
}

std::uint64_t available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  return 0;
}

}  // namespace

bool is_regular_file(const std::string& path) {
  struct stat st {};
  return path != "-" && ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::uint64_t stream_cap() {
  const std::uint64_t mem = available_memory();
  return mem > 0 ? std::min<std::uint64_t>(limits::kMaxStream, mem / 2) : limits::kMaxStream;
}

std::string read_all(const std::string& path, const ReadLimits& lim) {
  const std::string name = display_input(path);
  std::FILE* f = nullptr;
  bool regular = false;
  std::uint64_t size = 0;
  if (path == "-") {
    f = stdin;
    struct stat st {};
    regular = ::fstat(STDIN_FILENO, &st) == 0 && S_ISREG(st.st_mode);
    if (regular) size = std::uint64_t(st.st_size);
  } else {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) fail(Exit::no_input, name, std::string("cannot open: ") + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) fail(Exit::no_input, name, "is a directory, not a file");
    regular = S_ISREG(st.st_mode);
    size = std::uint64_t(st.st_size);
    f = std::fopen(path.c_str(), "rb");
    if (!f) fail(Exit::no_input, name, std::string("cannot open: ") + std::strerror(errno));
  }
  struct Closer {
    std::FILE* f;
    ~Closer() {
      if (f != stdin) std::fclose(f);
    }
  } closer{f};
  const std::uint64_t cap = lim.max_bytes ? lim.max_bytes : regular ? UINT64_MAX : stream_cap();
  if (regular && size > cap)
    fail(Exit::data, name, "is " + size_text(size) + ", more than the " + size_text(cap) + " " + lim.what + " may be");
  std::string out;
  if (regular) out.reserve(std::size_t(size));
  std::size_t line = 0;  // length of the line being read
  std::size_t max_line = lim.max_line;
  bool head_checked = !lim.check_head;
  constexpr std::size_t kHead = 64 << 10;
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
    if (out.size() + n > cap)
      fail(Exit::data, name, std::string(regular ? "is" : "streams") + " more than the " + size_text(cap) + " " + lim.what +
                                 " may be" + (regular ? "" : " (write it to a file first)"));
    if (max_line) {
      for (std::size_t i = 0; i < n; ++i) {
        if (buf[i] == '\n') line = 0;
        else if (++line > max_line)
          fail(Exit::data, name, "has a line longer than " + size_text(max_line) + " (not a text file?)");
      }
    }
    out.append(buf, n);
    if (!head_checked && out.size() >= kHead) {
      head_checked = true;
      max_line = lim.check_head(out);
    }
  }
  const bool bad = std::ferror(f);
  const int err = errno;
  if (bad) fail(Exit::io, name, std::string("read error: ") + std::strerror(err));
  if (!head_checked) lim.check_head(out);
  return out;
}

std::string read_text(const std::string& path, const char* what) {
  ReadLimits lim;
  lim.max_bytes = limits::kMaxSmallText;
  lim.max_line = limits::kMaxLine;
  lim.what = what;
  return read_all(path, lim);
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
