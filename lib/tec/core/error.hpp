#pragma once
// Errors carry the sysexits code the tools exit with and the file they concern,
// so one trap in tec::cli can print `tec-<tool>: error: <file>: <what>` for all of them.
#include <stdexcept>
#include <string>

namespace tec {

enum class Exit : int {
  ok = 0,
  usage = 64,        // EX_USAGE: bad command line
  data = 65,         // EX_DATAERR: input exists but is malformed or unusable
  no_input = 66,     // EX_NOINPUT: input missing or unreadable
  internal = 70,     // EX_SOFTWARE: a bug or a numerical failure we did not expect
  cant_create = 73,  // EX_CANTCREAT: output cannot be created
  io = 74,           // EX_IOERR: read or write failed midway
};

class Error : public std::runtime_error {
 public:
  Error(Exit code, std::string file, const std::string& what)
      : std::runtime_error(what), code_(code), file_(std::move(file)) {}
  Exit code() const { return code_; }
  const std::string& file() const { return file_; }
  // "<file>: <what>" or just "<what>" when no file is concerned.
  std::string message() const;

 private:
  Exit code_;
  std::string file_;
};

[[noreturn]] void fail(Exit code, const std::string& file, const std::string& what);
inline void require(bool ok, Exit code, const std::string& file, const std::string& what) {
  if (!ok) fail(code, file, what);
}

// Runs f; an error it raises without naming a file is re-raised naming `file` (library code
// that works on data in memory does not know where the data came from).
template <typename F>
auto with_file(const std::string& file, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Error& e) {
    if (!e.file().empty()) throw;
    throw Error(e.code(), file, e.what());
  }
}

// Display name of a path in messages: "-" reads better as "<stdin>" / "<stdout>".
std::string display_input(const std::string& path);
std::string display_output(const std::string& path);

}  // namespace tec
