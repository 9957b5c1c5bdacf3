#pragma once
// The outputs of one invocation as a set: each is written to its temporary as soon as it is
// ready, and all are renamed over their files only by commit(), once the whole run has
// succeeded. A failure before that (a bad input, a bad later option) leaves every existing
// file as it was and removes every temporary.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "tec/core/error.hpp"
#include "tec/io/atomic.hpp"

namespace tec::io {

class OutputSet {
 public:
  // The temporary of `path`, created now. One file given for two outputs is refused: the two
  // would share one temporary.
  AtomicOutput& open(const std::string& path) {
    const std::string key = identity(path);
    for (std::size_t i = 0; i < outputs_.size(); ++i)
      if (keys_[i] == key && !in_place(*outputs_[i]))
        fail(Exit::usage, path, "given for two outputs of one run");
    outputs_.push_back(std::make_unique<AtomicOutput>(path));
    keys_.push_back(key);
    return *outputs_.back();
  }
  void write(const std::string& path, std::string_view bytes) { open(path).write(bytes); }
  // Renames every temporary over its file, in the order they were opened.
  void commit() {
    for (auto& o : outputs_) o->commit();
  }

 private:
  // Devices and FIFOs (/dev/null) are written in place, so naming one twice is harmless.
  static bool in_place(const AtomicOutput& o) { return !o.is_stdout() && o.temp_path() == o.path(); }
  static std::string identity(const std::string& path) {
    if (path == "-") return path;
    std::error_code ec;
    const std::filesystem::path p = std::filesystem::weakly_canonical(path, ec);
    return ec ? path : p.string();
  }
  std::vector<std::unique_ptr<AtomicOutput>> outputs_;
  std::vector<std::string> keys_;
};

}  // namespace tec::io
