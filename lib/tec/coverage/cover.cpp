#include "tec/coverage/cover.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "tec/core/error.hpp"
#include "tec/core/random.hpp"
#include "tec/core/strings.hpp"
#include "tec/coverage/cga.hpp"
#include "tec/coverage/poly.hpp"
#include "tec/coverage/smc.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/spectral/cholmod.hpp"

namespace tec::coverage {
namespace {

struct Local {
  std::vector<std::uint32_t> idx;
  std::vector<double> weight;  // footprint value per neighbour
};

void neighbours(const KdTree& tree, const Eigen::Vector3d& x, double radius, int min_count, Local& out,
                std::vector<std::pair<std::uint32_t, double>>& scratch, std::vector<double>& d2) {
  tree.radius(x, radius, scratch);
  out.idx.clear();
  if (int(scratch.size()) >= min_count) {
    for (const auto& [i, d] : scratch) out.idx.push_back(i);
  } else {
    tree.knn(x, std::size_t(min_count), out.idx, d2);
  }
}

// Tangent fit at x, the projection, the normal oriented consistently: with the cloud's
// normals where it has them, else with the agent's previous normal.
void locate(const Points& P, const Points* normals, const Local& nb, double radius, AgentState& a, bool first,
            TangentFit& fit) {
  // Centred on the neighbours, not the agent: an agent far off the surface must not spoil the
  // conditioning of the fit.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::uint32_t i : nb.idx) centroid += P.row(i).transpose();
  centroid /= double(nb.idx.size());
  fit = fit_tangent(P, nb.idx, centroid, radius);
  const Projected pr = project_onto(fit, a.x);
  Eigen::Vector3d n = pr.normal;
  if (normals && normals->rows() > 0) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::uint32_t i : nb.idx) mean += normals->row(i).transpose();
    if (n.dot(mean) < 0) n = -n;
  } else if (!first && n.dot(a.normal) < 0) {
    n = -n;
  }
  a.projected = pr.point;
  a.normal = n;
  a.fit_radius = fit.radius;
  a.neighbors = int(nb.idx.size());
}

