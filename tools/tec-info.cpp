// tec-info: what a file holds. The options are declared here; what they do is
// tec::commands::run_info_command (lib/tec/commands/info).
#include "tec/cli/tool.hpp"
#include "tec/commands/info.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-info", "Show what tec, PLY, PCD, XYZ/CSV, mesh and HDF5 files hold");
  tec::commands::InfoCommand c;
  tool.app().add_option("files", c.files, "Files to inspect ('-' = stdin)")->required()->type_name("FILE...");
  tool.app().add_flag("--no-spacing", c.no_spacing, "Skip the mean point spacing (a k-d tree pass) and the pieces");
  tool.app().add_option("--tool-radius", c.tool_radius, "Report the pieces a tool of this radius r_a (m) sees: points closer than 2 r_a joined (default 5 h, tec-cover's r_a)")
      ->check(tec::cli::positive());
  tool.app().add_option("--from", c.from, "Input format, overriding detection (for stdin): ply | h5 | pcd | xyz | csv | obj | stl | off | gltf | glb");
  return tool.run(argc, argv, [&] { tec::commands::run_info_command(c, tool); });
}
