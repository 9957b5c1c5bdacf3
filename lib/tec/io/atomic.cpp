#include "tec/io/atomic.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

#include "tec/core/error.hpp"

namespace tec::io {
namespace {

// Pending temporaries, readable from a signal handler: fixed storage, no allocation.
constexpr int kSlots = 32;
constexpr std::size_t kPathMax = 4096;
char g_paths[kSlots][kPathMax];
volatile std::sig_atomic_t g_used[kSlots];

int claim_slot(const std::string& p) {
  if (p.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i)
    if (!g_used[i]) {
      std::memcpy(g_paths[i], p.c_str(), p.size() + 1);
      std::atomic_signal_fence(std::memory_order_seq_cst);
      g_used[i] = 1;
      return i;
    }
  return -1;
}

void release_slot(int i) {
  if (i >= 0) g_used[i] = 0;
}

extern "C" void on_fatal_signal(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i]) ::unlink(g_paths[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// "<path>.tmp.<pid>" beside the output; when that name would pass the folder's name limit
// (a 250-character output name), a short ".tec-<pid>-<n>.tmp" in the same folder instead.
std::string temp_name_for(const std::string& path, const std::string& dir) {
  static std::atomic<unsigned> count{0};
  const std::string suffix = ".tmp." + std::to_string(::getpid());
  const auto slash = path.find_last_of('/');
  const std::size_t base = path.size() - (slash == std::string::npos ? 0 : slash + 1);
  long name_max = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  if (name_max <= 0) name_max = 255;
  if (base + suffix.size() <= std::size_t(name_max)) return path + suffix;
  const std::string prefix = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  return prefix + ".tec-" + std::to_string(::getpid()) + "-" + std::to_string(count++) + ".tmp";
}

}  // namespace

void install_signal_cleanup() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) {
    struct sigaction old {};
    if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = on_fatal_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, nullptr);
  }
}

int register_temporary(const std::string& path) {
  install_signal_cleanup();
  return claim_slot(path);
}

void release_temporary(int slot) { release_slot(slot); }

AtomicOutput::AtomicOutput(std::string path) : path_(std::move(path)) {
  if (path_.empty()) fail(Exit::usage, "", "empty output file name");
  if (is_stdout()) return;
  install_signal_cleanup();
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) fail(Exit::cant_create, path_, "cannot create output: is a directory");
    if (!S_ISREG(st.st_mode)) {
      // A device or FIFO (/dev/null, a named pipe) is written in place: renaming over it
      // would replace the device node itself.
      direct_ = true;
      temp_ = path_;
      file_ = std::fopen(path_.c_str(), "wb");
      if (!file_) fail(Exit::cant_create, path_, std::string("cannot create output: ") + std::strerror(errno));
      return;
    }
  }
  const std::string dir = folder_of(path_);
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    fail(Exit::cant_create, path_, "cannot create output: folder '" + dir + "' does not exist");
  temp_ = temp_name_for(path_, dir);
  slot_ = claim_slot(temp_);
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int err = errno;
    release_slot(slot_);
    fail(Exit::cant_create, path_, std::string("cannot create output: ") + std::strerror(err));
  }
  file_ = ::fdopen(fd, "wb");
}

AtomicOutput::~AtomicOutput() {
  if (!done_) discard();
}

void AtomicOutput::write(std::string_view bytes) {
  if (is_stdout()) {
    buffer_.append(bytes);
    return;
  }
  if (!file_) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    fail(Exit::io, path_, std::string("write error: ") + std::strerror(errno));
}

void AtomicOutput::write_file_contents(const std::string& source) {
  std::FILE* in = std::fopen(source.c_str(), "rb");
  if (!in) fail(Exit::no_input, source, std::string("cannot open: ") + std::strerror(errno));
  std::string buf(1 << 20, '\0');
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), in)) > 0) write(std::string_view(buf.data(), n));
  const bool bad = std::ferror(in);
  std::fclose(in);
  if (bad) fail(Exit::io, source, "read error");
  if (file_ && std::fflush(file_) != 0) fail(Exit::io, path_, std::string("write error: ") + std::strerror(errno));
}

void AtomicOutput::commit() {
  if (done_) return;
  if (is_stdout()) {
    if (std::fwrite(buffer_.data(), 1, buffer_.size(), stdout) != buffer_.size() || std::fflush(stdout) != 0)
      fail(Exit::io, "<stdout>", std::string("write error: ") + std::strerror(errno));
    buffer_.clear();
    done_ = true;
    return;
  }
  if (file_) {
    std::FILE* f = file_;
    file_ = nullptr;
    if (std::fclose(f) != 0) {
      const int err = errno;
      discard();
      fail(Exit::io, path_, std::string("write error: ") + std::strerror(err));
    }
  }
  if (direct_) {
    done_ = true;
    return;
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    discard();
    fail(Exit::cant_create, path_, std::string("cannot create output: ") + std::strerror(err));
  }
  release_slot(slot_);
  slot_ = -1;
  done_ = true;
}

void AtomicOutput::discard() {
  done_ = true;
  buffer_.clear();
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
  if (!temp_.empty() && !direct_) ::unlink(temp_.c_str());
  release_slot(slot_);
  slot_ = -1;
}

void write_file_atomic(const std::string& path, std::string_view bytes) {
  AtomicOutput out(path);
  out.write(bytes);
  out.commit();
}

}  // namespace tec::io
