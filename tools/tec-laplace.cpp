// tec-laplace: the robust Laplacian (C, M) of a point cloud or mesh, written to HDF5.
#include "tec/cli/progress.hpp"
#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/geometry/filters.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/laplace/laplace_h5.hpp"
#include "tec/spectral/eigs_h5.hpp"

namespace {

tec::Cloud preprocess(tec::Cloud c, double voxel, bool dedupe, bool drop_nonfinite, const std::vector<double>& sor,
                      nlohmann::json& s) {
  std::size_t removed = 0;
  s["input_points"] = c.size();
  if (drop_nonfinite) {
    c = tec::remove_nonfinite(c, removed);
    s["removed_nonfinite"] = removed;
  }
  if (voxel > 0) {
    const auto before = c.size();
    c = tec::voxel_average(c, voxel);
    s["voxel"] = voxel;
    s["voxel_points"] = c.size();
    s["voxel_merged"] = before - c.size();
  }
  if (dedupe) {
    c = tec::remove_duplicates(c, removed);
    s["removed_duplicates"] = removed;
  }
  if (!sor.empty()) {
    if (sor[0] >= double(c.size()))
      tec::fail(tec::Exit::usage, "", "--sor: K must be smaller than the number of points (" + std::to_string(c.size()) + ")");
    c = tec::remove_statistical_outliers(c, int(sor[0]), sor[1], removed);
    s["removed_outliers"] = removed;
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-laplace", "The robust Laplacian (weak Laplacian C, lumped mass M) of a point cloud or mesh");
  std::string input, output, ply, compat = "none", mesh = "tufted";
  tec::laplace::Options o;
  double voxel = 0;
  bool dedupe = false, drop_nonfinite = false, as_cloud = false, ascii = false;
  std::vector<double> sor;
  int eigs = 0;
  auto& app = tool.app();
  app.add_option("input", input, "Cloud or mesh (PLY, HDF5, PCD, XYZ/CSV, OBJ, STL, OFF, glTF; '-' = stdin)")
      ->required()->type_name("FILE");
  tool.add_output(output, "HDF5 output: points used, colours, fields, /laplacian ('-' = stdout)");
  app.add_option("-k,--neighbors", o.n_neighbors, "Neighbours per point for the local triangulations")
      ->check(CLI::Range(2, 1000))->capture_default_str();
  app.add_option("--mollify", o.mollify_factor, "Intrinsic mollification, relative to the mean edge length")
      ->check(tec::cli::non_negative())->capture_default_str();
  app.add_option("--compat", compat, "none (corrected, default) | robust_laplacian (the reference, flaws included)")
      ->capture_default_str();
  app.add_option("--mesh", mesh, "For inputs with faces: tufted (robust, default) | cotan (plain)")->capture_default_str();
  app.add_flag("--as-cloud", as_cloud, "Ignore an input's faces: treat its vertices as a point cloud");
  app.add_option("--voxel", voxel, "First average the points per voxel of this edge (m), as the paper does (3 mm)")
      ->check(tec::cli::non_negative());
  app.add_flag("--dedupe", dedupe, "Remove exact duplicate points (otherwise they stay, decoupled)");
  app.add_flag("--drop-nonfinite", drop_nonfinite, "Remove points with NaN/Inf coordinates instead of failing");
  app.add_option("--sor", sor, "Statistical outlier removal: K neighbours, STD ratio (e.g. 20,2)")
      ->expected(2)->delimiter(',')->type_name("K,STD");
  app.add_option("--ply", ply, "Also write the cloud used, with scalar_boundary and scalar_unreferenced, as PLY")
      ->type_name("FILE");
  app.add_flag("--ascii", ascii, "Text PLY for --ply");
  app.add_option("--eigs", eigs, "Also compute the first K eigenpairs into /eigs (as tec-eigs -k K)")
      ->check(CLI::NonNegativeNumber)->type_name("K");
  tool.watch_output(ply);
  return tool.run(argc, argv, [&] {
    if (compat == "robust_laplacian") o.compat = tec::laplace::Compat::robust_laplacian;
    else if (compat != "none") tec::fail(tec::Exit::usage, "", "--compat must be none or robust_laplacian, not '" + compat + "'");
    if (mesh != "tufted" && mesh != "cotan") tec::fail(tec::Exit::usage, "", "--mesh must be tufted or cotan, not '" + mesh + "'");
    if (!sor.empty() && !(sor[0] >= 1 && sor[1] > 0)) tec::fail(tec::Exit::usage, "", "--sor needs K >= 1 and STD > 0");
    // HDF5 out, PLY out: a name that says otherwise is a mistake worth stopping for.
    tec::io::require_h5_name(output, tool.name());
    tec::cli::Progress progress(tool.interactive(), "tec-laplace", 3);
    // Outputs first: an unwritable destination fails before minutes of work.
    tec::io::AtomicOutput out(output);
    tec::io::PlySideOutput ply_out(ply);
    tec::io::ReadOptions ro;
    ro.allow_nonfinite = drop_nonfinite;
    auto& s = tool.summary();
    tec::Cloud c = tec::io::read_cloud(input, ro);
    const bool is_mesh = c.has_faces() && !as_cloud;
    if (is_mesh && (voxel > 0 || dedupe || !sor.empty() || drop_nonfinite))
      tec::fail(tec::Exit::usage, tec::display_input(input),
                "is a mesh: --voxel, --dedupe, --sor and --drop-nonfinite need --as-cloud");
    tool.mark("read");
    c = preprocess(std::move(c), voxel, dedupe, drop_nonfinite, sor, s);
    if (!is_mesh) c.faces.resize(0, 3);
    tool.mark("preprocess");
    progress.update(1);
    const std::string name = tec::display_input(input);
    const tec::laplace::Result r = tec::with_file(name, [&] {
      return !is_mesh          ? tec::laplace::point_cloud_laplacian(c.points, o)
             : mesh == "cotan" ? tec::laplace::cotan_laplacian(c.points, c.faces)
                               : tec::laplace::mesh_laplacian(c.points, c.faces, o);
    });
    tec::laplace::Description d;
    d.method = !is_mesh ? "robust_point_cloud" : mesh == "cotan" ? "cotan_mesh" : "tufted_mesh";
    d.options = o;
    tool.mark("laplacian");
    d.h = tec::laplace::neighbor_spacing(c.points);
    tool.mark("spacing");
    tec::spectral::Eigenpairs e;
    if (eigs > 0) {
      tec::spectral::EigsOptions eo;
      eo.k = eigs;
      e = tec::with_file(name, [&] { return tec::spectral::smallest_eigenpairs(r.op.C, r.op.M, eo); });
      tool.mark("eigs");
      s["eigs"] = {{"k", e.values.size()}, {"zero_eigenvalues", e.zero_count}, {"max_residual", e.residuals.maxCoeff()},
                   {"method", e.method}};
    }
    progress.update(2);
    tool.stamp(c);
    tec::io::write_h5(out, [&](tec::h5::File& f) {
      tec::io::write_cloud_h5(f, c);
      tec::laplace::write_laplacian(f, r, d);
      if (eigs > 0) tec::spectral::write_eigs(f, e);
    });
    if (ply_out) {
      tec::Cloud v = c;
      Eigen::VectorXd b(c.size()), u(c.size());
      for (Eigen::Index i = 0; i < c.size(); ++i) {
        b[i] = r.boundary.empty() ? 0.0 : r.boundary[std::size_t(i)];
        u[i] = r.op.unreferenced[std::size_t(i)];
      }
      v.set_field("boundary", b);
      v.set_field("unreferenced", u);
      ply_out.write(v, ascii);
    }
    out.commit();
    if (ply_out) ply_out.commit();
    tool.mark("write");
    progress.update(3);
    s["output"] = output;
    s["points"] = c.size();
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
    s["stages_s"] = {{"reorder", r.seconds.reorder}, {"knn", r.seconds.knn},     {"normals", r.seconds.normals},
                     {"fans", r.seconds.fans},       {"cover", r.seconds.cover}, {"flips", r.seconds.flips},
                     {"assembly", r.seconds.assembly}};
  });
}
