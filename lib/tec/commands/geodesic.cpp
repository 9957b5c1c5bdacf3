#include "tec/commands/geodesic.hpp"

#include <algorithm>
#include <memory>
#include <cmath>

#include <nlohmann/json.hpp>

#include "tec/commands/context.hpp"
#include "tec/commands/progress.hpp"
#include "tec/core/error.hpp"
#include "tec/core/lengths.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/target/build.hpp"

namespace tec::commands {

namespace {

// The source points: the nearest to each --from, each --from-index, and every point whose
// --from-field is positive; sorted, each once.
std::vector<std::uint32_t> sources_of(const GeodesicCommand& c, const Cloud& cloud, const std::string& name) {
  std::vector<std::uint32_t> s;
  for (const std::string& spec : c.from) {
    const std::vector<double> v = target::parse_numbers(spec, 3, "--from");
    Eigen::Index best = 0;
    (cloud.points.rowwise() - Eigen::RowVector3d(v[0], v[1], v[2])).rowwise().squaredNorm().minCoeff(&best);
    s.push_back(std::uint32_t(best));
  }
  for (long i : c.from_index) {
    if (i < 0 || i >= long(cloud.size()))
      fail(Exit::usage, name, "--from-index " + std::to_string(i) + ": the cloud has " + std::to_string(cloud.size()) + " points");
    s.push_back(std::uint32_t(i));
  }
  if (!c.from_field.empty()) {
    const Field* f = cloud.field(c.from_field);
    if (!f) fail(Exit::usage, name, "has no field '" + c.from_field + "' (--from-field)");
    for (Eigen::Index i = 0; i < f->values.size(); ++i)
      if (f->values[i] > 0) s.push_back(std::uint32_t(i));
  }
  if (s.empty()) fail(Exit::usage, name, "no source: give --from X,Y,Z, --from-index I or --from-field NAME (with a positive value somewhere)");
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

}  // namespace

void run_geodesic_command(const GeodesicCommand& c, RunContext& ctx) {
  if (!(c.go.time_factor > 0 && std::isfinite(c.go.time_factor))) fail(Exit::usage, "", "--time-factor must be positive");
  if (c.mesh != "tufted" && c.mesh != "cotan") fail(Exit::usage, "", "--mesh must be tufted or cotan, not '" + c.mesh + "'");
  const std::string name = display_input(c.input);
  Progress progress = ctx.progress();
  progress.stage("read");
  Cloud cloud = io::read_cloud(c.input);
  ctx.mark("read");
  const std::vector<std::uint32_t> sources = sources_of(c, cloud, name);
  const bool is_mesh = cloud.has_faces() && !c.as_cloud;
  progress.stage("laplacian");
  laplace::Options lo = c.lo;
  lo.keep_faces = true;
  const laplace::Result lap = with_file(name, [&] {
    if (!is_mesh) return laplace::point_cloud_laplacian(cloud.points, lo);
    if (c.mesh == "cotan") fail(Exit::usage, name, "--mesh cotan has no intrinsic triangulation: use tufted");
    return laplace::mesh_laplacian(cloud.points, cloud.faces, lo);
  });
  ctx.mark("laplacian");
  progress.stage("factorize");
  const auto heat = with_file(name, [&] { return std::make_unique<geodesic::HeatMethod>(cloud.points, lap, c.go); });
  ctx.mark("factorize");
  progress.stage("solve");
  const Eigen::VectorXd d = heat->distance(sources);
  ctx.mark("solve");
  cloud.set_field("geodesic_distance", d);
  ctx.stamp(cloud);
  io::WriteOptions wo;
  wo.ascii = c.ascii;
  io::write_cloud(c.output, cloud, wo);
  ctx.mark("write");
  long unreachable = 0;
  double farthest = 0;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (std::isfinite(d[i])) farthest = std::max(farthest, d[i]);
    else ++unreachable;
  }
  auto& s = ctx.summary();
  s["output"] = c.output;
  s["points"] = cloud.size();
  s["sources"] = sources.size();
  s["t"] = heat->t();
  s["time_factor"] = c.go.time_factor;
  s["farthest"] = farthest;
  s["out_of_reach"] = unreachable;
  s["method"] = is_mesh ? "tufted_mesh" : "robust_point_cloud";
  s["factorize_s"] = heat->factorize_seconds();
  ctx.done(display_output(c.output) + ": distance from " + std::to_string(sources.size()) + (sources.size() == 1 ? " point" : " points") +
           " to " + std::to_string(cloud.size()) + ", farthest " + metres_text(farthest) +
           (unreachable > 0 ? ", " + std::to_string(unreachable) + " out of reach (another piece)" : ""));
}

}  // namespace tec::commands