// The captured surface ends where the agent lies outside its neighbours' convex hull in the
// tangent plane (a plate's rim, the side of a cup the camera did not see, a hole wider than
// the footprint): there the fits would extrapolate and an agent that overshot would wander
// off the cloud. The hull test: the neighbours' directions around the agent leave a gap wider
// than half a turn. The agent is then put on the segment between the two neighbours that
// bound the gap (inside the hull) and loses its velocity away from it. Returns whether it was
// outside; the caller locates it anew at the corrected x.
bool keep_on_cloud(const Points& P, const Local& nb, double radius, AgentState& a) {
  if (nb.idx.empty()) return false;
  const TangentFrame f = tangent_frame(a.projected, a.normal);
  // Only neighbours within 2 r_a: the k-nearest fallback off the cloud reaches far, and stray
  // points of a capture must not make a hull that bridges to them.
  const auto tangent = [&](std::uint32_t i, Eigen::Vector2d& q) {
    const Eigen::Vector3d d = P.row(i).transpose() - a.projected;
    q = Eigen::Vector2d(d.dot(f.e1), d.dot(f.e2));
    return q.squaredNorm() > 0 && d.squaredNorm() <= 4 * radius * radius;
  };
  // The common case, inside, without angles or a sort: a neighbour in each open quadrant
  // leaves no gap of half a turn.
  unsigned quadrants = 0;
  Eigen::Vector2d q;
  for (std::uint32_t i : nb.idx)
    if (tangent(i, q) && q.x() != 0 && q.y() != 0) quadrants |= 1u << ((q.x() > 0 ? 0 : 1) + (q.y() > 0 ? 0 : 2));
  if (quadrants == 15) return false;
  std::vector<std::pair<double, Eigen::Vector2d>> around;  // angle, tangent coordinates
  around.reserve(nb.idx.size());
  for (std::uint32_t i : nb.idx)
    if (tangent(i, q)) around.emplace_back(std::atan2(q.y(), q.x()), q);
  // Moves the agent by the tangent vector `back` and drops its velocity away from it.
  const auto put_back = [&](const Eigen::Vector3d& back) {
    a.x = a.projected + back;
    const Eigen::Vector3d inward = back.normalized();
    const double out = a.v.dot(inward);
    if (out < 0) a.v -= out * inward;
    return true;
  };
  if (around.size() < 3) {  // nothing near: back to the nearest point (the list is nearest first)
    const Eigen::Vector3d d = P.row(nb.idx[0]).transpose() - a.projected;
    const Eigen::Vector3d back = d - d.dot(f.normal) * f.normal;
    return back.norm() > 0 && put_back(back);
  }
  // Ties (points in one direction) by distance: the same order with any sort implementation.
  std::sort(around.begin(), around.end(), [](const auto& l, const auto& r) {
    return l.first != r.first ? l.first < r.first : l.second.squaredNorm() < r.second.squaredNorm();
  });
  std::size_t widest = around.size() - 1;  // the gap from around[widest] to the next (cyclically)
  double gap = around.front().first + 2 * M_PI - around.back().first;
  for (std::size_t k = 0; k + 1 < around.size(); ++k) {
    const double g = around[k + 1].first - around[k].first;
    if (g > gap) gap = g, widest = k;
  }
  // Surrounded: inside. The slack keeps an agent the last pass put on a straight edge (a gap
  // of π to rounding) from being "corrected" along a direction that is rounding noise.
  if (gap <= M_PI + 1e-9) return false;
  const Eigen::Vector2d q1 = around[widest].second, q2 = around[(widest + 1) % around.size()].second;
  const Eigen::Vector2d edge = q2 - q1;
  const double along = edge.squaredNorm() > 0 ? std::clamp(-q1.dot(edge) / edge.squaredNorm(), 0.0, 1.0) : 0.0;
  const Eigen::Vector2d back = q1 + along * edge;  // the agent (the origin) onto the segment
  return back.norm() > 1e-9 * radius && put_back(back.x() * f.e1 + back.y() * f.e2);
}

void footprint(const Points& P, const TangentFit& fit, const AgentState& a, const Options& o, double radius, Local& nb) {
  nb.weight.assign(nb.idx.size(), 1.0);
  if (o.footprint == Footprint::disk) return;
  if (o.footprint == Footprint::rbf) {
    for (std::size_t k = 0; k < nb.idx.size(); ++k)
      nb.weight[k] = std::exp(-(P.row(nb.idx[k]).transpose() - a.x).squaredNorm() / radius);
    return;
  }
  if (o.footprint == Footprint::gaussian) {
    const double sigma = radius / 2;
    for (std::size_t k = 0; k < nb.idx.size(); ++k)
      nb.weight[k] = std::exp(-(P.row(nb.idx[k]).transpose() - a.projected).squaredNorm() / (2 * sigma * sigma));
    return;
  }
  const std::vector<double> e = fit_residuals(fit, P, nb.idx);
  const double top = *std::max_element(e.begin(), e.end());
  for (std::size_t k = 0; k < e.size(); ++k) {
    const double r = top > 0 ? e[k] / top : 0.0;
    nb.weight[k] = std::exp(-o.falloff * o.falloff * r * r);
  }
}

Eigen::Vector3d gradient_at(const Points& P, const AgentState& a, const Local& nb, const Eigen::VectorXd& u_nb,
                            const Options& o, double radius) {
  const TangentFrame frame = tangent_frame(a.projected, a.normal);
  const auto n = Eigen::Index(nb.idx.size());
  Eigen::Matrix<double, Eigen::Dynamic, 2> uv(n, 2);
  Eigen::Index nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector3d d = P.row(nb.idx[std::size_t(k)]).transpose() - a.projected;
    uv(k, 0) = d.dot(frame.e1);
    uv(k, 1) = d.dot(frame.e2);
    if (d.squaredNorm() < best) best = d.squaredNorm(), nearest = k;
  }
  const Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(nb.weight.data(), n);
  if (o.gradient == Gradient::agent) return cubic_gradient(frame, uv, u_nb, w, Eigen::Vector2d::Zero(), radius, o.degree);
  // As the published code: the nearest min_neighbors (the neighbour list is nearest first), unweighted.
  const Eigen::Index m = std::min<Eigen::Index>(n, o.min_neighbors);
  const Eigen::Vector3d g = cubic_gradient(frame, uv.topRows(m), u_nb.head(m), Eigen::VectorXd::Ones(m),
                                           uv.row(nearest).transpose(), radius, o.degree);
  const double len = g.norm();
  return len > 0 ? Eigen::Vector3d(g / len) : g;
}

