#include "tec/coverage/steer.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <queue>
#include <chrono>
#include <cmath>
#include <limits>

#include "tec/core/error.hpp"
#include "tec/core/random.hpp"
#include "tec/coverage/poly.hpp"
#include "tec/coverage/smc.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/spectral/cholmod.hpp"

namespace tec::coverage {
namespace {

// The agent's neighbours in its tangent plane (u, v), and which of them is nearest.
struct TangentPatch {
  TangentFrame frame;
  Eigen::Matrix<double, Eigen::Dynamic, 2> uv;
  Eigen::Index nearest = 0;
};

TangentPatch tangent_patch(const Points& P, const AgentState& a, const Neighbourhood& nb) {
  TangentPatch t;
  t.frame = tangent_frame(a.projected, a.normal);
  if (a.own_frame) t.frame.e1 = a.e1, t.frame.e2 = a.e2;
  const auto n = Eigen::Index(nb.idx.size());
  t.uv.resize(n, 2);
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector3d d = P.row(nb.idx[std::size_t(k)]).transpose() - a.projected;
    t.uv(k, 0) = d.dot(t.frame.e1);
    t.uv(k, 1) = d.dot(t.frame.e2);
    if (d.squaredNorm() < best) best = d.squaredNorm(), t.nearest = k;
  }
  return t;
}

// The gradient of the values u_nb at the agent (eq. 38–42): the weighted cubic fit at the
// agent, or (--gradient nearest-unit) as the published code, the unit gradient of an
// unweighted fit of the nearest min_neighbors at the nearest point.
Eigen::Vector3d gradient_at(const Points& P, const AgentState& a, const Neighbourhood& nb, const Eigen::VectorXd& u_nb,
                            const Options& o, double radius) {
  const TangentPatch t = tangent_patch(P, a, nb);
  const auto n = Eigen::Index(nb.idx.size());
  const Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(nb.weight.data(), n);
  if (o.gradient == Gradient::agent) return cubic_gradient(t.frame, t.uv, u_nb, w, Eigen::Vector2d::Zero(), radius, o.degree);
  const Eigen::Index m = std::min<Eigen::Index>(n, o.min_neighbors);  // the list is nearest first
  if (o.gradient == Gradient::published) return published_gradient(t.frame, t.uv.topRows(m), u_nb.head(m));
  const Eigen::Vector3d g = cubic_gradient(t.frame, t.uv.topRows(m), u_nb.head(m), Eigen::VectorXd::Ones(m),
                                           t.uv.row(t.nearest).transpose(), radius, o.degree);
  const double len = g.norm();
  return len > 0 ? Eigen::Vector3d(g / len) : g;
}

// The paper's diffusion potential u = Φ e^(−λτ) Φᵀ M s (eq. 28), or the published code's heat
// with memory, or the implicit (backward Euler) step; τ = α h² from the α schedule in force.
class HeatPotential {
 public:
  HeatPotential(const SteerContext& c, const CoverageField& field)
      : c_(c), H_(c.phi.transpose() * c.M.cwiseProduct(field.target())), coef_(Eigen::VectorXd::Zero(c.phi.cols())) {
    if (c.o.heat == Heat::implicit && !c.C) fail(Exit::data, "", "--heat implicit needs /laplacian/C");
  }

  void prepare(long t, const CoverageField& field, Result& res) {
    const Options& o = c_.o;
    // No schedule: τ = κ r_a² (the diffusion length follows the agent's size), i.e. α = κ (r_a/h)².
    const double alpha = o.alpha.empty() ? o.auto_kappa * (c_.radius / c_.h) * (c_.radius / c_.h) : alpha_at(o.alpha, t);
    if (alpha != alpha_) {
      alpha_ = alpha;
      const double tau = alpha * c_.h * c_.h;
      decay_ = (-tau * c_.lambda.array()).exp().matrix();
      if (o.heat == Heat::implicit) {
        const Eigen::Index n = c_.P.rows();
        Eigen::SparseMatrix<double> A = tau * *c_.C;
        for (Eigen::Index i = 0; i < n; ++i) A.coeffRef(i, i) += c_.M[i];
        const auto t0 = std::chrono::steady_clock::now();
        implicit_ = std::make_unique<spectral::CholmodFactor>(A);
        res.factorize_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++res.factorizations;
      }
    }
    field_ = &field;
    const double ssum = field.source_sum();
    if (o.heat == Heat::spectral) {
      coef_ = decay_.cwiseProduct(field.source_coefficients());
    } else if (o.heat == Heat::memory) {
      // u_t = Φ(e^(−λτ) ⊙ ΦᵀM u_{t−1}) + s_t/Σs_t: in coefficients H_t = e^(−λτ) ⊙ H_{t−1} + ΦᵀM s_t/Σs_t.
      coef_ = decay_.cwiseProduct(H_);
      memory_norm_ = ssum > 0 ? 1.0 / ssum : 0.0;
      H_ = coef_ + memory_norm_ * field.source_coefficients();
    } else {
      const Eigen::VectorXd ms = c_.M.cwiseProduct(field.source_vector());
      u_full_.resize(c_.P.rows());
      implicit_->solve(ms.data(), u_full_.data());
    }
  }

