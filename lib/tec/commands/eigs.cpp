#include "tec/commands/eigs.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "tec/commands/progress.hpp"
#include "tec/commands/context.hpp"
#include "tec/core/strings.hpp"
#include "tec/core/error.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/derive.hpp"
#include "tec/laplace/laplace_h5.hpp"
#include "tec/spectral/eigs_h5.hpp"

namespace tec::commands {
using namespace spectral;

void run_eigs_command(EigsCommand& c, RunContext& ctx) {
  EigsOptions& o = c.o;
  o.partial_reorthogonalization = c.reorth == "partial";
  io::require_h5_name(c.output, ctx.name());
  Progress progress = ctx.progress();
  progress.stage("read");
  io::AtomicOutput out(c.output);
  // The output is the input plus /eigs.
  io::DerivedH5 derived(c.input, out, true);
  const laplace::Stored lap = laplace::read_laplacian(derived.file());  // errors name the input
  ctx.mark("read");
  o.progress = progress.sink();
  const Eigenpairs e = with_file(display_input(c.input), [&] { return smallest_eigenpairs(lap.C, lap.M, o); });
  ctx.mark("eigs");
  progress.stage("write");
  write_eigs(derived.file(), e, c.float32 ? h5::Store::f4 : h5::Store::f8);
  ctx.commit(c.output, derived);
  auto& s = ctx.summary();
  s["points"] = lap.M.size();
  s["k"] = e.values.size();
  s["method"] = e.method;
  s["block"] = e.block;
  s["basis_vectors"] = e.basis;
  s["pairs_computed"] = e.computed;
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
  ctx.done(display_output(c.output) + ": " + std::to_string(e.values.size()) + " eigenpairs of " + std::to_string(lap.M.size()) +
           " points, λ up to " + format_significant(e.values[e.values.size() - 1], 3) + ", largest residual " +
           format_significant(e.residuals.maxCoeff(), 2));
}

}  // namespace tec::commands