void move(AgentState& a, const Eigen::Vector3d& grad, double u_nearest, const Options& o, double v_max, double a_max) {
  const double len = grad.norm();
  Eigen::Vector3d dir = len > 0 ? Eigen::Vector3d(grad / len) : Eigen::Vector3d::Zero();
  if (o.second_order) {
    Eigen::Vector3d acc = o.drive == Drive::unit   ? Eigen::Vector3d(a_max * dir)
                          : o.drive == Drive::heat ? Eigen::Vector3d(u_nearest * dir)
                                                   : Eigen::Vector3d(o.gain * grad);
    if (acc.norm() > a_max) acc *= a_max / acc.norm();
    a.x = a.projected + o.dt * a.v + 0.5 * o.dt * o.dt * acc;
    a.v += o.dt * acc;
  } else {
    a.v = o.drive == Drive::unit   ? Eigen::Vector3d(v_max * dir)
          : o.drive == Drive::heat ? Eigen::Vector3d(u_nearest * dir)
                                   : Eigen::Vector3d(o.gain * grad);
    if (a.v.norm() > v_max) a.v *= v_max / a.v.norm();
    a.x = a.projected + o.dt * a.v;
  }
  if (a.v.norm() > v_max) a.v *= v_max / a.v.norm();
}

}  // namespace

Touch touch_at(const Points& P, const KdTree& tree, const Eigen::Vector3d& x, const Options& o, double radius) {
  std::vector<std::pair<std::uint32_t, double>> scratch;
  std::vector<double> d2;
  Local nb;
  neighbours(tree, x, radius, o.min_neighbors, nb, scratch, d2);
  AgentState a;
  a.x = x;
  TangentFit fit;
  locate(P, nullptr, nb, radius, a, true, fit);
  footprint(P, fit, a, o, radius, nb);
  return {nb.idx, nb.weight, a.projected};
}

double alpha_at(const std::vector<AlphaStep>& schedule, long t) {
  double a = schedule.empty() ? 10 : schedule.front().alpha;
  for (const AlphaStep& s : schedule)
    if (t >= s.from_step) a = s.alpha;
  return a;
}

std::vector<AlphaStep> parse_alpha(const std::string& spec) {
  std::vector<AlphaStep> out;
  if (spec == "auto") return out;
  std::string item;
  const auto bad = [&] { fail(Exit::usage, "", "--alpha '" + spec + "': want ALPHA or STEP:ALPHA,STEP:ALPHA,... (alpha > 0)"); };
  const auto flush = [&] {
    if (item.empty()) bad();
    const auto colon = item.find(':');
    AlphaStep s;
    char* end = nullptr;
    if (colon == std::string::npos) {
      s.alpha = std::strtod(item.c_str(), &end);
      if (*end) bad();
    } else {
      const std::string step = item.substr(0, colon);  // named: `end` points into it
      s.from_step = std::strtol(step.c_str(), &end, 10);
      if (*end || colon == 0) bad();
      const std::string v = item.substr(colon + 1);
      s.alpha = std::strtod(v.c_str(), &end);
      if (*end || v.empty()) bad();
    }
    if (!(s.alpha > 0) || s.from_step < 0 || (!out.empty() && s.from_step <= out.back().from_step)) bad();
    out.push_back(s);
    item.clear();
  };
  for (char ch : spec) {
    if (ch == ',') flush();
    else item += ch;
  }
  flush();
  out.front().from_step = 0;  // the first α holds from the start
  return out;
}