  double at(std::uint32_t i) const {
    if (c_.o.heat == Heat::implicit) return u_full_.size() > 0 ? u_full_[i] : 0.0;
    double u = c_.phi.row(i).dot(coef_);
    if (c_.o.heat == Heat::memory) u += memory_norm_ * field_->source(i);
    return u;
  }

  Eigen::VectorXd at(const Neighbourhood& nb) const {
    Eigen::VectorXd u(Eigen::Index(nb.idx.size()));
    for (std::size_t j = 0; j < nb.idx.size(); ++j) u[Eigen::Index(j)] = at(nb.idx[j]);
    return u;
  }

  // Memory: the heat starts as the target itself (as the published code).
  void remeasured(const CoverageField& field) { H_ = c_.phi.transpose() * c_.M.cwiseProduct(field.target()); }

 private:
  const SteerContext& c_;
  double alpha_ = -1;
  Eigen::VectorXd decay_, H_, coef_, u_full_;
  double memory_norm_ = 0;
  const CoverageField* field_ = nullptr;
  std::unique_ptr<spectral::CholmodFactor> implicit_;
};

// The paper's controller: the gradient of the diffusion potential at the agent.
class Diffusion final : public Steering {
 public:
  Diffusion(const SteerContext& c, const CoverageField& field) : c_(c), heat_(c, field) {}
  void prepare(long t, const CoverageField& field, Result& res) override { heat_.prepare(t, field, res); }
  Steer steer(std::size_t, const AgentState& a, const Neighbourhood& nb, bool) override {
    const Eigen::VectorXd u = heat_.at(nb);
    return {gradient_at(c_.P, a, nb, u, c_.o, c_.radius), u.size() > 0 ? u[0] : 0.0};
  }
  double potential(std::uint32_t i) const override { return heat_.at(i); }
  void remeasured(const CoverageField& field) override { heat_.remeasured(field); }

 private:
  const SteerContext& c_;
  HeatPotential heat_;
};

// Spectral multiscale coverage: the gradient of w = Σ Λ_k (p_k − c_k) φ_k.
class Smc final : public Steering {
 public:
  Smc(const SteerContext& c, const CoverageField& field)
      : c_(c), smc_(c.phi, c.lambda, field.target(), c.o.smc_s), coef_(Eigen::VectorXd::Zero(c.phi.cols())) {}
  void visited(const Neighbourhood& nb) override {
    if (!nb.idx.empty()) smc_.visit(c_.phi.row(nb.idx[0]));  // nearest first
  }
  void prepare(long, const CoverageField&, Result&) override { coef_ = smc_.field_coefficients(); }
  Steer steer(std::size_t, const AgentState& a, const Neighbourhood& nb, bool) override {
    Eigen::VectorXd u(Eigen::Index(nb.idx.size()));
    for (std::size_t j = 0; j < nb.idx.size(); ++j) u[Eigen::Index(j)] = potential(nb.idx[j]);
    return {gradient_at(c_.P, a, nb, u, c_.o, c_.radius), u.size() > 0 ? u[0] : 0.0};
  }
  double potential(std::uint32_t i) const override { return c_.phi.row(i).dot(coef_); }
  void remeasured(const CoverageField& field) override { smc_ = SmcState(c_.phi, c_.lambda, field.target(), c_.o.smc_s); }
  void finish(Result& res) const override { res.smc_metric = smc_.metric(); }

 private:
  const SteerContext& c_;
  SmcState smc_;
  Eigen::VectorXd coef_;
};

// Greedy: toward the point of largest remaining source within the look-ahead of the agent
// (the whole cloud's when none is left there), along the surface's tangent. Its potential (for
// the files and --drive heat) is the paper's diffusion.
class Greedy final : public Steering {
 public:
  Greedy(const SteerContext& c, const CoverageField& field)
      : c_(c), heat_(c, field), lookahead_(c.o.lookahead > 0 ? c.o.lookahead : 5 * c.radius) {}
  void prepare(long t, const CoverageField& field, Result& res) override {
    heat_.prepare(t, field, res);
    field_ = &field;
  }
  Steer steer(std::size_t, const AgentState& a, const Neighbourhood& nb, bool) override {
    c_.tree.radius(a.projected, lookahead_, near_);
    double best = 0;
    Eigen::Index at = -1;
    for (const auto& e : near_)
      if (const double s = field_->source(e.first); s > best) best = s, at = e.first;
    if (at < 0)
      for (Eigen::Index i = 0; i < c_.P.rows(); ++i)
        if (const double s = field_->source(std::uint32_t(i)); s > best) best = s, at = i;
    Eigen::Vector3d d = Eigen::Vector3d::Zero();  // nothing left anywhere: no pull
    if (at >= 0) {
      d = c_.P.row(at).transpose() - a.projected;
      d -= d.dot(a.normal) * a.normal;
    }
    return {d, nb.idx.empty() ? 0.0 : heat_.at(nb.idx[0])};
  }
  double potential(std::uint32_t i) const override { return heat_.at(i); }
  void remeasured(const CoverageField& field) override { heat_.remeasured(field); }

