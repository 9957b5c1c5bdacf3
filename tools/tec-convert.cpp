// tec-convert: a cloud or mesh from any supported format to another, fields kept.
#include <iostream>

#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/io/cloud_io.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-convert", "Convert point clouds and meshes between PLY, HDF5, PCD, XYZ/CSV (meshes read via assimp)");
  std::string input, output, in_format, out_format;
  bool ascii = false, double_fields = false;
  auto& app = tool.app();
  app.add_option("input", input, "Input file ('-' = stdin)")->required()->type_name("FILE");
  tool.add_output(output, "Output file (.ply, .h5, .pcd, .xyz, .csv; '-' = PLY on stdout)");
  app.add_option("--from", in_format, "Input format, overriding detection: ply | h5 | pcd | xyz | csv | obj | stl | off | gltf | glb");
  app.add_option("--format", out_format, "Output format, overriding the extension: ply | h5 | pcd | xyz | csv");
  app.add_flag("--ascii", ascii, "Text PLY / PCD instead of binary");
  app.add_flag("--double-fields", double_fields, "Scalar fields as double rather than float (PLY, PCD)");
  return tool.run(argc, argv, [&] {
    auto format = [](const std::string& name, const char* opt) {
      const auto f = tec::io::format_from_name(name);
      if (f == tec::io::Format::unknown) tec::fail(tec::Exit::usage, "", std::string("unknown ") + opt + " '" + name + "'");
      return f;
    };
    tec::io::ReadOptions ro;
    if (!in_format.empty()) ro.format = format(in_format, "--from");
    tec::Cloud c = tec::io::read_cloud(input, ro);
    tool.mark("read");
    tool.stamp(c, true);  // a conversion: the file's comments stay
    tec::io::WriteOptions wo;
    wo.ascii = ascii;
    wo.double_fields = double_fields;
    if (!out_format.empty()) wo.format = format(out_format, "--format");
    const bool faces_written = tec::io::keeps_faces(tec::io::output_format(output, wo));
    if (c.has_faces() && !faces_written && !tool.quiet())
      std::cerr << tool.name() << ": note: " << tec::display_output(output) << ": " << c.faces.rows()
                << " faces dropped: the format holds points only\n";
    tec::io::write_cloud(output, c, wo);
    tool.mark("write");
    auto& s = tool.summary();
    s["input"] = input;
    s["output"] = output;
    s["points"] = c.size();
    s["faces"] = faces_written ? c.faces.rows() : 0;
    nlohmann::json fields = nlohmann::json::array();
    for (const auto& f : c.fields) fields.push_back(f.name);
    s["fields"] = fields;
  });
}
