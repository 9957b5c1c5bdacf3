// tec-geodesic: geodesic distance on a cloud or mesh by the heat method, on the robust
// Laplacian. The options are declared here; what they do is
// tec::commands::run_geodesic_command (lib/tec/commands/geodesic).
#include "tec/cli/tool.hpp"
#include "tec/commands/geodesic.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-geodesic", "Geodesic distance from source points on a cloud or mesh (the heat method)");
  tec::commands::GeodesicCommand c;
  auto& app = tool.app();
  app.add_option("input", c.input, "Cloud or mesh (.ply, .h5, .pcd, .xyz, .csv, .obj, .stl, .off, .gltf; '-' = stdin)")
      ->required()->type_name("FILE");
  tool.add_output(c.output, "Output cloud with the field geodesic_distance (m; inf out of reach; '-' = PLY on stdout)");
  app.add_option("--from", c.from, "A source: the point nearest X,Y,Z (repeatable)")->type_name("X,Y,Z");
  app.add_option("--from-index", c.from_index, "A source by point index (repeatable)")->type_name("I");
  app.add_option("--from-field", c.from_field, "Sources: every point where this field is positive (a painted target: target)")
      ->type_name("NAME");
  app.add_option("--time-factor", c.go.time_factor, "Heat time t = F x (mean edge length)^2")->capture_default_str();
  app.add_option("-k,--neighbors", c.lo.n_neighbors, "Neighbours per point for the robust Laplacian of a cloud")
      ->check(tec::cli::positive())->capture_default_str();
  app.add_option("--mesh", c.mesh, "A mesh's Laplacian: tufted (its faces, intrinsic Delaunay)")->capture_default_str();
  app.add_flag("--as-cloud", c.as_cloud, "Treat a mesh as its vertices");
  app.add_flag("--ascii", c.ascii, "Text PLY");
  return tool.run(argc, argv, [&] { tec::commands::run_geodesic_command(c, tool); });
}
