#include "tec/io/cloud_io.hpp"

#include <unistd.h>

#include <cstdlib>

#include "tec/core/error.hpp"
#include "tec/core/limits.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"

namespace tec::io {

std::string temp_folder() {
  const char* dir = std::getenv("TMPDIR");
  return dir && *dir ? dir : "/tmp";
}

Format detect_input_format(const std::string& path, const std::string& head) {
  const Format by_ext = path == "-" ? Format::unknown : format_from_extension(path);
  const Format by_bytes = sniff_format(head);
  // Content wins over a misleading extension for the self-identifying formats.
  if (by_bytes == Format::hdf5 || by_bytes == Format::ply) return by_bytes;
  if (by_ext != Format::unknown) return by_ext;
  return by_bytes;
}

ReadLimits cloud_stream_limits(const std::string& path, Format forced) {
  ReadLimits lim;
  lim.what = "a point cloud stream";
  lim.check_head = [path, forced](std::string_view head) -> std::size_t {
    const Format f = forced != Format::unknown ? forced : detect_input_format(path, std::string(head.substr(0, 4096)));
    if (f == Format::unknown) fail_unknown_format(display_input(path), head.empty());
    // Text clouds have lines; binary PLY/HDF5/PCD bodies need not.
    if (f == Format::xyz || f == Format::csv || f == Format::obj || f == Format::off) return limits::kMaxLine;
    if ((f == Format::ply || f == Format::pcd) && head.size() >= limits::kMaxHeader && head.find("end_header") == std::string_view::npos &&
        head.find("\nDATA ") == std::string_view::npos)
      fail(Exit::data, display_input(path), "no end of header in the first " + std::to_string(limits::kMaxHeader >> 20) + " MiB");
    return 0;
  };
  return lim;
}

void fail_unknown_format(const std::string& name, bool empty) {
  if (empty) fail(Exit::data, name, "empty file");
  fail(Exit::data, name, "unknown format (expected PLY, HDF5, PCD, XYZ/CSV, OBJ, STL, OFF or glTF)");
}

Cloud read_cloud(const std::string& path, const ReadOptions& opt) {
  // A named HDF5 file is opened in place: no copy of what may be gigabytes of eigenvectors.
  // Anything else that is not a regular file (stdin, a FIFO, <(…)) is read once, whole.
  if (is_regular_file(path)) {
    const Format f = opt.format != Format::unknown ? opt.format : detect_input_format(path, read_head(path, 4096));
    if (f == Format::hdf5) return read_cloud_h5(h5::File::open(path), !opt.allow_nonfinite);
    return parse_cloud(read_all(path), path, opt.format, !opt.allow_nonfinite);
  }
  return parse_cloud(read_all(path, cloud_stream_limits(path, opt.format)), path, opt.format, !opt.allow_nonfinite);
}

Cloud parse_cloud(const std::string& bytes, const std::string& path, Format f, bool require_finite) {
  const std::string name = display_input(path);
  if (f == Format::unknown) f = detect_input_format(path, bytes.substr(0, 4096));
  switch (f) {
    case Format::ply: return cloud_from_ply(ply::parse(bytes, name), name, require_finite);
    case Format::hdf5: {
      if (bytes.empty()) fail(Exit::data, name, "empty file");
      return read_cloud_h5(h5::File::from_image(bytes, name, false), require_finite);
    }
    case Format::pcd: return read_pcd(path, bytes, require_finite);
    case Format::xyz:
    case Format::csv: return parse_text_cloud(bytes, name, f, require_finite);
    case Format::obj:
    case Format::stl:
    case Format::off:
    case Format::gltf:
    case Format::glb: return read_mesh(bytes, path, f, require_finite);
    case Format::unknown: break;
  }
  fail_unknown_format(name, bytes.empty());
}

Format output_format(const std::string& path, const WriteOptions& opt) {
  if (opt.format != Format::unknown) return opt.format;
  const Format f = path == "-" ? Format::ply : format_from_extension(path);
  if (f == Format::unknown) fail(Exit::usage, path, "cannot tell the output format from the name; use .ply, .h5, .pcd, .xyz or .csv");
  return f;
}

void write_h5(AtomicOutput& out, const std::function<void(h5::File&)>& fill) {
  if (out.is_stdout()) {
    h5::File h = h5::File::in_memory();
    fill(h);
    out.write(h.image());
  } else {
    h5::File h = h5::File::create(out.temp_path());
    h.set_name(display_output(out.path()));
    fill(h);
    h.close();
  }
}

PlySideOutput::PlySideOutput(const std::string& path) {
  if (path.empty()) return;
  if (path != "-" && format_from_extension(path) != Format::ply) fail(Exit::usage, path, "--ply writes PLY: name it .ply");
  out_ = std::make_unique<AtomicOutput>(path);
}

PlySideOutput::~PlySideOutput() = default;

void PlySideOutput::write(const Cloud& c, bool ascii) {
  PlyWriteOptions po;
  po.format = ascii ? ply::Format::ascii : ply::Format::binary_little_endian;
  out_->write(ply::serialize(cloud_to_ply(c, po)));
}

void PlySideOutput::commit() { out_->commit(); }

void require_h5_name(const std::string& path, const std::string& tool) {
  const Format f = path == "-" ? Format::unknown : format_from_extension(path);
  if (f != Format::unknown && f != Format::hdf5) fail(Exit::usage, path, tool + " writes HDF5: name the output .h5");
}

void write_cloud(const std::string& path, const Cloud& c, const WriteOptions& opt) {
  const Format f = output_format(path, opt);
  AtomicOutput out(path);
  switch (f) {
    case Format::ply: {
      PlyWriteOptions po;
      po.format = opt.ascii ? ply::Format::ascii : ply::Format::binary_little_endian;
      po.field_type = opt.double_fields ? ply::Type::float64 : ply::Type::float32;
      out.write(ply::serialize(cloud_to_ply(c, po)));
      break;
    }
    case Format::hdf5: write_h5(out, [&](h5::File& h) { write_cloud_h5(h, c); }); break;
    case Format::pcd: {
      if (out.is_stdout()) {
        // PCL writes only to named files: write beside stdout's buffer via a private temporary.
        const std::string tmp = temp_folder() + "/tec-pcd-out." + std::to_string(::getpid());
        AtomicOutput scratch(tmp);
        write_pcd(scratch.temp_path(), c, opt.ascii, opt.double_fields);
        out.write(read_all(scratch.temp_path()));
      } else {
        write_pcd(out.temp_path(), c, opt.ascii, opt.double_fields);
      }
      break;
    }
    case Format::xyz:
    case Format::csv: out.write(format_text_cloud(c, f)); break;
    default:
      fail(Exit::usage, display_output(path), std::string("writing ") + format_name(f) + " is not supported; write .ply (faces are kept)");
  }
  out.commit();
}

}  // namespace tec::io
