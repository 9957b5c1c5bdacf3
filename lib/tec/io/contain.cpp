#include "tec/io/contain.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include "tec/core/error.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define TEC_CONTAIN_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TEC_CONTAIN_ASAN 1
#endif
#endif

namespace tec::io {
namespace {

constexpr int kOutOfMemory = 3;

void prepare_child(const ContainLimits& limits) {
  // Nothing of the parent's may run here: its signal handlers remove the tool's temporary
  // output, its atexit handlers flush its files (the child ends with _exit).
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGALRM, SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) signal(sig, SIG_DFL);
  const int null = ::open("/dev/null", O_RDWR);
  if (null >= 0) {
    dup2(null, 0);
    dup2(null, 1);
    dup2(null, 2);
  }
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);
#ifndef TEC_CONTAIN_ASAN
  // What the process has mapped already, plus the allowance (ASan reserves terabytes of
  // shadow, so no limit there).
  unsigned long long pages = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%llu", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  if (pages > 0) {
    const rlim_t cap = static_cast<rlim_t>(pages * static_cast<unsigned long long>(sysconf(_SC_PAGESIZE)) + limits.memory);
    const rlimit as{cap, cap};
    setrlimit(RLIMIT_AS, &as);
  }
#endif
  alarm(limits.seconds);
}

}  // namespace

bool containment_enabled() {
  const char* v = std::getenv("TEC_CONTAIN");
  return !(v && std::strcmp(v, "0") == 0);
}

ChildResult run_in_child(const std::function<int()>& body, const ContainLimits& limits) {
  if (!containment_enabled()) return {};
  std::fflush(nullptr);  // buffered output would be written twice, once by the child
  const pid_t pid = fork();
  if (pid < 0) return {};
  if (pid == 0) {
    prepare_child(limits);
    int code = 0;
    try {
      code = body();
    } catch (...) {
      code = 0;  // an exception is the parent's to meet when it reads for real
    }
    _exit(code);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return {};
  }
  if (WIFEXITED(status)) return {WEXITSTATUS(status) == 0 ? ChildEnd::ok : ChildEnd::failed, WEXITSTATUS(status)};
  const int sig = WTERMSIG(status);
  if (sig == SIGALRM) return {ChildEnd::timed_out, sig};
  if (sig == SIGINT || sig == SIGTERM || sig == SIGHUP || sig == SIGKILL) return {ChildEnd::interrupted, sig};
  return {ChildEnd::crashed, sig};
}

void refuse_unless_normal(const ChildResult& r, const std::string& name, const std::string& who, const std::string& doing,
                          const ContainLimits& limits) {
  switch (r.end) {
    case ChildEnd::ok:
    case ChildEnd::skipped:
      return;
    case ChildEnd::timed_out:
      fail(Exit::data, name, who + " did not finish " + doing + " in " + std::to_string(limits.seconds) + " s");
    case ChildEnd::interrupted:
      fail(Exit::internal, name, "interrupted while checking the file (signal " + std::to_string(r.code) + ")");
    case ChildEnd::crashed:
      fail(Exit::data, name, who + " crashed " + doing + " (" + strsignal(r.code) + ")");
    case ChildEnd::failed:
      if (r.code == kOutOfMemory)
        fail(Exit::data, name, who + " needed more than " + std::to_string(limits.memory >> 20) + " MiB " + doing);
      fail(Exit::data, name, who + " failed " + doing + " (status " + std::to_string(r.code) + ")");
  }
}

void contain(const std::string& name, const std::string& who, const std::string& doing, const std::function<void()>& attempt,
             const ContainLimits& limits) {
  const ChildResult r = run_in_child(
      [&] {
        try {
          attempt();
        } catch (const std::bad_alloc&) {
          return kOutOfMemory;
        } catch (const Error& e) {
          // A bad_alloc the reader turned into its own error is still the allowance's.
          if (std::strstr(e.what(), "out of memory") || std::strstr(e.what(), "bad_alloc")) return kOutOfMemory;
        }
        return 0;
      },
      limits);
  refuse_unless_normal(r, name, who, doing, limits);
}

}  // namespace tec::io