namespace {

// Greedy: toward the point of largest remaining source within `lookahead` of the agent (the
// whole cloud's when none is left there), along the surface's tangent.
Eigen::Vector3d greedy_direction(const Points& P, const KdTree& tree, const CoverageField& field, const AgentState& a,
                                 double lookahead, std::vector<std::pair<std::uint32_t, double>>& near) {
  tree.radius(a.projected, lookahead, near);
  double best = 0;
  Eigen::Index at = -1;
  for (const auto& e : near)
    if (const double s = field.source(e.first); s > best) best = s, at = e.first;
  if (at < 0)
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      if (const double s = field.source(std::uint32_t(i)); s > best) best = s, at = i;
  if (at < 0) return Eigen::Vector3d::Zero();  // nothing left anywhere
  Eigen::Vector3d d = P.row(at).transpose() - a.projected;
  d -= d.dot(a.normal) * a.normal;
  return d;
}

// Random: a seeded direction in the tangent plane.
Eigen::Vector3d random_tangent(Rng& rng, const Eigen::Vector3d& normal) {
  Eigen::Vector3d d(rng.normal(), rng.normal(), rng.normal());
  d -= d.dot(normal) * normal;
  return d;
}

}  // namespace

Result run_coverage(const Problem& pr, const std::vector<Eigen::Vector3d>& starts, const Options& o,
                    const std::function<void(const StepRecord&)>& on_step,
                    const std::function<void(long, const Eigen::VectorXd&, const Eigen::VectorXd&)>& on_snapshot,
                    long snapshot_every) {
  const auto setup_start = std::chrono::steady_clock::now();
  const Points& P = *pr.points;
  const Eigen::Index n = P.rows();
  if (n < o.min_neighbors) fail(Exit::data, "", "the cloud has fewer points than --min-neighbors");
  if (pr.p.size() != n) fail(Exit::data, "", "the target has " + std::to_string(pr.p.size()) + " values for " + std::to_string(n) + " points");
  if (starts.empty()) fail(Exit::usage, "", "no start position (--start X,Y,Z or --starts FILE)");
  const double radius = o.radius > 0 ? o.radius : 5 * pr.h;
  const double v_max = o.v_max > 0 ? o.v_max : pr.h, a_max = o.a_max > 0 ? o.a_max : pr.h;
  const double max_start = o.max_start_distance > 0 ? o.max_start_distance : 10 * radius;
  const long refresh_every = o.refresh_every > 0 ? o.refresh_every : std::max<long>(1000, long(n / 10));
  // The first n_M modes, rows contiguous.
  const Eigen::Index k = o.modes > 0 ? std::min<Eigen::Index>(o.modes, pr.phi->cols()) : pr.phi->cols();
  if (o.modes > pr.phi->cols())
    fail(Exit::usage, "", "--modes " + std::to_string(o.modes) + ": the file has only " + std::to_string(pr.phi->cols()) + " eigenpairs");
  std::unique_ptr<RowMatrixXd> truncated;
  if (k < pr.phi->cols()) truncated = std::make_unique<RowMatrixXd>(pr.phi->leftCols(k));
  const RowMatrixXd& phi = truncated ? *truncated : *pr.phi;
  const Eigen::VectorXd lambda = pr.lambda.head(k);
  const bool spectral_source = o.heat != Heat::implicit;
  CoverageField field(phi, pr.M, pr.p, o.incremental && spectral_source);
  Eigen::VectorXd dirt = pr.dirt.size() == n ? pr.dirt : pr.p;
  const KdTree tree(P);
  std::vector<std::pair<std::uint32_t, double>> scratch;
  std::vector<double> d2;
  Result res;
  // Agents at their starts, on the surface.
  std::vector<AgentState> agents(starts.size());
  std::vector<Local> local(starts.size());
  std::vector<TangentFit> fits(starts.size());
  for (std::size_t a = 0; a < starts.size(); ++a) {
    agents[a].x = starts[a];
    neighbours(tree, starts[a], radius, o.min_neighbors, local[a], scratch, d2);
    locate(P, pr.normals, local[a], radius, agents[a], true, fits[a]);
    const double off = (starts[a] - agents[a].projected).norm();
    if (off > max_start)
      fail(Exit::data, "", "start " + std::to_string(a) + " lies " + format_double(off) + " m from the surface (more than " +
                               format_double(max_start) + " m)");
    if (off > radius)
      res.warnings.push_back("start " + std::to_string(a) + " lies " + format_double(off) +
                             " m from the surface: projected onto it");
  }
  double current_alpha = -1;
  Eigen::VectorXd decay;
  std::unique_ptr<spectral::CholmodFactor> implicit;
  // Memory: the heat starts as the target itself (as the published code).
  Eigen::VectorXd H = phi.transpose() * pr.M.cwiseProduct(pr.p), coef = Eigen::VectorXd::Zero(k), u_full;
  res.epsilon0 = std::sqrt(field.source_sum()) / field.target_sum();
  const double lookahead = o.lookahead > 0 ? o.lookahead : 5 * radius;
  Rng rng(o.seed);
  std::unique_ptr<SmcState> smc;
  if (o.controller == Controller::smc) {
    if (o.heat != Heat::spectral) fail(Exit::usage, "", "--controller smc steers by the eigenbasis: it needs --heat spectral");
    smc = std::make_unique<SmcState>(phi, lambda, field.target(), o.smc_s);
  }
  res.setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - setup_start).count();
  for (long t = 0; t < o.steps; ++t) {
    // No schedule: τ = κ r_a² (the diffusion length follows the agent's size), i.e. α = κ (r_a/h)².
    const double alpha = o.alpha.empty() ? o.auto_kappa * (radius / pr.h) * (radius / pr.h) : alpha_at(o.alpha, t);
    if (alpha != current_alpha) {
      current_alpha = alpha;
      const double tau = alpha * pr.h * pr.h;
      decay = (-tau * lambda.array()).exp().matrix();
      if (o.heat == Heat::implicit) {
        if (!pr.C) fail(Exit::data, "", "--heat implicit needs /laplacian/C");
        Eigen::SparseMatrix<double> A = tau * *pr.C;
        for (Eigen::Index i = 0; i < n; ++i) A.coeffRef(i, i) += pr.M[i];
        const auto t0 = std::chrono::steady_clock::now();
        implicit = std::make_unique<spectral::CholmodFactor>(A);
        res.factorize_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++res.factorizations;
      }
    }
    // Where each agent is, and what it covers.
    for (std::size_t a = 0; a < agents.size(); ++a) {
      const auto relocate = [&] {
        neighbours(tree, agents[a].x, radius, o.min_neighbors, local[a], scratch, d2);
        locate(P, pr.normals, local[a], radius, agents[a], t == 0, fits[a]);
      };
      if (t > 0) relocate();
      // At a corner one correction can leave the agent beyond the other edge: a few more.
      for (int pass = 0; pass < 4 && keep_on_cloud(P, local[a], radius, agents[a]); ++pass) {
        relocate();
        if (pass == 0) ++res.edge_stops;
      }
      agents[a].v -= agents[a].v.dot(agents[a].normal) * agents[a].normal;  // stays tangent
      footprint(P, fits[a], agents[a], o, radius, local[a]);
      if (smc && !local[a].idx.empty()) smc->visit(phi.row(local[a].idx[0]));  // nearest first
      for (std::size_t j = 0; j < local[a].idx.size(); ++j) {
        field.add(local[a].idx[j], local[a].weight[j]);
        if (o.dirt_removal > 0) dirt[local[a].idx[j]] *= 1 - o.dirt_removal * local[a].weight[j];
      }
    }
    field.settle();
    if (field.incremental() && (t + 1) % refresh_every == 0) {
      const Eigen::VectorXd before = field.source_coefficients();
      const Eigen::VectorXd full = phi.transpose() * pr.M.cwiseProduct(field.source_vector());
      const double scale = std::max(full.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
      res.max_incremental_drift = std::max(res.max_incremental_drift, (before - full).cwiseAbs().maxCoeff() / scale);
      field.refresh();
      ++res.refreshes;
    }
    const double ssum = field.source_sum();
    const double eps = std::sqrt(ssum) / field.target_sum();
    // The potential: its coefficients (spectral, memory) or the whole field (implicit).
    Eigen::VectorXd s_full;
    if (smc) {
      coef = smc->field_coefficients();  // w = Σ Λ_k (p_k − c_k) φ_k: ∇w is SMC's feedback
    } else if (o.heat == Heat::spectral) {
      coef = decay.cwiseProduct(field.source_coefficients());
    } else if (o.heat == Heat::memory) {
      // u_t = Φ(e^(−λτ) ⊙ ΦᵀM u_{t−1}) + s_t/Σs_t: in coefficients H_t = e^(−λτ) ⊙ H_{t−1} + ΦᵀM s_t/Σs_t.
      coef = decay.cwiseProduct(H);
      const double norm = ssum > 0 ? 1.0 / ssum : 0.0;
      H = coef + norm * field.source_coefficients();
    } else {
      s_full = field.source_vector();
      u_full.resize(n);
      const Eigen::VectorXd ms = pr.M.cwiseProduct(s_full);
      implicit->solve(ms.data(), u_full.data());
    }
    const double memory_norm = o.heat == Heat::memory && ssum > 0 ? 1.0 / ssum : 0.0;
    const auto u_at = [&](std::uint32_t i) {
      if (o.heat == Heat::implicit) return u_full[i];
      double u = phi.row(i).dot(coef);
      if (o.heat == Heat::memory) u += memory_norm * field.source(i);
      return u;
    };
    StepRecord rec{t, eps, &agents};
    if (on_step) on_step(rec);
    if (on_snapshot && snapshot_every > 0 && t % snapshot_every == 0) {
      Eigen::VectorXd u(n);
      for (Eigen::Index i = 0; i < n; ++i) u[i] = u_at(std::uint32_t(i));
      on_snapshot(t, field.coverage_vector(), u);
    }
    res.steps = t + 1;
    res.epsilon = eps;
    if (o.until_epsilon > 0 && eps <= o.until_epsilon) break;
    for (std::size_t a = 0; a < agents.size(); ++a) {
      Eigen::VectorXd u_nb(Eigen::Index(local[a].idx.size()));
      for (std::size_t j = 0; j < local[a].idx.size(); ++j) u_nb[Eigen::Index(j)] = u_at(local[a].idx[j]);
      // The neighbour list is nearest first (radius queries and kNN both).
      Eigen::Vector3d steer;
      if (o.controller == Controller::greedy) steer = greedy_direction(P, tree, field, agents[a], lookahead, scratch);
      else if (o.controller == Controller::random) steer = random_tangent(rng, agents[a].normal);
      else steer = gradient_at(P, agents[a], local[a], u_nb, o, radius);
      move(agents[a], steer, u_nb.size() > 0 ? u_nb[0] : 0.0, o, v_max, a_max);
    }
    if (o.pause > 0 && (t + 1) % o.pause == 0 && t + 1 < o.steps) {
      // Re-measure: what dirt is left becomes the target, coverage starts over.
      const double left = dirt.sum();
      if (!(left > 0)) break;
      field.reset(dirt / left);
      if (smc) *smc = SmcState(phi, lambda, field.target(), o.smc_s);  // the new target, c_k anew
      H = phi.transpose() * pr.M.cwiseProduct(field.target());
      ++res.remeasures;
    }
  }
  if (smc) res.smc_metric = smc->metric();
  res.c = field.coverage_vector();
  res.s = field.source_vector();
  res.u.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (o.heat == Heat::implicit) res.u[i] = u_full.size() == n ? u_full[i] : 0.0;
    else res.u[i] = phi.row(i).dot(coef) + (o.heat == Heat::memory && field.source_sum() > 0 ? field.source(std::uint32_t(i)) / field.source_sum() : 0.0);
  }
  res.remaining = o.dirt_removal > 0 ? dirt : (field.target() - res.c).cwiseMax(0.0);
  return res;
}

}  // namespace tec::coverage
