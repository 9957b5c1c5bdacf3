#include "tec/io/temp_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "tec/core/error.hpp"

namespace tec::io {

TempFile::TempFile(const std::string& stem, std::string source) : source_(std::move(source)) {
  const char* dir = std::getenv("TMPDIR");
  path_ = std::string(dir && *dir ? dir : "/tmp") + "/" + stem + "-XXXXXX";
  fd_ = ::mkstemp(path_.data());
  if (fd_ < 0) fail(Exit::io, source_, "cannot create a temporary file in " + path_.substr(0, path_.rfind('/')));
}

TempFile::~TempFile() {
  close();
  ::unlink(path_.c_str());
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

void spool_stdin(TempFile& to) {
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, stdin)) > 0) to.write(std::string_view(buf, n));
  to.close();
}

}  // namespace tec::io
