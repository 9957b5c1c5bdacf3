#pragma once
// Outputs appear whole or not at all: bytes go to "<path>.tmp.<pid>" in the target folder
// (".tec-<pid>-<n>.tmp" there when that name would be too long) and
// are renamed over <path> on commit(). Destruction without commit, an exception, SIGINT or
// SIGTERM remove the temporary, and an existing <path> stays untouched. "-" is stdout: bytes
// are held in memory and written only on commit, so a failed run prints no partial data.
#include <cstdio>
#include <string>
#include <string_view>

namespace tec::io {

class AtomicOutput {
 public:
  explicit AtomicOutput(std::string path);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput();

  bool is_stdout() const { return path_ == "-"; }
  const std::string& path() const { return path_; }
  // The temporary file, for libraries that write by name (HDF5). Empty for stdout; the path
  // itself for a device or FIFO, which is written in place.
  const std::string& temp_path() const { return temp_; }
  void write(std::string_view bytes);
  // Appends the contents of a file, streamed (not its permissions), and flushes: a library
  // may then open temp_path() and change it in place.
  void write_file_contents(const std::string& source);
  void commit();
  void discard();

 private:
  std::string path_, temp_, buffer_;
  std::FILE* file_ = nullptr;
  int slot_ = -1;
  bool done_ = false;
  bool direct_ = false;  // not a regular file: written in place, nothing to rename or remove
};

// The common case: all bytes at once.
void write_file_atomic(const std::string& path, std::string_view bytes);

// Installs the SIGINT/SIGTERM/SIGHUP/SIGPIPE handler that removes pending temporaries, then dies by
// the same signal (so the shell sees 128+N). Idempotent; AtomicOutput and TempFile call it.
// A signal ignored when the tool started (nohup's SIGHUP, a background job's SIGINT) stays
// ignored: the run goes on, as the user asked.
void install_signal_cleanup();

// A temporary file the signal handler removes too (a spool, a config copy): a slot, or −1
// when none is free (then only the destructor removes it).
int register_temporary(const std::string& path);
void release_temporary(int slot);

}  // namespace tec::io