 private:
  const SteerContext& c_;
  HeatPotential heat_;
  double lookahead_;
  const CoverageField* field_ = nullptr;
  std::vector<std::pair<std::uint32_t, double>> near_;
};

// Random: a seeded direction in the tangent plane each step.
class RandomWalk final : public Steering {
 public:
  RandomWalk(const SteerContext& c, const CoverageField& field) : heat_(c, field), rng_(c.o.seed) {}
  void prepare(long t, const CoverageField& field, Result& res) override { heat_.prepare(t, field, res); }
  Steer steer(std::size_t, const AgentState& a, const Neighbourhood& nb, bool) override {
    Eigen::Vector3d d(rng_.normal(), rng_.normal(), rng_.normal());
    d -= d.dot(a.normal) * a.normal;
    return {d, nb.idx.empty() ? 0.0 : heat_.at(nb.idx[0])};
  }
  double potential(std::uint32_t i) const override { return heat_.at(i); }
  void remeasured(const CoverageField& field) override { heat_.remeasured(field); }

 private:
  HeatPotential heat_;
  Rng rng_;
};

// The ledger of target regions the multiscale controller journeys between: cells of 2 r_a over
// the target's points, numbered in the order of their grid keys, each with its first source
// (Σ p²) and, read from the field (which keeps each region's Σ s incrementally), what is left.
class RegionLedger {
 public:
  struct Region {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    std::uint32_t goal = 0;  // the region's target point nearest its centroid
    double first_source = 0;  // Σ p² over its points
  };

  RegionLedger(const SteerContext& c, CoverageField& field) : c_(c) {
    const double cell = 2 * c_.radius;
    std::map<std::array<long, 3>, std::vector<std::uint32_t>> cells;
    for (Eigen::Index i = 0; i < c_.P.rows(); ++i) {
      if (!(field.target()[i] > 0)) continue;
      std::array<long, 3> key;
      for (int d = 0; d < 3; ++d) key[std::size_t(d)] = long(std::floor(c_.P(i, d) / cell));
      cells[key].push_back(std::uint32_t(i));
    }
    std::vector<std::int32_t> region(std::size_t(c_.P.rows()), -1);
    for (const auto& [key, members] : cells) {
      Region r;
      for (std::uint32_t i : members) r.centroid += c_.P.row(i).transpose();
      r.centroid /= double(members.size());
      double best = std::numeric_limits<double>::infinity();
      for (std::uint32_t i : members) {
        region[i] = std::int32_t(regions_.size());
        if (const double d = (c_.P.row(i).transpose() - r.centroid).squaredNorm(); d < best) best = d, r.goal = i;
      }
      regions_.push_back(r);
    }
    region_of_point_ = region;
    field.track_regions(std::move(region), int(regions_.size()));
  }

  const Region& operator[](int r) const { return regions_[std::size_t(r)]; }

  // The regions' first source is the new target's (its support lies within the first's).
  void remeasured(const CoverageField& field) {
    std::vector<double> first(regions_.size(), 0.0);
    for (Eigen::Index i = 0; i < c_.P.rows(); ++i)
      if (region_of_point_[std::size_t(i)] >= 0) first[std::size_t(region_of_point_[std::size_t(i)])] += field.target()[i] * field.target()[i];
    mean_first_ = 0;
    for (std::size_t r = 0; r < regions_.size(); ++r) regions_[r].first_source = first[r], mean_first_ += first[r] / double(regions_.size());
    region_left_.clear();
  }

  // This step's share of the first source left in the freshest region (of those holding at
  // least half the mean first source: a sliver of a cell at a patch's edge says little), at
  // least `left`, the share left overall. The ledger is read every step, or every R/256 steps
  // for R regions (a million-point target has thousands of cells): the cost per step stays
  // independent of the cloud's size.
  double freshest(long t, const CoverageField& field, double left) {
    if (region_left_.size() != regions_.size() || t % long(std::max<std::size_t>(1, regions_.size() / 256)) == 0) {
      region_left_ = field.region_sources();
      freshest_ = 0;
      for (std::size_t r = 0; r < regions_.size(); ++r)
        if (regions_[r].first_source >= 0.5 * mean_first_) freshest_ = std::max(freshest_, region_left_[r] / regions_[r].first_source);
    }
    freshest_ = std::max(freshest_, left);
    left_ = left;
    return freshest_;
  }

