#include "tec/commands/laplace.hpp"

#include <iostream>

#include <nlohmann/json.hpp>

#include "tec/commands/progress.hpp"
#include "tec/commands/context.hpp"
#include "tec/commands/units.hpp"
#include "tec/core/error.hpp"
#include "tec/geometry/sample_faces.hpp"
#include "tec/core/lengths.hpp"
#include "tec/core/strings.hpp"
#include "tec/geometry/pieces.hpp"
#include "tec/info/info.hpp"
#include "tec/geometry/filters.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/laplace/laplace_h5.hpp"
#include "tec/spectral/eigs_h5.hpp"

namespace tec::commands {
using namespace laplace;

namespace {

// Coverage counts points: vertices crowded in places (fans of slivers) make a footprint there
// count for many times its area. Why 100: the box and stepped block graded 6:1 and 8:1 (22 and
// 38) cover as clouds do (bench/crease_study.py); the can's caps of fans (244) did not.
std::string crowded_mesh_warning(const Cloud& mesh) {
  const double spread = geometry::vertex_area_spread(mesh);
  if (!(spread > 100)) return "";
  return "vertex areas vary " + format_significant(spread, 3) +
         ":1 (99th to 1st percentile): coverage counts points, so give tec-cover an even cloud (tec-convert --sample-faces SPACING)";
}

Cloud preprocess(Cloud c, const LaplaceCommand& o, nlohmann::json& s, std::vector<std::string>& warnings) {
  std::size_t removed = 0;
  s["input_points"] = c.size();
  if (o.drop_nonfinite) {
    c = remove_nonfinite(c, removed);
    s["removed_nonfinite"] = removed;
  }
  if (o.voxel > 0) {
    const auto before = c.size();
    c = voxel_average(c, o.voxel);
    s["voxel"] = o.voxel;
    s["voxel_points"] = c.size();
    s["voxel_merged"] = before - c.size();
    // A voxel below the spacing merges nothing: the other side of a length typed in the wrong unit.
    if (c.size() == before && before > 1)
      warnings.push_back("--voxel " + metres_text(o.voxel) + " merged no two points: they lie farther apart than that");
  }
  if (o.dedupe) {
    c = remove_duplicates(c, removed);
    s["removed_duplicates"] = removed;
  }
  if (!o.sor.empty()) {
    if (o.sor[0] >= double(c.size()))
      fail(Exit::usage, "", "--sor: K must be smaller than the number of points (" + std::to_string(c.size()) + ")");
    c = remove_statistical_outliers(c, int(o.sor[0]), o.sor[1], removed);
    s["removed_outliers"] = removed;
  }
  return c;
}

// A voxel typed in millimetres (--voxel 3) leaves a handful of points: said in metres, and
// before the work when it would leave one. Returns that warning, for the message of a cloud
// preprocessed to too few points.
std::string preprocess_checked(Cloud& cloud, const LaplaceCommand& c, const std::string& name, double span, nlohmann::json& s,
                               std::vector<std::string>& warnings) {
  with_file(name, [&] { check_length("--voxel", c.voxel, {0, span}, kVoxelLength, warnings); });
  const std::string voxel_warning = warnings.empty() ? "" : warnings.back();
  cloud = preprocess(std::move(cloud), c, s, warnings);
  return voxel_warning;
}

void check(const LaplaceCommand& c, Options& o) {
  if (c.compat == "robust_laplacian") o.compat = Compat::robust_laplacian;
  else if (c.compat != "none") fail(Exit::usage, "", "--compat must be none or robust_laplacian, not '" + c.compat + "'");
  if (c.mesh != "tufted" && c.mesh != "cotan") fail(Exit::usage, "", "--mesh must be tufted or cotan, not '" + c.mesh + "'");
  if (!c.sor.empty() && !(c.sor[0] >= 1 && c.sor[1] > 0)) fail(Exit::usage, "", "--sor needs K >= 1 and STD > 0");
}

// The optional --ply view: the cloud with where the boundary and the unreferenced points are.
Cloud boundary_view(const Cloud& cloud, const Result& r) {
  Cloud v = cloud;
  Eigen::VectorXd b(cloud.size()), u(cloud.size());
  for (Eigen::Index i = 0; i < cloud.size(); ++i) {
    b[i] = r.boundary.empty() ? 0.0 : r.boundary[std::size_t(i)];
    u[i] = r.op.unreferenced[std::size_t(i)];
  }
  v.set_field("boundary", b);
  v.set_field("unreferenced", u);
  return v;
}

void summarize(const Cloud& cloud, const Result& r, const Description& d, double span, nlohmann::json& s) {
  s["points"] = cloud.size();
  s["extent"] = span;
  s["method"] = d.method;
  s["h"] = d.h;
  s["nnz_C"] = r.op.C.nonZeros();
  s["trace_C"] = r.op.C.diagonal().sum();
  s["sum_M"] = r.op.M.sum();
  s["triangles"] = r.soup.size();
  s["flips"] = r.op.stats.flips;
  s["mollify_epsilon"] = r.op.stats.mollify_epsilon;
  s["boundary_points"] = r.boundary_count;
  s["unreferenced_points"] = r.op.unreferenced_count;
  s["duplicates_decoupled"] = r.duplicates;
  s["components"] = r.op.components;
  if (d.method != "cotan_mesh") s["laplacian_threads"] = laplace::construction_threads(Eigen::Index(cloud.size()));
  s["stages_s"] = {{"reorder", r.seconds.reorder}, {"knn", r.seconds.knn},     {"normals", r.seconds.normals},
                   {"fans", r.seconds.fans},       {"cover", r.seconds.cover}, {"flips", r.seconds.flips},
                   {"assembly", r.seconds.assembly}};
}

// --eigs K: the first K eigenpairs of the operator (none without it).
spectral::Eigenpairs eigenpairs(const LaplaceCommand& c, const Result& r, const std::string& name, Progress& progress, RunContext& ctx) {
  spectral::Eigenpairs e;
  if (c.eigs <= 0) return e;
  spectral::EigsOptions eo;
  eo.k = c.eigs;
  eo.progress = progress.sink("eigs");
  e = with_file(name, [&] { return spectral::smallest_eigenpairs(r.op.C, r.op.M, eo); });
  ctx.mark("eigs");
  ctx.summary()["eigs"] = {{"k", e.values.size()}, {"zero_eigenvalues", e.zero_count}, {"max_residual", e.residuals.maxCoeff()},
                           {"method", e.method}, {"block", e.block}};
  return e;
}

// The pieces a tool sees (tec-cover's default r_a unless --tool-radius), and the parts an
// agent slides within: what tec-cover will fly between.
void summarize_pieces(const Cloud& cloud, const Result& r, double tool, nlohmann::json& s) {
  const Field* painted = cloud.field("target");
  s["pieces"] = info::pieces_report(cloud.points, tool, painted ? &painted->values : nullptr);
  s["pieces"]["parts"] = graph_components(r.op.C, cloud.points, 2 * tool).count();
}

}  // namespace

void run_laplace_command(const LaplaceCommand& c, RunContext& ctx) {
  Options o = c.o;
  check(c, o);
  // HDF5 out, PLY out: a name that says otherwise is a mistake worth stopping for.
  io::require_h5_name(c.output, ctx.name());
  Progress progress = ctx.progress();
  // Outputs first: an unwritable destination fails before minutes of work.
  io::AtomicOutput out(c.output);
  io::PlySideOutput ply_out(c.ply);
  io::ReadOptions ro;
  ro.allow_nonfinite = c.drop_nonfinite;
  auto& s = ctx.summary();
  const std::string name = display_input(c.input);
  progress.stage("read");
  Cloud cloud = io::read_cloud(c.input, ro);
  const bool is_mesh = cloud.has_faces() && !c.as_cloud;
  if (is_mesh && (c.voxel > 0 || c.dedupe || !c.sor.empty() || c.drop_nonfinite))
    fail(Exit::usage, name, "is a mesh: --voxel, --dedupe, --sor and --drop-nonfinite need --as-cloud");
  if (c.scale != 1) cloud.points *= c.scale;
  s["scale"] = c.scale;
  ctx.mark("read");
  std::vector<std::string> warnings;
  const double span = extent(cloud.points);
  const auto input_points = cloud.size();
  progress.stage("preprocess");
  const std::string voxel_warning = preprocess_checked(cloud, c, name, span, s, warnings);
  if (!is_mesh) cloud.faces.resize(0, 3);
  const Eigen::Index needed = is_mesh ? 3 : Eigen::Index(o.n_neighbors) + 1;
  if (cloud.size() < needed && cloud.size() < input_points)
    fail(Exit::data, name,
         std::to_string(input_points) + " points became " + std::to_string(cloud.size()) + " after preprocessing, too few for -k " +
             std::to_string(o.n_neighbors) + " (need " + std::to_string(needed) + ")" +
             (voxel_warning.empty() ? "" : ": " + voxel_warning));
  ctx.warn(name, warnings);
  ctx.mark("preprocess");
  progress.stage("laplacian");
  o.progress = progress.sink("laplacian");
  const Result r = with_file(name, [&] {
    return !is_mesh            ? point_cloud_laplacian(cloud.points, o)
           : c.mesh == "cotan" ? cotan_laplacian(cloud.points, cloud.faces)
                               : mesh_laplacian(cloud.points, cloud.faces, o);
  });
  Description d;
  d.method = !is_mesh ? "robust_point_cloud" : c.mesh == "cotan" ? "cotan_mesh" : "tufted_mesh";
  d.options = o;
  ctx.mark("laplacian");
  progress.stage("spacing");
  d.h = neighbor_spacing(cloud.points);
  ctx.mark("spacing");
  if (std::string w = millimetre_cloud_warning({d.h, span}); !w.empty()) {
    ctx.warn(name, {w});
    warnings.push_back(w);
  }
  if (std::string w = is_mesh ? crowded_mesh_warning(cloud) : ""; !w.empty()) {
    ctx.warn(name, {w});
    warnings.push_back(w);
  }
  const spectral::Eigenpairs e = eigenpairs(c, r, name, progress, ctx);
  progress.stage("write");
  ctx.stamp(cloud);
  io::write_h5(out, [&](h5::File& f) {
    io::write_cloud_h5(f, cloud);
    write_laplacian(f, r, d);
    if (c.eigs > 0) spectral::write_eigs(f, e);
  });
  if (ply_out) ply_out.write(boundary_view(cloud, r), c.ascii);
  ctx.commit(c.output, out, &ply_out);
  s["warnings"] = warnings;
  summarize(cloud, r, d, span, s);
  const double tool = c.tool_radius > 0 ? c.tool_radius : 5 * d.h;
  summarize_pieces(cloud, r, tool, s);
  const int pieces = s["pieces"]["count"].get<int>();
  ctx.done(display_output(c.output) + ": " + std::to_string(cloud.size()) + " points, h " + metres_text(d.h) + ", " +
           std::to_string(r.op.components) + (r.op.components == 1 ? " component" : " components") + ", " +
           std::to_string(pieces) + (pieces == 1 ? " piece" : " pieces") + " for a tool of r_a " + metres_text(tool) +
           (c.eigs > 0 ? ", " + std::to_string(e.values.size()) + " eigenpairs" : ""));
}

}  // namespace tec::commands
