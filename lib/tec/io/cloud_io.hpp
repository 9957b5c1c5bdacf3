#pragma once
// Reading and writing a Cloud in any supported format, chosen by extension, by an explicit
// format name, or (for "-" and unknown extensions on input) by the file's first bytes.
#include <functional>
#include <memory>
#include <string>

#include "tec/io/bytes.hpp"
#include "tec/io/cloud.hpp"
#include "tec/io/format.hpp"
#include "tec/io/h5.hpp"

namespace tec::io {

class AtomicOutput;

struct ReadOptions {
  Format format = Format::unknown;  // unknown: detect
  bool allow_nonfinite = false;     // keep NaN/Inf points (for a clean-up step to drop)
};

struct WriteOptions {
  Format format = Format::unknown;  // unknown: from the extension; PLY for "-" and others
  bool ascii = false;               // PLY and PCD: text encoding instead of binary
  bool double_fields = false;       // PLY/PCD scalar fields as double instead of float
};

Cloud read_cloud(const std::string& path, const ReadOptions& opt = {});
// The same on bytes already read from `path` (format unknown: detect).
Cloud parse_cloud(const std::string& bytes, const std::string& path, Format f = Format::unknown,
                  bool require_finite = true);
// The format read_cloud would use for this input (reads the head of the file when needed).
Format detect_input_format(const std::string& path, const std::string& head);
// Bounds for reading a cloud from a stream (stdin, a FIFO): an unrecognisable start fails at
// once, text formats get a longest line, PLY/PCD a header size.
ReadLimits cloud_stream_limits(const std::string& path, Format forced);
[[noreturn]] void fail_unknown_format(const std::string& name, bool empty);
void write_cloud(const std::string& path, const Cloud& c, const WriteOptions& opt = {});
Format output_format(const std::string& path, const WriteOptions& opt);
// $TMPDIR, or /tmp when unset or empty: where libraries that need a named file get one.
std::string temp_folder();
// False for formats that cannot hold triangles (PCD, XYZ, CSV).
inline bool keeps_faces(Format f) { return f == Format::ply || f == Format::hdf5; }

// Per-format entry points (bytes already in memory; `name` for errors).
Cloud parse_text_cloud(const std::string& bytes, const std::string& name, Format f, bool require_finite = true);
std::string format_text_cloud(const Cloud& c, Format f);
Cloud read_pcd(const std::string& path, const std::string& bytes, bool require_finite = true);
void write_pcd(const std::string& path, const Cloud& c, bool ascii, bool double_fields);
// `path` lets formats with external parts (glTF buffers, OBJ materials) find them; "-" = stdin.
Cloud read_mesh(const std::string& bytes, const std::string& path, Format f, bool require_finite = true);

// Fills an HDF5 output: in memory and then onto stdout for "-", else in the temporary file.
void write_h5(AtomicOutput& out, const std::function<void(h5::File&)>& fill);
// The optional PLY a tool writes beside its HDF5 output (--ply FILE; "" = none): the name is
// checked (Exit::usage unless .ply or "-") and the temporary opened at once.
class PlySideOutput {
 public:
  explicit PlySideOutput(const std::string& path);
  ~PlySideOutput();
  explicit operator bool() const { return out_ != nullptr; }
  void write(const Cloud& c, bool ascii);
  void commit();

 private:
  std::unique_ptr<AtomicOutput> out_;
};

// Refuses an output name whose extension names another format than HDF5 (Exit::usage).
void require_h5_name(const std::string& path, const std::string& tool);

// HDF5: /points, /colors, /normals, /faces, /fields/<name>; root attributes conventions,
// tec_version, history, parameters.
Cloud read_cloud_h5(const h5::File& f, bool require_finite = true);
void write_cloud_h5(h5::File& f, const Cloud& c);
void write_root_attrs(h5::File& f, const std::vector<std::string>& history, const std::string& parameters);
std::vector<std::string> read_history(const h5::File& f);

}  // namespace tec::io