  // The region the agent's nearest point lies in (−1: none within a cell).
  int region_at(const Neighbourhood& nb) const {
    const Eigen::Vector3d x = c_.P.row(nb.idx[0]).transpose();
    const double cell = 2 * c_.radius;
    int best = -1;
    double d2 = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < regions_.size(); ++r)
      if (const double d = (regions_[r].centroid - x).squaredNorm(); d < d2 && d < cell * cell) d2 = d, best = int(r);
    return best;
  }

  // Of the regions fresher than the surface overall (their share of the first source left at
  // least the overall share), the one with the most source left per distance (not `skip` or
  // `skip_too`); −1 when none has any.
  int pick_goal(const AgentState& a, const Neighbourhood& nb, int skip, int skip_too) const {
    int best = -1;
    double score = 0;
    const std::int32_t home = c_.part ? (*c_.part)[nb.idx[0]] : -1;
    for (std::size_t r = 0; r < regions_.size(); ++r) {
      if (int(r) == skip || int(r) == skip_too) continue;
      if (home >= 0 && (*c_.part)[regions_[r].goal] != home) continue;  // another part: the loop's transit
      const double left = region_left_[r];
      if (!(left > 0) || left < (1 - 1e-9) * left_ * regions_[r].first_source) continue;  // (untouched: equal, to rounding)
      const double s = left / ((regions_[r].centroid - a.projected).norm() + 2 * c_.radius);
      if (s > score) score = s, best = int(r);
    }
    return best;
  }

 private:
  const SteerContext& c_;
  std::vector<Region> regions_;
  std::vector<double> region_left_;  // Σ s per region, as last read
  std::vector<std::int32_t> region_of_point_;  // per point, −1 off the target
  double freshest_ = 1, mean_first_ = 0, left_ = 1;
};

// Distances along the surface from a goal point: shortest paths over the Laplacian's graph (its
// nonzeros; an edge is the straight distance between its points), the few most recent goals
// kept. A journey follows their gradient: a straight line to the goal in the tangent plane runs
// into the solid on a closed part (from a can's bottom to its top it points at the spot under
// the goal, and the agent stops there) and along, not over, a crease level with the goal.
// O(E log N) per goal, a journey's once.
class SurfaceDistance {
 public:
  SurfaceDistance(const Points& P, const Eigen::SparseMatrix<double>& C) : P_(P), C_(C) {}

  const std::vector<float>& from(std::uint32_t source) {
    for (auto it = cache_.begin(); it != cache_.end(); ++it)
      if (it->first == source) {
        if (it != cache_.begin()) std::rotate(cache_.begin(), it, it + 1);
        return cache_.front().second;
      }
    if (cache_.size() == 4) cache_.pop_back();
    cache_.emplace(cache_.begin(), source, dijkstra(source));
    return cache_.front().second;
  }

