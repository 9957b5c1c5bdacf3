#include "tec/io/temp_file.hpp"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "tec/core/limits.hpp"

#include "tec/core/error.hpp"
#include "tec/io/atomic.hpp"

namespace tec::io {
namespace {

std::string temp_dir() {
  const char* dir = std::getenv("TMPDIR");
  return dir && *dir ? dir : "/tmp";
}

}  // namespace

TempFile::TempFile(const std::string& stem, std::string source) : source_(std::move(source)) {
  path_ = temp_dir() + "/" + stem + "-XXXXXX";
  fd_ = ::mkstemp(path_.data());
  if (fd_ < 0) fail(Exit::io, source_, "cannot create a temporary file in " + path_.substr(0, path_.rfind('/')));
  slot_ = register_temporary(path_);
}

TempFile::~TempFile() {
  close();
  ::unlink(path_.c_str());
  release_temporary(slot_);
}

void TempFile::write(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n <= 0) fail(Exit::io, source_, "cannot write the temporary copy " + path_);
    bytes.remove_prefix(std::size_t(n));
  }
}

void TempFile::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::uint64_t spool_cap() {
  struct statvfs fs {};
  std::uint64_t cap = limits::kMaxStream;
  if (::statvfs(temp_dir().c_str(), &fs) == 0) cap = std::min<std::uint64_t>(cap, std::uint64_t(fs.f_bavail) * fs.f_frsize / 2);
  return cap;
}

void spool(TempFile& to, const std::string& path, const std::function<void(std::string_view)>& check_head) {
  const std::string name = display_input(path);
  int fd = 0;
  if (path != "-") {
    // Non-blocking to open: a FIFO nobody writes to would block open() for ever.
    fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) fail(Exit::no_input, name, std::string("cannot open: ") + std::strerror(errno));
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  }
  struct Closer {
    int fd;
    ~Closer() {
      if (fd > 0) ::close(fd);
    }
  } closer{fd};
  const std::uint64_t cap = spool_cap();
  constexpr std::size_t kHead = 64 << 10;
  std::string head;
  std::uint64_t copied = 0;
  std::vector<char> buf(1 << 16);
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(Exit::io, name, std::string("read error: ") + std::strerror(errno));
    if (n == 0) break;
    if (head.size() < kHead) {
      head.append(buf.data(), std::min<std::size_t>(std::size_t(n), kHead - head.size()));
      if (head.size() == kHead) check_head(head);
    }
    copied += std::uint64_t(n);
    if (copied > cap)
      fail(Exit::data, name, "streams more than the " + std::to_string(cap >> 20) + " MiB a copy in " + temp_dir() +
                                 " may take (half its free space; write it to a file first)");
    to.write(std::string_view(buf.data(), std::size_t(n)));
  }
  if (head.size() < kHead) check_head(head);
  to.close();
}

}  // namespace tec::io
