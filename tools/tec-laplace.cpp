// tec-laplace: the robust Laplacian (C, M) of a point cloud or mesh, written to HDF5. The
// options are declared here; what they do is tec::commands::run_laplace_command
// (lib/tec/commands/laplace).
#include "tec/cli/tool.hpp"
#include "tec/commands/laplace.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-laplace", "The robust Laplacian (weak Laplacian C, lumped mass M) of a point cloud or mesh");
  tec::commands::LaplaceCommand c;
  tec::laplace::Options& o = c.o;
  auto& app = tool.app();
  app.add_option("input", c.input, "Cloud or mesh (PLY, HDF5, PCD, XYZ/CSV, OBJ, STL, OFF, glTF; '-' = stdin)")
      ->required()->type_name("FILE");
  tool.add_output(c.output, "HDF5 output: points used, colours, fields, /laplacian ('-' = stdout)");
  app.add_option("-k,--neighbors", o.n_neighbors, "Neighbours per point for the local triangulations")
      ->check(tec::cli::within(2, 1000))->capture_default_str();
  app.add_option("--mollify", o.mollify_factor, "Intrinsic mollification, relative to the mean edge length")
      ->check(tec::cli::non_negative())->capture_default_str();
  app.add_option("--compat", c.compat, "none (corrected, default) | robust_laplacian (the reference, flaws included)")
      ->capture_default_str();
  app.add_option("--mesh", c.mesh, "For inputs with faces: tufted (robust, default) | cotan (plain)")->capture_default_str();
  app.add_flag("--as-cloud", c.as_cloud, "Ignore an input's faces: treat its vertices as a point cloud");
  app.add_option("--scale", c.scale, "Multiply the coordinates by this first (0.001: a capture in millimetres; tec's lengths are metres)")
      ->check(tec::cli::positive())->capture_default_str();
  app.add_option("--voxel", c.voxel, "First average the points per voxel of this edge, in metres (the paper's 3 mm: 0.003)")
      ->check(tec::cli::non_negative());
  app.add_flag("--dedupe", c.dedupe, "Remove exact duplicate points (otherwise they stay, decoupled)");
  app.add_flag("--drop-nonfinite", c.drop_nonfinite, "Remove points with NaN/Inf coordinates instead of failing");
  app.add_option("--sor", c.sor, "Statistical outlier removal: K neighbours, STD ratio (e.g. 20,2)")
      ->expected(2)->delimiter(',')->type_name("K,STD");
  app.add_option("--ply", c.ply, "Also write the cloud used, with scalar_boundary and scalar_unreferenced, as PLY")
      ->type_name("FILE");
  app.add_flag("--ascii", c.ascii, "Text PLY for --ply");
  app.add_option("--tool-radius", c.tool_radius, "Report the pieces a tool of this radius r_a (m) sees (default 5 h, tec-cover's r_a)")
      ->check(tec::cli::positive());
  app.add_option("--eigs", c.eigs, "Also compute the first K eigenpairs into /eigs (as tec-eigs -k K)")
      ->check(CLI::NonNegativeNumber)->type_name("K");
  tool.watch_output(c.ply);
  return tool.run(argc, argv, [&] { tec::commands::run_laplace_command(c, tool); });
}
