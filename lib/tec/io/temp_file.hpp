#pragma once
// A private temporary file (mode 0600, in $TMPDIR or /tmp) for what only reads named, regular
// files: PCL, rosbag (which seeks) and CLI11's --config, given standard input or a pipe.
// Removed when the object goes.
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
};

// Standard input copied whole into a TempFile.
void spool_stdin(TempFile& to);

}  // namespace tec::io
