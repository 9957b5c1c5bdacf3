// tec-eigs: the first k generalized eigenpairs C φ = λ M φ of a file's Laplacian. The options
// are declared here; what they do is tec::commands::run_eigs_command (lib/tec/commands/eigs).
#include "tec/cli/tool.hpp"
#include "tec/commands/eigs.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-eigs", "The first k eigenpairs of a file's Laplacian (C phi = lambda M phi)");
  tec::commands::EigsCommand c;
  tec::spectral::EigsOptions& o = c.o;
  auto& app = tool.app();
  app.add_option("input", c.input, "HDF5 with /laplacian (from tec-laplace; '-' = stdin)")->required()->type_name("FILE");
  tool.add_output(c.output, "HDF5 output: everything the input holds, plus /eigs ('-' = stdout)");
  app.add_option("-k,--eigenpairs", o.k, "Number of eigenpairs (the paper's n_M)")->check(tec::cli::positive())->capture_default_str();
  app.add_flag("--float32", c.float32, "Store the eigenvectors as float32 (half the size; values stay float64)");
  app.add_option("--ncv", o.ncv, "Lanczos basis size (0: automatic)")->check(tec::cli::non_negative())->capture_default_str();
  app.add_option("--tolerance", o.tolerance, "Relative convergence tolerance")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--max-restarts", o.max_restarts, "Lanczos restarts before giving up")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--dense-below", o.dense_below, "Use the dense solver at or below this many points")
      ->check(tec::cli::non_negative())->capture_default_str();
  app.add_option("--block", o.block,
                 "Vectors per block of the block Krylov-Schur solver (0: single-vector Lanczos; -1: 8 from 10,000 points "
                 "and 200 pairs, else 0)")
      ->check(CLI::Range(-1, 64))
      ->capture_default_str();
  app.add_option("--reorthogonalize", c.reorth,
                 "Lanczos reorthogonalization: partial (against the whole basis only when the estimated loss of "
                 "orthogonality nears sqrt(eps)) or full (every step)")
      ->check(CLI::IsMember({"partial", "full"}))
      ->capture_default_str();
  return tool.run(argc, argv, [&] { tec::commands::run_eigs_command(c, tool); });
}