 private:
  std::vector<float> dijkstra(std::uint32_t source) const {
    // In double while searching (a distance rounded to float could fall below the one queued,
    // and the point would never be expanded), kept as float.
    std::vector<double> d(std::size_t(P_.rows()), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    d[source] = 0;
    queue.emplace(0.0, source);
    while (!queue.empty()) {
      const auto [di, i] = queue.top();
      queue.pop();
      if (di > d[i]) continue;
      for (Eigen::SparseMatrix<double>::InnerIterator it(C_, Eigen::Index(i)); it; ++it) {
        const auto j = std::uint32_t(it.row());
        if (j == i) continue;
        const double dj = di + (P_.row(j) - P_.row(i)).norm();
        if (dj < d[j]) d[j] = dj, queue.emplace(dj, j);
      }
    }
    return std::vector<float>(d.begin(), d.end());
  }

  const Points& P_;
  const Eigen::SparseMatrix<double>& C_;
  std::vector<std::pair<std::uint32_t, std::vector<float>>> cache_;  // most recent first
};

// Multiscale diffusion: the paper's controller where it works, and what it lacks elsewhere.
//
// Reach. The paper's potential at τ₀ has a reach of a few √τ₀: farther from the source it is
// smaller than the truncated basis's ringing, and its gradient there is noise the agent
// dithers on. A ladder of longer times τ_l = τ₀ 4^l (up to λ₁ τ ≥ 1) reaches farther and needs
// fewer modes (the filter e^(−λτ) damps the truncated ones). Each step the agent follows the
// finest level whose field is signal at the agent: positive, and with the highest quarter of
// the modes carrying at most noise_ratio of its value and of its gradient (the truncation
// error of a series is of the order of its last terms). Near the source that is τ₀, the
// paper's controller; elsewhere the first scale that sees the source. All levels share one
// fit: with G the fit's linear map from values to the gradient and Φ_nb the neighbours' rows,
// D = G Φ_nb once, then each level's gradient is D (e^(−λτ_l) ⊙ ŝ): O(n_M × neighbours).
//
// Resolution. Where target lies within 3√τ₀ but τ₀ is below what the n_M modes resolve (a
// small agent on a large cloud), the heat at τ₀ is summed exactly over the points near
// instead (the flat kernel m_j e^(−d²/4τ₀)), and the agent follows the gradient of the same
// sum at τ₀/2: a coarser level — and τ₀ itself, for a ring up to √2 r_a wide — would blur a
// ring of residue around a covered spot into a peak at its middle, and hold the agent there.
//
// Balance. A diffused potential sees a small far patch diluted below a thin residue near, so
// once a patch is covered the agent would circle its residue while whole patches elsewhere
// wait. The share of the first source p² left within the steering level's reach is u / q at
// the agent (q the same heat of p²); where it has stayed below `depletion` times a reference
// share for a window of steps (the stall watch's), the agent picks a goal from a ledger of
// regions — cells of 2 r_a over the target, whose remaining Σ s the field keeps
// incrementally — among those fresher than the surface overall, the one with the most source
// left per distance, S_r / (d_r + 2 r_a), and goes straight for it in the tangent plane (the
// edge rule slides it around rims and holes) until it is on source fresher than overall or at
// the goal. A stall found by the loop's watch also starts such a journey, to another region
// than its own and than the goal it stalled on the way to.
// The way toward a point d away in the agent's tangent plane; at a crease, toward a point on
// the other face (its normal off the agent's face, on the other face's side of the plane),
// unfolded over the edge: projected, a goal level with the edge on the other face would send
// the agent along the edge.
Eigen::Vector3d toward(const Eigen::Vector3d& d, const AgentState& a, const Neighbourhood& nb, const Points* normals,
                       std::uint32_t point) {
  const double out = d.dot(a.normal);
  if (nb.at_crease() && normals && out * nb.across_side > 0 && !on_face(normals->row(point).transpose(), nb.face_normal))
    return unfold(d, a.normal, nb.across);
  return d - out * a.normal;
}

class Multiscale final : public Steering {
 public:
  Multiscale(const SteerContext& c, CoverageField& field) : c_(c), coef_(c.phi.cols(), 1), ledger_(c, field) {
    if (c.C && c.C->rows() == c.P.rows()) paths_ = std::make_unique<SurfaceDistance>(c.P, *c.C);
    const Eigen::Index k = c.phi.cols();
    tail_ = std::max<Eigen::Index>(1, k / 4);
    remeasured(field);
  }

  void remeasured(const CoverageField& field) override {
    q_hat_ = c_.phi.transpose() * c_.M.cwiseProduct(field.target().cwiseAbs2());
    p2_sum_ = field.target().squaredNorm();
    goal_.clear();
    ledger_.remeasured(field);
  }

  void prepare(long t, const CoverageField& field, Result& res) override {
    const Options& o = c_.o;
    const double alpha = o.alpha.empty() ? o.auto_kappa * (c_.radius / c_.h) * (c_.radius / c_.h) : alpha_at(o.alpha, t);
    if (alpha != alpha_) {
      alpha_ = alpha;
      taus_ = scale_ladder(alpha * c_.h * c_.h, c_.lambda, o.scale_ratio, o.scale_levels);
      decay_.resize(c_.lambda.size(), Eigen::Index(taus_.size()));
      for (std::size_t l = 0; l < taus_.size(); ++l) decay_.col(Eigen::Index(l)) = (-taus_[l] * c_.lambda.array()).exp().matrix();
      // A level the basis does not resolve — its filter still ≥ 5 % at the last mode — is
      // truncation error everywhere, whatever the local test says: never trusted.
      resolved_.assign(taus_.size(), false);
      for (std::size_t l = 0; l < taus_.size(); ++l) resolved_[l] = std::exp(-taus_[l] * c_.lambda.maxCoeff()) <= 0.05;
      if (res.scale_taus.empty()) res.scale_taus = taus_;  // the first ladder (an α schedule may change it)
      res.scale_steps.resize(std::max(res.scale_steps.size(), taus_.size()), 0);
    }
    coef_ = decay_.array().colwise() * field.source_coefficients().array();
    left_ = p2_sum_ > 0 ? field.source_sum() / p2_sum_ : 0.0;  // the share of the first source left, overall
    freshest_ = ledger_.freshest(t, field, left_);
    field_ = &field;
    res_ = &res;
  }

