// tec-synth: surfaces with known geometry, captured like an RGB-D camera would. The options are
// declared here; what they do is tec::commands::run_synth_command (lib/tec/commands/synth).
#include "tec/cli/tool.hpp"
#include "tec/commands/synth.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-synth", "Generate point clouds of surfaces with known geometry and painted targets");
  tec::commands::SynthCommand c;
  tec::synth::Options& o = c.o;
  auto& app = tool.app();
  tool.add_output(c.output, "Output cloud (.ply, .h5, .pcd, .xyz, .csv; '-' = PLY on stdout)");
  tool.add_seed(1);
  app.add_option("-s,--shape", c.shape, "sphere | hemisphere (bowl) | cylinder (cup) | square (plate) | disk | torus | corner (inside a box corner) | saddle | strip | box (a closed block) | step (a stepped block) | can (a cylinder with its caps) | rounded (a box with filleted edges, --radius) | channel (an open U profile, --width wide)")
      ->capture_default_str();
  app.add_option("-n,--points", o.n, "Number of surface points (regular square: nearest square number)")->capture_default_str();
  app.add_option("--radius", o.radius, "Radius (m): sphere, hemisphere, cylinder, can, disk; torus: centre circle; saddle: of curvature")->capture_default_str();
  app.add_option("--height", o.height, "Height (m): cylinder, box, step, can")->capture_default_str();
  app.add_option("--size", o.size, "Side (m): square, saddle, corner faces, box, step; strip length")->capture_default_str();
  app.add_option("--width", o.width, "Strip width (m)")->capture_default_str();
  app.add_option("--tube-radius", o.tube_radius, "Torus tube radius (m)")->capture_default_str();
  app.add_option("--sampling", c.sampling, "uniform | uneven (density gradient along x) | regular (lattice)")->capture_default_str();
  app.add_option("--uneven-ratio", o.uneven_ratio, "Density ratio across the cloud for --sampling uneven")->capture_default_str();
  app.add_option("--noise", o.noise, "Depth noise: std of the offset along the normal (m)")->capture_default_str();
  app.add_option("--view", c.view, "Partial capture: keep points facing a camera looking along DX,DY,DZ")
      ->expected(3)->delimiter(',')->type_name("DX,DY,DZ");
  app.add_option("--outliers", o.outliers, "Outliers added, as a fraction of the points")->capture_default_str();
  app.add_option("--holes", o.holes, "Holes cut into the surface (balls around seeded surface points)")->capture_default_str();
  app.add_option("--hole-radius", o.hole_radius, "Radius of each hole (m)")->capture_default_str();
  app.add_option("--cut", o.cut, "Cut the surface in two: a slab this wide (m) removed across x at the middle")->capture_default_str();
  app.add_option("--dropouts", o.dropouts, "Depth-dropout bands removed (seeded positions and directions)")->capture_default_str();
  app.add_option("--dropout-width", o.dropout_width, "Width of each dropout band (m)")->capture_default_str();
  app.add_option("--occluder", c.occluder, "A ball between the camera (--view) and the surface; its shadow is removed")
      ->expected(4)->delimiter(',')->type_name("X,Y,Z,R");
  app.add_option("--target", c.target, "Red target painted on the surface: none | x | disk | stripes")->capture_default_str();
  app.add_option("--target-at", c.target_at, "Target centre (projected onto the surface)")
      ->expected(3)->delimiter(',')->type_name("X,Y,Z");
  app.add_option("--target-size", o.target_size, "Target half-extent (m); 0 = half the shape's size")->capture_default_str();
  app.add_option("--format", c.format, "Output format, overriding the extension: ply | h5 | pcd | xyz | csv");
  app.add_flag("--mesh", o.mesh, "box, step, can: a closed triangle mesh (about -n vertices) instead of a cloud; --sampling uneven grades its triangles by --uneven-ratio (PLY and HDF5 keep the faces)");
  app.add_flag("--ascii", c.ascii, "Text PLY / PCD instead of binary");
  app.add_option("--eigenvalues", c.eigenvalues, "Analytic eigenvalues listed in the JSON summary")->capture_default_str();
  return tool.run(argc, argv, [&] { tec::commands::run_synth_command(c, tool); });
}
