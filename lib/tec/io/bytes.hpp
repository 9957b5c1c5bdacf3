#pragma once
// Whole-input reads: parsers work on memory, so "-" (stdin, a pipe) and files behave alike
// and a header's counts can be checked against the bytes that really exist. Every read is
// bounded (tec-formats(5), LIMITS): a regular file by its size, a stream (stdin, a FIFO, a
// device such as /dev/zero) by a cap, text by a longest line.
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace tec::io {

struct ReadLimits {
  std::uint64_t max_bytes = 0;  // 0: regular files whole, streams up to stream_cap()
  std::size_t max_line = 0;     // 0: not text, no line bound
  // Called once with the first bytes (64 KiB, or all if fewer) before the rest is read, so a
  // stream that is not what the caller expects fails at once rather than after its cap;
  // returns the longest line to allow from then on (0: none, e.g. binary data follows).
  std::function<std::size_t(std::string_view head)> check_head;
  const char* what = "input";  // in messages: "a config file", "a URDF", …
};

// Reads all of `path` ("-" = stdin) within `limits`. Missing or unreadable: Exit::no_input;
// past a limit: Exit::data; read error: Exit::io.
std::string read_all(const std::string& path, const ReadLimits& limits = {});
// A small text input (config, URDF, JSON, CSV): at most limits::kMaxSmallText bytes and
// lines of at most limits::kMaxLine.
std::string read_text(const std::string& path, const char* what);
// The first n bytes (fewer if the file is shorter), for format detection without reading
// all. Only for regular files: a stream read here would lose those bytes.
std::string read_head(const std::string& path, std::size_t n);
// A regular file (or a symlink to one): can be opened twice, and has a size.
bool is_regular_file(const std::string& path);
// The most a stream is read to: limits::kMaxStream or half the memory available, whichever
// is less (an endless stream then ends in an error, not in the OOM killer).
std::uint64_t stream_cap();

}  // namespace tec::io