  Steer steer(std::size_t agent, const AgentState& a, const Neighbourhood& nb, bool escaping) override {
    Steer out;
    if (nb.idx.empty()) return out;
    if (goal_.size() <= agent) goal_.resize(agent + 1, -1), escaping_.resize(agent + 1, false), depleted_for_.resize(agent + 1, 0);
    int& goal = goal_[agent];
    fit_operator(a, nb);
    const auto row = c_.phi.row(nb.idx[0]);
    const Eigen::Index levels = coef_.cols();
    // Within reach of level l the share of the first source p² left is u_l / q_l at the agent.
    const auto share = [&](Eigen::Index l) {
      const double q = row.dot(decay_.col(l).cwiseProduct(q_hat_));
      return q > 0 ? row.dot(coef_.col(l)) / q : 0.0;
    };
    const Eigen::Index level = finest_trusted(nb);
    // Where the basis does not resolve the finest level (the agent's scale below what n_M
    // modes carry) but target lies within its reach, the same heat at τ₀ summed exactly over
    // the points near: coarser levels would blur a ring of residue into a peak at its middle.
    const Exact near = level > 0 ? exact_heat(a, nb) : Exact{};
    const bool exact = near.q > 0 && near.u > 0;
    const double here = exact ? near.u / near.q : share(level);
    // It leaves where less than `depletion` of a reference share is left — the geometric mean
    // of the share left overall and in the freshest region: with one fresh patch among many
    // covered ones the overall share alone hides it, and the freshest alone sends the agent
    // off a target that is merely uneven. Hysteresis: a journey ends on source (the finest
    // level) fresher than overall, or at the goal.
    const bool keep = here >= c_.o.depletion * std::sqrt(left_ * freshest_);
    if (goal >= 0 && (((level == 0 || exact) && here >= left_) || (a.projected - ledger_[goal].centroid).norm() < c_.radius))
      goal = -1;
    if (goal >= 0 || keep) depleted_for_[agent] = 0;
    else ++depleted_for_[agent];
    if (goal < 0 && !keep && depleted_for_[agent] > c_.window) goal = ledger_.pick_goal(a, nb, -1, -1);
    // A stall (the loop's watch) starts a journey elsewhere: a goal other than its own region
    // and than the goal it was stalled on the way to.
    if (escaping && !escaping_[agent]) goal = ledger_.pick_goal(a, nb, ledger_.region_at(nb), goal);
    escaping_[agent] = escaping;
    if (goal >= 0) {
      // Straight for the goal in the tangent plane (the open-edge rule slides it around rims
      // and holes). Not the goal's heat kernel: with a reflecting (Neumann) rim nearer the goal
      // than √(2τ) the kernel's maximum lies at the rim, and at coarse τ its gradient leads
      // there instead.
      const std::uint32_t g = ledger_[goal].goal;
      out.direction = along_surface(g, a, nb);
      out.goal_point = g;
      if (paths_) out.goal_distance = double(paths_->from(g)[nb.idx[0]]);
      if (!(out.direction.squaredNorm() > 0)) out.direction = toward(c_.P.row(g).transpose() - a.projected, a, nb, c_.normals, g);
      out.level = int(levels) + 1;
      ++res_->goal_steps;
    } else if (exact) {
      out.direction = near.gradient - near.gradient.dot(a.normal) * a.normal;
      out.level = int(levels);
      ++res_->exact_steps;
    } else {
      const Eigen::Vector2d grad = G_ * level_field(nb, level).u;
      out.direction = grad.x() * frame_.e1 + grad.y() * frame_.e2;
      out.level = int(level);
      ++res_->scale_steps[std::size_t(level)];
    }
    if (c_.o.gradient == Gradient::nearest_unit && out.direction.norm() > 0) out.direction.normalize();
    out.u_nearest = row.dot(coef_.col(level));
    out.goal = goal;
    return out;
  }

  void landed(std::size_t agent) override {
    if (agent < goal_.size()) goal_[agent] = -1, depleted_for_[agent] = 0;
  }

  // The finest level: the paper's potential at τ₀.
  double potential(std::uint32_t i) const override { return c_.phi.row(i).dot(coef_.col(0)); }
  bool can_escape() const override { return true; }
  std::vector<double> scale_taus() const override { return taus_; }

