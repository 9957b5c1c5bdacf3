// tec-synth: surfaces with known geometry, captured like an RGB-D camera would.
#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/synth/synth.hpp"

namespace {

Eigen::Vector3d vec3(const std::vector<double>& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

}  // namespace

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-synth", "Generate point clouds of surfaces with known geometry and painted targets");
  tec::synth::Options o;
  std::string output, shape = "sphere", sampling = "uniform", target = "none", format;
  std::vector<double> view, target_at;
  bool ascii = false;
  int eigenvalues = 20;
  auto& app = tool.app();
  tool.add_output(output, "Output cloud (.ply, .h5, .pcd, .xyz, .csv; '-' = PLY on stdout)");
  tool.add_seed(1);
  app.add_option("-s,--shape", shape, "sphere | hemisphere (bowl) | cylinder (cup) | square (plate) | disk | torus | corner (inside a box corner) | saddle | strip")
      ->capture_default_str();
  app.add_option("-n,--points", o.n, "Number of surface points (regular square: nearest square number)")->capture_default_str();
  app.add_option("--radius", o.radius, "Radius (m): sphere, hemisphere, cylinder, disk; torus: centre circle; saddle: of curvature")->capture_default_str();
  app.add_option("--height", o.height, "Cylinder height (m)")->capture_default_str();
  app.add_option("--size", o.size, "Side (m): square, saddle, corner faces; strip length")->capture_default_str();
  app.add_option("--width", o.width, "Strip width (m)")->capture_default_str();
  app.add_option("--tube-radius", o.tube_radius, "Torus tube radius (m)")->capture_default_str();
  app.add_option("--sampling", sampling, "uniform | uneven (density gradient along x) | regular (lattice)")->capture_default_str();
  app.add_option("--uneven-ratio", o.uneven_ratio, "Density ratio across the cloud for --sampling uneven")->capture_default_str();
  app.add_option("--noise", o.noise, "Depth noise: std of the offset along the normal (m)")->capture_default_str();
  app.add_option("--view", view, "Partial capture: keep points facing a camera looking along DX,DY,DZ")
      ->expected(3)->delimiter(',')->type_name("DX,DY,DZ");
  app.add_option("--outliers", o.outliers, "Outliers added, as a fraction of the points")->capture_default_str();
  app.add_option("--holes", o.holes, "Holes cut into the surface (balls around seeded surface points)")->capture_default_str();
  app.add_option("--hole-radius", o.hole_radius, "Radius of each hole (m)")->capture_default_str();
  app.add_option("--target", target, "Red target painted on the surface: none | x | disk | stripes")->capture_default_str();
  app.add_option("--target-at", target_at, "Target centre (projected onto the surface)")
      ->expected(3)->delimiter(',')->type_name("X,Y,Z");
  app.add_option("--target-size", o.target_size, "Target half-extent (m); 0 = half the shape's size")->capture_default_str();
  app.add_option("--format", format, "Output format, overriding the extension: ply | h5 | pcd | xyz | csv");
  app.add_flag("--ascii", ascii, "Text PLY / PCD instead of binary");
  app.add_option("--eigenvalues", eigenvalues, "Analytic eigenvalues listed in the JSON summary")->capture_default_str();
  return tool.run(argc, argv, [&] {
    auto parse = [](auto parsed, const std::string& what, const std::string& value) {
      if (!parsed) tec::fail(tec::Exit::usage, "", "unknown " + what + " '" + value + "'");
      return *parsed;
    };
    o.shape = parse(tec::synth::parse_shape(shape), "--shape", shape);
    o.sampling = parse(tec::synth::parse_sampling(sampling), "--sampling", sampling);
    o.target = parse(tec::synth::parse_target(target), "--target", target);
    if (!view.empty()) o.view = vec3(view);
    if (!target_at.empty()) o.target_at = vec3(target_at);
    o.seed = tool.seed();
    tec::Cloud c = tec::synth::generate(o);
    tool.mark("generate");
    tool.stamp(c);
    tec::io::WriteOptions wo;
    wo.ascii = ascii;
    if (!format.empty()) {
      wo.format = tec::io::format_from_name(format);
      if (wo.format == tec::io::Format::unknown) tec::fail(tec::Exit::usage, "", "unknown --format '" + format + "'");
    }
    tec::io::write_cloud(output, c, wo);
    tool.mark("write");
    auto& s = tool.summary();
    s["output"] = output;
    s["points"] = c.size();
    s["target_points"] = int((c.field("target")->values.array() > 0).count());
    s["analytic"] = tec::synth::analytic(o, eigenvalues);
  });
}
