// tec-convert: a cloud or mesh from any supported format to another, fields kept, and an HDF5
// file's per-point results (target, coverage, eigenvectors) carried as fields. The options are
// declared here; what they do is tec::commands::run_convert_command (lib/tec/commands/convert).
#include "tec/cli/tool.hpp"
#include "tec/commands/convert.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-convert", "Convert point clouds and meshes between PLY, HDF5, PCD, XYZ/CSV (meshes read via assimp)");
  tec::commands::ConvertCommand c;
  auto& app = tool.app();
  app.add_option("input", c.input, "Input file ('-' = stdin)")->required()->type_name("FILE");
  tool.add_output(c.output, "Output file (.ply, .h5, .pcd, .xyz, .csv; '-' = PLY on stdout)");
  app.add_option("--from", c.in_format, "Input format, overriding detection: ply | h5 | pcd | xyz | csv | obj | stl | off | gltf | glb");
  app.add_option("--format", c.out_format, "Output format, overriding the extension: ply | h5 | pcd | xyz | csv");
  app.add_option("--drop", c.drop, "HDF5 input: leave this dataset or group out (repeatable; e.g. /eigs/vectors)")->type_name("PATH");
  app.add_option("--sample-faces", c.sample_faces,
                 "A mesh's faces sampled into a cloud of about one point per SPACING² (m), uniform in area, normals the faces' (for meshes whose vertices crowd in places: coverage counts points)")
      ->type_name("SPACING");
  tool.add_seed(1);
  app.add_flag("--ascii", c.ascii, "Text PLY / PCD instead of binary");
  app.add_flag("--double-fields", c.double_fields, "Scalar fields as double rather than float (PLY, PCD)");
  return tool.run(argc, argv, [&] { tec::commands::run_convert_command(c, tool); });
}