 private:
  // The heat at τ₀ of the source (u) and of the first source p² (q) at the agent, summed over
  // the points within 3√τ₀ with the flat kernel m_j e^(−d²/4τ₀), and the gradient of the heat
  // at τ₀/2. Why not at τ₀: its kernel is r_a wide (√(2τ₀) = r_a at the default α), and it
  // blurs a ring of residue narrower than √2 r_a into a peak at the ring's middle, where the
  // footprint does not reach the ring: the agent circled such rings on a box's faces (ε_p
  // 0.61–0.70 against 0.42–0.50 at τ₀/2, any ratio from 0.35 to 0.7 alike; the robustness
  // corpus unchanged within ±0.015, docs/comparison.md). At τ₀/2 only a ring narrower than r_a
  // peaks at its middle, and the footprint there covers it.
  struct Exact {
    double u = 0, q = 0;
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  };
  Exact exact_heat(const AgentState& a, const Neighbourhood& nb) {
    Exact e;
    const double tau = taus_[0];
    c_.tree.radius(a.projected, 3 * std::sqrt(tau), near_);
    const double tg = tau / 2;
    for (const auto& [j, d2] : near_) {
      const double w = c_.M[j] * std::exp(-d2 / (4 * tau)), p = field_->target()[j], s = field_->source(j);
      e.u += w * s;
      e.q += w * p * p;
      if (!(s > 0)) continue;
      e.gradient += (c_.M[j] * std::exp(-d2 / (4 * tg)) * s / (2 * tg)) * toward(c_.P.row(j).transpose() - a.projected, a, nb, c_.normals, j);
    }
    return e;
  }

  // Down the surface distance to goal point g: toward the neighbour nearest g along the surface
  // (not the fit's gradient of the distances: across the ridge where two ways round are equally
  // long — under a goal on the far face of a block — that averages to nothing), of those on the
  // surface the agent stands on: within 30° of its tangent plane, or on the other face of a
  // crease (a stray point above the surface may sit on a short way through the air). Zero
  // without the graph, or where no such neighbour is nearer g than the agent's nearest point.
  Eigen::Vector3d along_surface(std::uint32_t g, const AgentState& a, const Neighbourhood& nb) {
    if (!paths_) return Eigen::Vector3d::Zero();
    const std::vector<float>& dist = paths_->from(g);
    std::uint32_t best = nb.idx[0];
    for (std::size_t k = 1; k < nb.idx.size(); ++k) {
      const std::uint32_t j = nb.idx[k];
      if (!(dist[j] < dist[best])) continue;
      const Eigen::Vector3d d = c_.P.row(j).transpose() - a.projected;
      if ((nb.at_crease() && nb.off_face[k]) || std::abs(d.dot(a.normal)) <= 0.5 * d.norm()) best = j;
    }
    if (best == nb.idx[0]) return Eigen::Vector3d::Zero();
    return toward(c_.P.row(best).transpose() - a.projected, a, nb, c_.normals, best);
  }

  // G, the fit's values-to-gradient map for this agent's neighbourhood; the levels' fields
  // there are computed when first asked for.
  void fit_operator(const AgentState& a, const Neighbourhood& nb) {
    const TangentPatch t = tangent_patch(c_.P, a, nb);
    frame_ = t.frame;
    const auto n = Eigen::Index(nb.idx.size());
    if (c_.o.gradient == Gradient::agent) {
      G_ = gradient_operator(t.uv, Eigen::Map<const Eigen::VectorXd>(nb.weight.data(), n), Eigen::Vector2d::Zero(), c_.radius,
                             c_.o.degree);
    } else {
      const Eigen::Index m = std::min<Eigen::Index>(n, c_.o.min_neighbors);
      G_ = Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, n);
      G_.leftCols(m) = gradient_operator(t.uv.topRows(m), Eigen::VectorXd::Ones(m), t.uv.row(t.nearest).transpose(),
                                         c_.radius, c_.o.degree);
    }
    fields_.assign(std::size_t(coef_.cols()), LevelField{});
  }

  // Level l's potential at the neighbours (nearest first) and the part of it its highest
  // quarter of modes carries: Φ_nb c_l, O(n_M × neighbours) for the first level asked, as the
  // paper's step.
  struct LevelField {
    bool ready = false;
    Eigen::VectorXd u, tail;
  };
  const LevelField& level_field(const Neighbourhood& nb, Eigen::Index l) {
    LevelField& f = fields_[std::size_t(l)];
    if (f.ready) return f;
    const auto n = Eigen::Index(nb.idx.size());
    const auto c = coef_.col(l);
    const auto k = c.size();
    f.u.resize(n);
    f.tail.resize(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto row = c_.phi.row(nb.idx[std::size_t(j)]);
      const double tail = row.tail(tail_).dot(c.tail(tail_));
      f.tail[j] = tail;
      f.u[j] = row.head(k - tail_).dot(c.head(k - tail_)) + tail;
    }
    f.ready = true;
    return f;
  }

