#include "tec/io/convert.hpp"

#include <algorithm>
#include <cctype>
#include <iostream>
#include <nlohmann/json.hpp>

#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"

namespace tec::io {
namespace {

std::string shape_text(const std::vector<std::uint64_t>& shape) {
  std::string s;
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? "x" : "") + std::to_string(shape[k]);
  return s.empty() ? "scalar" : s;
}

bool under(const std::string& path, const std::string& prefix) {
  return path == prefix || (path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0 && path[prefix.size()] == '/');
}

// The cloud's own datasets, which read_cloud_h5 has already turned into the Cloud.
bool cloud_own(const std::string& path) {
  for (const char* own : {"/points", "/normals", "/colors", "/faces", "/fields"})
    if (under(path, own)) return true;
  return false;
}

std::string field_name(const std::string& path) {
  std::string n = path.substr(1);
  std::replace(n.begin(), n.end(), '/', '_');
  return n;
}

void walk(const h5::File& f, const std::string& group, Cloud& c, const std::vector<std::string>& drop, Carried& out) {
  for (const std::string& child : f.children(group)) {
    const std::string path = (group == "/" ? "" : group) + "/" + child;
    if (cloud_own(path) || std::any_of(drop.begin(), drop.end(), [&](const std::string& d) { return under(path, d); })) continue;
    const h5::Kind kind = f.kind(path);
    if (kind == h5::Kind::group) {
      if (f.has_attr(path, "encoding-type")) {  // a sparse matrix (C): one thing, not three arrays
        out.dropped.push_back(path + " (sparse matrix)");
        continue;
      }
      walk(f, path, c, drop, out);
      continue;
    }
    if (kind != h5::Kind::dataset) continue;
    const h5::DatasetInfo info = f.info(path);
    const bool numeric = info.dtype != "str" && info.dtype != "?";
    if (!numeric || info.shape.empty() || info.shape[0] != std::uint64_t(c.size())) {
      out.dropped.push_back(path + " (" + shape_text(info.shape) + ")");
      continue;
    }
    std::vector<std::uint64_t> shape;
    const std::vector<double> v = f.read_flat(path, shape);
    std::uint64_t k = 1;
    for (std::size_t d = 1; d < shape.size(); ++d) k *= shape[d];
    const std::string base = field_name(path);
    for (std::uint64_t j = 0; j < k; ++j) {
      const std::string name = shape.size() == 1 ? base : base + "_" + std::to_string(j);
      for (const Field& existing : c.fields)
        if (existing.name == name) fail(Exit::data, f.name(), path + " would become field '" + name + "', which /fields already has");
      Eigen::VectorXd column(c.size());
      for (Eigen::Index i = 0; i < c.size(); ++i) column[i] = v[std::size_t(i) * k + j];
      c.set_field(name, std::move(column));
      out.fields.push_back(name);
    }
  }
}

}  // namespace

Carried carry_per_point(const h5::File& f, Cloud& c, const std::vector<std::string>& drop) {
  Carried out;
  walk(f, "/", c, drop, out);
  return out;
}

void run_convert_command(const ConvertCommand& c, cli::Tool& tool) {
  auto format = [](const std::string& name, const char* opt) {
    const Format f = format_from_name(name);
    if (f == Format::unknown) fail(Exit::usage, "", std::string("unknown ") + opt + " '" + name + "'");
    return f;
  };
  for (const std::string& d : c.drop)
    if (d.empty() || d[0] != '/') fail(Exit::usage, "", "--drop takes an HDF5 path such as /eigs/vectors, not '" + d + "'");
  ReadOptions ro;
  if (!c.in_format.empty()) ro.format = format(c.in_format, "--from");
  WriteOptions wo;
  wo.ascii = c.ascii;
  wo.double_fields = c.double_fields;
  if (!c.out_format.empty()) wo.format = format(c.out_format, "--format");
  const Format out_format = output_format(c.output, wo);
  const std::string name = display_input(c.input);
  // HDF5 is opened as a file, so that its datasets beyond the cloud can be carried too.
  std::string bytes;
  Format in_format = ro.format;
  // A stream (stdin, a FIFO, <(…)) is read once, whole: a second open would block or find it empty.
  const bool stream = !is_regular_file(c.input);
  if (stream) bytes = read_all(c.input, cloud_stream_limits(c.input, in_format));
  if (in_format == Format::unknown)
    in_format = stream ? detect_input_format(c.input, bytes.substr(0, 4096)) : detect_input_format(c.input, read_head(c.input, 4096));
  Cloud cloud;
  Carried carried;
  if (in_format == Format::hdf5) {
    if (stream && bytes.empty()) fail(Exit::data, name, "empty file");
    const h5::File f = stream ? h5::File::from_image(bytes, name, false) : h5::File::open(c.input);
    cloud = read_cloud_h5(f);
    if (out_format == Format::hdf5) {  // HDF5 to HDF5: every group as it was, the drops left out
      tool.mark("read");
      tool.stamp(cloud, true);
      AtomicOutput out(c.output);
      write_h5(out, [&](h5::File& h) {
        write_cloud_h5(h, cloud);
        for (const std::string& child : f.children("/"))
          if (!cloud_own("/" + child)) h.copy_from(f, "/" + child);
        for (const std::string& d : c.drop)
          if (h.has(d) && !cloud_own(d)) h.remove(d);
      });
      out.commit();
      tool.mark("write");
      auto& s = tool.summary();
      s["input"] = c.input;
      s["output"] = c.output;
      s["points"] = cloud.size();
      s["faces"] = cloud.faces.rows();
      return;
    }
    carried = carry_per_point(f, cloud, c.drop);
  } else {
    if (!c.drop.empty()) fail(Exit::usage, name, "--drop names HDF5 datasets; this input is " + std::string(format_name(in_format)));
    cloud = stream ? parse_cloud(bytes, c.input, in_format, !ro.allow_nonfinite) : read_cloud(c.input, ro);
  }
  tool.mark("read");
  tool.stamp(cloud, true);  // a conversion: the file's comments stay
  std::vector<std::string> notes;  // "FILE: what", the file being the one the note is about
  std::string fmt = format_name(out_format);
  for (char& ch : fmt) ch = char(std::toupper(static_cast<unsigned char>(ch)));
  const bool faces_written = keeps_faces(out_format);
  if (cloud.has_faces() && !faces_written)
    notes.push_back(display_output(c.output) + ": " + std::to_string(cloud.faces.rows()) + " faces dropped: " + fmt +
                    " holds points only");
  if (!carried.dropped.empty()) {
    std::string list;
    for (const std::string& d : carried.dropped) list += (list.empty() ? "" : ", ") + d;
    notes.push_back(name + ": not per point, so not in the " + fmt + " cloud: " + list +
                    " (--drop PATH leaves one out without this note)");
  }
  for (const std::string& n : notes)
    if (!tool.quiet()) std::cerr << tool.name() << ": note: " << n << "\n";
  write_cloud(c.output, cloud, wo);
  tool.mark("write");
  auto& s = tool.summary();
  s["input"] = c.input;
  s["output"] = c.output;
  s["points"] = cloud.size();
  s["faces"] = faces_written ? cloud.faces.rows() : 0;
  nlohmann::json fields = nlohmann::json::array();
  for (const auto& f : cloud.fields) fields.push_back(f.name);
  s["fields"] = fields;
  s["carried_fields"] = carried.fields;
  s["not_carried"] = carried.dropped;
  s["notes"] = notes;
}

}  // namespace tec::io
