// tec-target: the coverage target p on a cloud's points, from colour, data, a projected mask
// image, shapes, or a new capture (the closed loop), written to /target.
#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/derive.hpp"
#include "tec/target/build.hpp"
#include "tec/target/target_h5.hpp"

#include <algorithm>
#include <map>

namespace {

// Grey where there is nothing to cover, to full red at the largest value.
tec::Cloud view(tec::Cloud c, const Eigen::VectorXd& p) {
  c.set_field("target", p);
  c.colors.resize(c.size(), 3);
  const double top = p.maxCoeff();
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    const double a = top > 0 ? p[i] / top : 0;
    c.colors.row(i) << std::uint8_t(std::lround(160 + 95 * a)), std::uint8_t(std::lround(160 * (1 - a))),
        std::uint8_t(std::lround(160 * (1 - a)));
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-target", "The coverage target p on a cloud's points (/target/p, sums to 1)");
  std::string input, output, ply, combine = "sum", pose;
  std::vector<std::string> ortho, pinhole;
  tec::target::BuildOptions o;
  std::string image_center, up = "0,1,0";
  double image_width = 0;
  bool ascii = false;
  auto& app = tool.app();
  app.add_option("input", input, "Cloud the target lives on: HDF5 from tec-laplace/tec-eigs, or PLY, PCD, …; '-' = stdin")
      ->type_name("FILE");
  app.add_option("--reference", input, "The same as INPUT (reads better with --measured)")->type_name("FILE");
  tool.add_output(output, "HDF5 output: everything the input holds, plus /target ('-' = stdout)");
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
      "Source: 1 within graph-geodesic distance R of the surface point nearest X,Y,Z: X,Y,Z,R",
      "Source: exp(-d^2/2 sigma^2) of the graph-geodesic distance d from X,Y,Z: X,Y,Z,SIGMA",
      "Source: the dirt that remains after a simulated run, /cover/remaining of a tec-cover file",
      "Closed loop: the marker left in a NEW capture (colour rule: --red-full unless --hsv/--color), "
      "moved onto the input's points; points it does not see keep the previous /target"};
  for (int i = 0; i < 10; ++i)
    sources.push_back(app.add_option(std::string("--") + kinds[i], values[i], helps[i])->type_name("SPEC"));
  app.add_option("--combine", combine, "How terms combine: sum (weighted with --weights) or max")->capture_default_str();
  app.add_option("--weights", o.weights, "One weight per source term, in command-line order")->delimiter(',')->type_name("W,...");
  app.add_option("--threshold", o.threshold, "Values below this (after combining) become 0")->check(tec::cli::non_negative());
  app.add_option("--smooth", o.smooth_alpha, "Diffuse for tau = ALPHA h^2 in the input's eigenbasis (needs /eigs)")
      ->check(tec::cli::non_negative())->type_name("ALPHA");
  app.add_option("--tolerance", o.color_tolerance, "--color: RGB distance that still counts (0..441)")
      ->check(tec::cli::non_negative())->capture_default_str();
  app.add_option("--soft", o.color_sigma, "--color: soft weights exp(-d^2/2 SIGMA^2) of the RGB distance instead")
      ->check(tec::cli::positive())->type_name("SIGMA");
  app.add_option("--ortho", ortho, "--image camera: orthographic, looking along DX,DY,DZ")->delimiter('|')->type_name("DX,DY,DZ");
  app.add_option("--image-width", image_width, "--ortho: metres the image's width spans")->check(tec::cli::positive());
  app.add_option("--image-center", image_center, "--ortho: a point on the line through the image centre (default: the centroid)")
      ->type_name("X,Y,Z");
  app.add_option("--up", up, "--ortho: the image's up direction")->capture_default_str()->type_name("X,Y,Z");
  app.add_option("--pinhole", pinhole, "--image camera: pinhole intrinsics in pixels (OpenCV convention)")
      ->delimiter('|')->type_name("FX,FY,CX,CY");
  app.add_option("--pose", pose, "--pinhole: camera-to-world transform, 12 or 16 numbers row-major (default identity)")
      ->type_name("R11,...");
  app.add_option("--radius", o.radius, "--measured: how far a captured point may lie from a reference point (default 2h)")
      ->check(tec::cli::positive());
  app.add_option("--voxel", o.measured_voxel, "--measured: voxel-average the capture first, as the reference was (m)")
      ->check(tec::cli::positive());
  app.add_option("--ply", ply, "Also write the cloud with scalar_target, coloured grey to red, as PLY")->type_name("FILE");
  app.add_flag("--ascii", ascii, "Text PLY for --ply");
  tool.watch_output(ply);
  return tool.run(argc, argv, [&] {
    if (input.empty()) tec::fail(tec::Exit::usage, "", "no input: give the cloud as INPUT or --reference FILE");
    if (combine == "max") o.how = tec::target::Combine::max;
    else if (combine != "sum") tec::fail(tec::Exit::usage, "", "--combine must be sum or max, not '" + combine + "'");
    // The sources in the order given.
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
    if (o.sources.empty()) tec::fail(tec::Exit::usage, "", "no target source given (e.g. --red-full, --field NAME, --disk X,Y,Z,R)");
    if (!ortho.empty()) {
      const std::vector<double> d = tec::target::parse_numbers(ortho.back(), 3, "--ortho");
      const std::vector<double> u = tec::target::parse_numbers(up, 3, "--up");
      tec::target::Orthographic cam;
      cam.direction = {d[0], d[1], d[2]};
      cam.up = {u[0], u[1], u[2]};
      if (cam.direction.norm() == 0) tec::fail(tec::Exit::usage, "", "--ortho: the direction is zero");
      if (!(image_width > 0)) tec::fail(tec::Exit::usage, "", "--ortho needs --image-width (metres)");
      cam.width = image_width;
      o.ortho = cam;
    }
    if (!pinhole.empty()) {
      const std::vector<double> k = tec::target::parse_numbers(pinhole.back(), 4, "--pinhole");
      tec::target::Pinhole cam;
      cam.fx = k[0], cam.fy = k[1], cam.cx = k[2], cam.cy = k[3];
      if (!pose.empty()) {
        const std::size_t count = std::size_t(std::count(pose.begin(), pose.end(), ',')) + 1;
        const std::vector<double> t = tec::target::parse_numbers(pose, count == 16 ? 16 : 12, "--pose");
        Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 4; ++c) m(r, c) = t[std::size_t(4 * r + c)];
        const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
        if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0)
          tec::fail(tec::Exit::usage, "", "--pose: the rotation part is not a rotation");
        cam.camera_to_world.matrix() = m;
      }
      o.pinhole = cam;
    }
    tec::io::require_h5_name(output, tool.name());
    tec::io::AtomicOutput out(output);
    tec::io::PlySideOutput ply_out(ply);
    tec::io::DerivedH5 derived(input, out);
    const tec::Cloud& c = derived.cloud();
    if (o.ortho) {
      if (image_center.empty()) {
        o.ortho->center = c.points.colwise().mean().transpose();
      } else {
        const std::vector<double> v = tec::target::parse_numbers(image_center, 3, "--image-center");
        o.ortho->center = {v[0], v[1], v[2]};
      }
    }
    tool.mark("read");
    const std::string name = tec::display_input(input);
    const tec::target::Built b = tec::with_file(name, [&] {
      return tec::target::build_target(c, derived.from_hdf5() ? &derived.file() : nullptr, o, name);
    });
    tool.mark("target");
    tec::target::write_target(derived.file(), b.p, b.raw, b.description);
    if (ply_out) {
      tec::Cloud v = view(c, b.p);
      tool.stamp(v);
      ply_out.write(v, ascii);
    }
    derived.commit(tool.history_line(), tool.provenance());
    if (ply_out) ply_out.commit();
    tool.mark("write");
    auto& s = tool.summary();
    s["output"] = output;
    s["points"] = c.size();
    s["h"] = b.h;
    s["sources"] = b.report;
    s["selected"] = Eigen::Index((b.p.array() > 0).count());
    s["mass"] = b.raw.sum();
    s["max_p"] = b.p.maxCoeff();
  });
}