  // The finest level whose field is signal at the agent: positive at the nearest point, as heat
  // from a positive source is, with the highest quarter of the modes carrying at most
  // noise_ratio of its value and of its gradient, and the same for the heat of p². The
  // coarsest is trusted always.
  Eigen::Index finest_trusted(const Neighbourhood& nb) {
    const Eigen::Index levels = coef_.cols();
    for (Eigen::Index l = 0; l + 1 < levels; ++l)
      if (resolved_[std::size_t(l)] && trusted(level_field(nb, l), c_.phi.row(nb.idx[0]), l)) return l;
    return levels - 1;
  }
  bool trusted(const LevelField& f, const Eigen::Ref<const Eigen::RowVectorXd>& row, Eigen::Index l) const {
    const double rho = c_.o.noise_ratio;
    if (!(f.u[0] > 0) || std::abs(f.tail[0]) > rho * f.u[0]) return false;
    // The heat of the first source, p², must be signal there too: far from any target both are
    // ringing, and their ratio (the share left) would be noise.
    const auto q = decay_.col(l).cwiseProduct(q_hat_);
    const double qv = row.dot(q), qt = row.tail(tail_).dot(q.tail(tail_));
    if (!(qv > 0) || std::abs(qt) > rho * qv) return false;
    const Eigen::Vector2d full = G_ * f.u, tail = G_ * f.tail;
    return full.squaredNorm() > 0 && tail.norm() <= rho * full.norm();
  }

  const SteerContext& c_;
  double alpha_ = -1;
  std::vector<double> taus_;
  std::vector<bool> resolved_;    // per level: the basis resolves it
  Eigen::MatrixXd decay_, coef_;  // n_M × levels
  Eigen::VectorXd q_hat_;          // Φᵀ M p²
  double p2_sum_ = 0, left_ = 1, freshest_ = 1;
  Eigen::Index tail_ = 1;
  TangentFrame frame_;
  Eigen::Matrix<double, 2, Eigen::Dynamic> G_;
  std::vector<LevelField> fields_;  // this agent's, this step
  RegionLedger ledger_;
  std::vector<int> goal_;        // per agent
  std::vector<bool> escaping_;   // per agent: escaping at its last step
  std::vector<long> depleted_for_;  // per agent: steps in a row it has been where the source is used up
  const CoverageField* field_ = nullptr;
  Result* res_ = nullptr;
  std::vector<std::pair<std::uint32_t, double>> near_;
  std::unique_ptr<SurfaceDistance> paths_;  // journeys' distances (null without the Laplacian's graph)
};

}  // namespace

// Why 50°: a smooth surface curves by r_a / R across the footprint, and the robustness
// corpus's tightest (a torus tube of 1.3 r_a) turns 44° there; a machined part's creases are
// 60–90°, and a cloud's normals estimated across one, or a mesh's crease vertices, lie between
// the faces (45° at a 90° crease), so on the crease itself both faces count: the tool tilts
// over the edge.
double crease_cos() { return std::cos(50.0 * M_PI / 180.0); }

bool on_face(const Eigen::Vector3d& n, const Eigen::Vector3d& face_normal) {
  const double len = n.norm() * face_normal.norm();
  return len > 0 && std::abs(n.dot(face_normal)) >= crease_cos() * len;
}

Eigen::Vector3d unfold(const Eigen::Vector3d& d, const Eigen::Vector3d& n, const Eigen::Vector3d& across) {
  return d - d.dot(n) * n + std::abs(d.dot(n)) * across;
}

std::vector<double> scale_ladder(double tau0, const Eigen::VectorXd& lambda, double ratio, int levels) {
  // λ₁: the first eigenvalue clearly above the constant modes' (a cloud in several pieces has
  // one near-zero eigenvalue per piece).
  const double top = lambda.size() > 0 ? lambda.maxCoeff() : 0.0;
  double lambda1 = 0;
  for (Eigen::Index k = 0; k < lambda.size(); ++k)
    if (lambda[k] > 1e-6 * top) {
      lambda1 = lambda[k];
      break;
    }
  std::vector<double> taus{tau0};
  const int cap = levels > 0 ? levels : 12;
  while (int(taus.size()) < cap && lambda1 > 0 && taus.back() * lambda1 < 1 && ratio > 1) taus.push_back(taus.back() * ratio);
  return taus;
}

std::unique_ptr<Steering> make_steering(const SteerContext& ctx, CoverageField& field) {
  const Options& o = ctx.o;
  switch (o.controller) {
    case Controller::diffusion: return std::make_unique<Diffusion>(ctx, field);
    case Controller::smc:
      if (o.heat != Heat::spectral) fail(Exit::usage, "", "--controller smc steers by the eigenbasis: it needs --heat spectral");
      return std::make_unique<Smc>(ctx, field);
    case Controller::greedy: return std::make_unique<Greedy>(ctx, field);
    case Controller::random: return std::make_unique<RandomWalk>(ctx, field);
    case Controller::multiscale:
      if (o.heat != Heat::spectral)
        fail(Exit::usage, "", "--controller multiscale diffuses in the eigenbasis: it needs --heat spectral");
      return std::make_unique<Multiscale>(ctx, field);
  }
  fail(Exit::internal, "", "unknown controller");
}

}  // namespace tec::coverage
