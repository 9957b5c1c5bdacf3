// tec-eigs: the first k generalized eigenpairs C φ = λ M φ of a file's Laplacian.
#include "tec/cli/progress.hpp"
#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/derive.hpp"
#include "tec/laplace/laplace_h5.hpp"
#include "tec/spectral/eigs_h5.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-eigs", "The first k eigenpairs of a file's Laplacian (C phi = lambda M phi)");
  std::string input, output;
  tec::spectral::EigsOptions o;
  bool float32 = false;
  auto& app = tool.app();
  app.add_option("input", input, "HDF5 with /laplacian (from tec-laplace; '-' = stdin)")->required()->type_name("FILE");
  tool.add_output(output, "HDF5 output: everything the input holds, plus /eigs ('-' = stdout)");
  app.add_option("-k,--eigenpairs", o.k, "Number of eigenpairs (the paper's n_M)")->check(tec::cli::positive())->capture_default_str();
  app.add_flag("--float32", float32, "Store the eigenvectors as float32 (half the size; values stay float64)");
  app.add_option("--ncv", o.ncv, "Lanczos basis size (0: automatic)")->check(tec::cli::non_negative())->capture_default_str();
  app.add_option("--tolerance", o.tolerance, "Relative convergence tolerance")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--max-restarts", o.max_restarts, "Lanczos restarts before giving up")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--dense-below", o.dense_below, "Use the dense solver at or below this many points")
      ->check(tec::cli::non_negative())->capture_default_str();
  std::string reorth = "partial";
  app.add_option("--reorthogonalize", reorth,
                 "Lanczos reorthogonalization: partial (against the whole basis only when the estimated loss of "
                 "orthogonality nears sqrt(eps)) or full (every step)")
      ->check(CLI::IsMember({"partial", "full"}))
      ->capture_default_str();
  return tool.run(argc, argv, [&] {
    o.partial_reorthogonalization = reorth == "partial";
    tec::io::require_h5_name(output, tool.name());
    tec::cli::Progress progress = tool.progress();
    progress.stage("read");
    tec::io::AtomicOutput out(output);
    // The output is the input plus /eigs.
    tec::io::DerivedH5 derived(input, out, true);
    const tec::laplace::Stored lap = tec::laplace::read_laplacian(derived.file());  // errors name the input
    tool.mark("read");
    o.progress = progress.sink();
    const tec::spectral::Eigenpairs e =
        tec::with_file(tec::display_input(input), [&] { return tec::spectral::smallest_eigenpairs(lap.C, lap.M, o); });
    tool.mark("eigs");
    progress.stage("write");
    tec::spectral::write_eigs(derived.file(), e, float32 ? tec::h5::Store::f4 : tec::h5::Store::f8);
    derived.commit(tool.history_line(), tool.provenance());
    tool.mark("write");
    auto& s = tool.summary();
    s["output"] = output;
    s["points"] = lap.M.size();
    s["k"] = e.values.size();
    s["method"] = e.method;
    s["sigma"] = e.sigma;
    s["zero_eigenvalues"] = e.zero_count;
    s["max_residual"] = e.residuals.maxCoeff();
    s["solves"] = e.solves;
    s["restarts"] = e.restarts;
    s["full_reorthogonalizations"] = e.full_passes;
    s["stages_s"] = {{"factorization", e.seconds_factor}, {"solves", e.seconds_solve}, {"inertia", e.seconds_inertia},
                     {"lanczos_other", e.seconds_total - e.seconds_factor - e.seconds_solve - e.seconds_inertia}};
    s["first_eigenvalues"] = std::vector<double>(e.values.data(), e.values.data() + std::min<Eigen::Index>(e.values.size(), 10));
    s["largest_eigenvalue"] = e.values[e.values.size() - 1];
  });
}
