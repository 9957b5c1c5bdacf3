#pragma once
// A private temporary file (mode 0600, in $TMPDIR or /tmp) for what only reads named, regular
// files: PCL, rosbag (which seeks) and CLI11's --config, given standard input or a pipe.
// Removed when the object goes.
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace tec::io {

class TempFile {
 public:
  // `stem` names the file ("tec-pcd"); `source` names what it holds in messages ("<stdin>").
  TempFile(const std::string& stem, std::string source);
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile();

  void write(std::string_view bytes);  // appends; Exit::io naming the source on failure
  void close();                        // before a library opens path()
  const std::string& path() const { return path_; }

 private:
  std::string path_, source_;
  int fd_ = -1;
  int slot_ = -1;  // in the signal handler's list: a signal removes the file too
};

// A stream ("-" for standard input, a FIFO such as <(...), a device) copied into `to`, for a
// reader that seeks. `check_head` sees the first bytes (64 KiB, or all if fewer) before more is
// copied, so a stream of something else (/dev/zero) fails at once; past spool_cap() the copy
// stops with Exit::data. A FIFO without a writer is read as empty rather than waited for.
void spool(TempFile& to, const std::string& path, const std::function<void(std::string_view head)>& check_head);
// The most a spool copies: limits::kMaxStream, or half the free space where TempFiles go.
std::uint64_t spool_cap();

}  // namespace tec::io
