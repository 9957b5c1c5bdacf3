#include "tec/commands/convert.hpp"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

#include "tec/commands/context.hpp"
#include "tec/core/strings.hpp"
#include "tec/core/error.hpp"
#include "tec/geometry/sample_faces.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/carry.hpp"
#include "tec/io/cloud_io.hpp"

namespace tec::commands {
using namespace io;

namespace {

Format format_named(const std::string& name, const char* option) {
  const Format f = format_from_name(name);
  if (f == Format::unknown) fail(Exit::usage, "", std::string("unknown ") + option + " '" + name + "'");
  return f;
}

// HDF5 to HDF5: every group as it was, the drops left out.
void copy_h5(const ConvertCommand& c, const h5::File& f, Cloud& cloud, RunContext& ctx) {
  ctx.mark("read");
  ctx.stamp(cloud, true);
  AtomicOutput out(c.output);
  write_h5(out, [&](h5::File& h) {
    write_cloud_h5(h, cloud);
    for (const std::string& child : f.children("/"))
      if (!is_cloud_dataset("/" + child)) h.copy_from(f, "/" + child);
    for (const std::string& d : c.drop)
      if (h.has(d) && !is_cloud_dataset(d)) h.remove(d);
  });
  ctx.commit(c.output, out);
  auto& s = ctx.summary();
  s["input"] = c.input;
  s["points"] = cloud.size();
  s["faces"] = cloud.faces.rows();
}

// What the output format cannot hold, named: faces in a points-only format, datasets that are
// not per point. "FILE: what", the file being the one the note is about.
std::vector<std::string> losses(const ConvertCommand& c, const Cloud& cloud, const Carried& carried, Format out_format) {
  std::vector<std::string> notes;
  std::string fmt = format_name(out_format);
  for (char& ch : fmt) ch = char(std::toupper(static_cast<unsigned char>(ch)));
  if (cloud.has_faces() && !keeps_faces(out_format))
    notes.push_back(display_output(c.output) + ": " + std::to_string(cloud.faces.rows()) + " faces dropped: " + fmt +
                    " holds points only");
  if (!carried.dropped.empty()) {
    std::string list;
    for (const std::string& d : carried.dropped) list += (list.empty() ? "" : ", ") + d;
    notes.push_back(display_input(c.input) + ": not per point, so not in the " + fmt + " cloud: " + list +
                    " (--drop PATH leaves one out without this note)");
  }
  return notes;
}

}  // namespace

void run_convert_command(const ConvertCommand& c, RunContext& ctx) {
  for (const std::string& d : c.drop)
    if (d.empty() || d[0] != '/') fail(Exit::usage, "", "--drop takes an HDF5 path such as /eigs/vectors, not '" + d + "'");
  ReadOptions ro;
  if (!c.in_format.empty()) ro.format = format_named(c.in_format, "--from");
  WriteOptions wo;
  wo.ascii = c.ascii;
  wo.double_fields = c.double_fields;
  if (!c.out_format.empty()) wo.format = format_named(c.out_format, "--format");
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
    if (out_format == Format::hdf5 && !(c.sample_faces > 0)) return copy_h5(c, f, cloud, ctx);
    carried = carry_per_point(f, cloud, c.drop);
  } else {
    if (!c.drop.empty()) fail(Exit::usage, name, "--drop names HDF5 datasets; this input is " + std::string(format_name(in_format)));
    cloud = stream ? parse_cloud(bytes, c.input, in_format, !ro.allow_nonfinite) : read_cloud(c.input, ro);
  }
  ctx.mark("read");
  const Eigen::Index vertices = cloud.size(), faces = cloud.faces.rows();
  if (c.sample_faces > 0) {
    if (!cloud.has_faces()) fail(Exit::data, name, "has no faces to sample: --sample-faces turns a mesh into a cloud");
    cloud = geometry::sample_faces(cloud, c.sample_faces, ctx.seed());
    ctx.mark("sample");
  }
  ctx.stamp(cloud, true);  // a conversion: the file's comments stay
  const std::vector<std::string> notes = losses(c, cloud, carried, out_format);
  for (const std::string& n : notes) ctx.note(n);
  write_cloud(c.output, cloud, wo);
  ctx.mark("write");
  auto& s = ctx.summary();
  s["input"] = c.input;
  s["output"] = c.output;
  s["points"] = cloud.size();
  s["faces"] = keeps_faces(out_format) ? cloud.faces.rows() : 0;
  nlohmann::json fields = nlohmann::json::array();
  for (const auto& f : cloud.fields) fields.push_back(f.name);
  s["fields"] = fields;
  s["carried_fields"] = carried.fields;
  s["not_carried"] = carried.dropped;
  s["notes"] = notes;
  if (c.sample_faces > 0) s["sampled"] = {{"spacing", c.sample_faces}, {"vertices", vertices}, {"faces", faces}};
  ctx.done(display_output(c.output) + ": " + std::to_string(cloud.size()) + " points from " + name +
           (c.sample_faces > 0 ? " (" + std::to_string(faces) + " faces sampled every " + format_significant(c.sample_faces, 3) + " m)" : ""));
}

}  // namespace tec::commands
