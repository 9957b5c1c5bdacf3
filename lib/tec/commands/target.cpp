#include "tec/commands/target.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "tec/commands/context.hpp"
#include "tec/core/strings.hpp"
#include "tec/commands/units.hpp"
#include "tec/core/error.hpp"
#include "tec/core/lengths.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/derive.hpp"
#include "tec/target/target_h5.hpp"

namespace tec::commands {
using namespace target;

namespace {

// Grey where there is nothing to cover, to full red at the largest value.
Cloud view(Cloud c, const Eigen::VectorXd& p) {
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

Eigen::Vector3d vec3(const std::string& spec, const std::string& option) {
  const std::vector<double> v = parse_numbers(spec, 3, option);
  return {v[0], v[1], v[2]};
}

Orthographic orthographic(const TargetCommand& c) {
  Orthographic cam;
  cam.direction = vec3(c.ortho.back(), "--ortho");
  cam.up = vec3(c.up, "--up");
  if (cam.direction.norm() == 0) fail(Exit::usage, "", "--ortho: the direction is zero");
  if (!(c.image_width > 0)) fail(Exit::usage, "", "--ortho needs --image-width (metres)");
  cam.width = c.image_width;
  return cam;
}

Pinhole pinhole(const TargetCommand& c) {
  const std::vector<double> k = parse_numbers(c.pinhole.back(), 4, "--pinhole");
  Pinhole cam;
  cam.fx = k[0], cam.fy = k[1], cam.cx = k[2], cam.cy = k[3];
  if (c.pose.empty()) return cam;
  const std::size_t count = std::size_t(std::count(c.pose.begin(), c.pose.end(), ',')) + 1;
  const std::vector<double> t = parse_numbers(c.pose, count == 16 ? 16 : 12, "--pose");
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 4; ++col) m(r, col) = t[std::size_t(4 * r + col)];
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0)
    fail(Exit::usage, "", "--pose: the rotation part is not a rotation");
  cam.camera_to_world.matrix() = m;
  return cam;
}

// The lengths a target takes, against the cloud (tec-formats(5), LENGTHS): a disk's radius and a
// Gaussian's sigma as footprints, their centres on the surface, the closed loop's radius and voxel.
std::vector<std::string> check_lengths(const TargetCommand& c, const Points& points, double h, const std::string& name) {
  std::vector<std::string> warnings;
  const CloudScale scale{h, extent(points)};
  with_file(name, [&] {
    for (const Source& src : c.o.sources) {
      if (src.kind != "disk" && src.kind != "gaussian") continue;
      const std::string option = "--" + src.kind;
      const std::vector<double> v = parse_numbers(src.value, 4, option);
      check_length(option + (src.kind == "disk" ? " radius" : " sigma"), v[3], scale, kFootprintLength, warnings);
      const Eigen::RowVector3d at(v[0], v[1], v[2]);
      const double off = points.rows() > 0 ? std::sqrt((points.rowwise() - at).rowwise().squaredNorm().minCoeff()) : 0.0;
      // Off by more than a few spacings or a quarter of its own size, it is not on this surface.
      check_position(option + " centre", off, std::max(3 * h, 0.25 * v[3]), scale, "measured from there", warnings);
    }
    check_length("--radius", c.o.radius, scale, kFootprintLength, warnings);
    check_length("--voxel", c.o.measured_voxel, scale, kVoxelLength, warnings);
  });
  return warnings;
}

}  // namespace

void run_target_command(TargetCommand& c, RunContext& ctx) {
  BuildOptions& o = c.o;
  if (c.input.empty()) fail(Exit::usage, "", "no input: give the cloud as INPUT or --reference FILE");
  if (c.combine == "max") o.how = Combine::max;
  else if (c.combine != "sum") fail(Exit::usage, "", "--combine must be sum or max, not '" + c.combine + "'");
  if (o.sources.empty()) fail(Exit::usage, "", "no target source given (e.g. --red-full, --field NAME, --disk X,Y,Z,R)");
  if (!c.ortho.empty()) o.ortho = orthographic(c);
  if (!c.pinhole.empty()) o.pinhole = pinhole(c);
  io::require_h5_name(c.output, ctx.name());
  io::AtomicOutput out(c.output);
  io::PlySideOutput ply_out(c.ply);
  io::DerivedH5 derived(c.input, out);
  const Cloud& cloud = derived.cloud();
  if (o.ortho)
    o.ortho->center = c.image_center.empty() ? Eigen::Vector3d(cloud.points.colwise().mean().transpose())
                                             : vec3(c.image_center, "--image-center");
  ctx.mark("read");
  const std::string name = display_input(c.input);
  const Built b = with_file(name, [&] { return build_target(cloud, derived.from_hdf5() ? &derived.file() : nullptr, o, name); });
  ctx.mark("target");
  const std::vector<std::string> warnings = check_lengths(c, cloud.points, b.h, name);
  ctx.warn(name, warnings);
  write_target(derived.file(), b.p, b.raw, b.description);
  if (b.reach.applied) {
    derived.file().set_attr("/target", "reach_left_out", b.reach.left_out);
    derived.file().set_attr("/target", "epsilon_achievable", b.reach.epsilon_achievable);
  }
  if (ply_out) {
    Cloud v = view(cloud, b.p);
    ctx.stamp(v);
    ply_out.write(v, c.ascii);
  }
  ctx.commit(c.output, derived, &ply_out);
  auto& s = ctx.summary();
  s["points"] = cloud.size();
  s["h"] = b.h;
  s["sources"] = b.report;
  s["selected"] = Eigen::Index((b.p.array() > 0).count());
  s["mass"] = b.raw.sum();
  s["max_p"] = b.p.maxCoeff();
  s["warnings"] = warnings;
  if (b.reach.applied)
    s["reach"] = {{"file", o.reach}, {"reachable", b.reach.reachable}, {"target_mass_left_out", b.reach.left_out},
                  {"epsilon_achievable", b.reach.epsilon_achievable}};
  ctx.done(display_output(c.output) + ": a target on " + std::to_string(s["selected"].get<Eigen::Index>()) + " of " +
           std::to_string(cloud.size()) + " points" +
           (b.reach.applied ? " (" + format_significant(100 * b.reach.left_out, 3) + " % of its mass out of reach left out)" : ""));
}

}  // namespace tec::commands
