// tec-target: the coverage target p on a cloud's points, from colour, data, a projected mask
// image, shapes, or a new capture (the closed loop), written to /target. The options are
// declared here; what they do is tec::commands::run_target_command (lib/tec/commands/target).
#include <algorithm>
#include <map>

#include "tec/cli/tool.hpp"
#include "tec/commands/target.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-target", "The coverage target p on a cloud's points (/target/p, sums to 1)");
  tec::commands::TargetCommand c;
  tec::target::BuildOptions& o = c.o;
  auto& app = tool.app();
  app.add_option("input", c.input, "Cloud the target lives on: HDF5 from tec-laplace/tec-eigs, or PLY, PCD, …; '-' = stdin")
      ->type_name("FILE");
  app.add_option("--reference", c.input, "The same as INPUT (reads better with --measured)")->type_name("FILE");
  tool.add_output(c.output, "HDF5 output: everything the input holds, plus /target ('-' = stdout)");
  // Sources: each occurrence is one term, in command-line order.
  std::vector<CLI::Option*> sources;
  std::vector<std::string> values[12];
  bool red = false;
  sources.push_back(app.add_flag("--red-full", red, "Source: points whose red channel is 255 (the paper's rule)"));
  const char* kinds[] = {"hsv", "color", "field", "dataset", "column", "image", "disk", "gaussian", "remaining", "measured"};
  const char* helps[] = {
      "Source: colours in HSV ranges H0:H1,S0:S1,V0:V1 (hue in degrees, wraps if H0 > H1; S, V in 0..1)",
      "Source: colours within --tolerance of R,G,B (or soft weights with --soft)",
      "Source: a per-point field of the input (PLY scalar property or HDF5 /fields/NAME)",
      "Source: an HDF5 vector, FILE:/PATH",
      "Source: a text column, FILE:COLUMN (1-based number or header name)",
      "Source: a mask image (PNG, PGM, …) projected onto the points facing the camera",
      "Source: 1 within surface distance R (--distance) of the surface point nearest X,Y,Z: X,Y,Z,R",
      "Source: exp(-d^2/2 sigma^2) of the surface distance d (--distance) from X,Y,Z: X,Y,Z,SIGMA",
      "Source: the dirt that remains after a simulated run, /cover/remaining of a tec-cover file",
      // One help text over two lines (clang's -Wstring-concatenation asks for the parentheses).
      ("Closed loop: the marker left in a NEW capture (colour rule: --red-full unless --hsv/--color), "
       "moved onto the input's points; points it does not see keep the previous /target")};
  for (int i = 0; i < 10; ++i)
    sources.push_back(app.add_option(std::string("--") + kinds[i], values[i], helps[i])->type_name("SPEC"));
  app.add_option("--reach", o.reach, "tec-track reach's output for this cloud: the target kept where the arm reaches (the summary says "
                                     "what that leaves out and the epsilon that is achievable)")->type_name("FILE");
  app.add_option("--distance", o.distance,
                 "Distance along the surface for --disk and --gaussian: heat (the heat method on the robust Laplacian, as "
                 "tec-geodesic) | graph (shortest paths on the 16-NN graph: quicker, measures long)")
      ->capture_default_str();
  app.add_option("--combine", c.combine, "How terms combine: sum (weighted with --weights) or max")->capture_default_str();
  app.add_option("--weights", o.weights, "One weight per source term, in command-line order")->delimiter(',')->type_name("W,...");
  app.add_option("--threshold", o.threshold, "Values below this (after combining) become 0")->check(tec::cli::non_negative());
  app.add_option("--smooth", o.smooth_alpha, "Diffuse for tau = ALPHA h^2 in the input's eigenbasis (needs /eigs)")
      ->check(tec::cli::non_negative())->type_name("ALPHA");
  app.add_option("--tolerance", o.color_tolerance, "--color: RGB distance that still counts (0..441)")
      ->check(tec::cli::non_negative())->capture_default_str();
  app.add_option("--soft", o.color_sigma, "--color: soft weights exp(-d^2/2 SIGMA^2) of the RGB distance instead")
      ->check(tec::cli::positive())->type_name("SIGMA");
  app.add_option("--ortho", c.ortho, "--image camera: orthographic, looking along DX,DY,DZ")->delimiter('|')->type_name("DX,DY,DZ");
  app.add_option("--image-width", c.image_width, "--ortho: metres the image's width spans")->check(tec::cli::positive());
  app.add_option("--image-center", c.image_center, "--ortho: a point on the line through the image centre (default: the centroid)")
      ->type_name("X,Y,Z");
  app.add_option("--up", c.up, "--ortho: the image's up direction")->capture_default_str()->type_name("X,Y,Z");
  app.add_option("--pinhole", c.pinhole, "--image camera: pinhole intrinsics in pixels (OpenCV convention)")
      ->delimiter('|')->type_name("FX,FY,CX,CY");
  app.add_option("--pose", c.pose, "--pinhole: camera-to-world transform, 12 or 16 numbers row-major (default identity)")
      ->type_name("R11,...");
  app.add_option("--radius", o.radius, "--measured: how far a captured point may lie from a reference point (default 2h)")
      ->check(tec::cli::positive());
  app.add_option("--voxel", o.measured_voxel, "--measured: voxel-average the capture first, as the reference was (m)")
      ->check(tec::cli::positive());
  app.add_option("--ply", c.ply, "Also write the cloud with scalar_target, coloured grey to red, as PLY")->type_name("FILE");
  app.add_flag("--ascii", c.ascii, "Text PLY for --ply");
  tool.watch_output(c.ply);
  return tool.run(argc, argv, [&] {
    // The terms in the order given (CLI11 keeps each option's values, parse_order() the order).
    std::map<CLI::Option*, std::size_t> next;
    for (CLI::Option* opt : app.parse_order()) {
      const auto it = std::find(sources.begin(), sources.end(), opt);
      if (it == sources.end()) continue;
      const std::size_t k = std::size_t(it - sources.begin());
      if (k == 0) {
        if (next[opt]++ == 0) o.sources.push_back({"red-full", ""});
        continue;
      }
      o.sources.push_back({kinds[k - 1], values[k - 1][next[opt]++]});
    }
    tec::commands::run_target_command(c, tool);
  });
}
