#include "tec/geodesic/heat.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "tec/core/error.hpp"
#include "tec/spectral/cholmod.hpp"

namespace tec::geodesic {
namespace {

// An intrinsic triangle laid out in the plane from its edge lengths (edge k from vertex k to
// k+1): p0 at the origin, p1 on the x axis, p2 above it.
struct Layout {
  Eigen::Vector2d p[3];
  double area = 0;
  explicit Layout(const std::array<double, 3>& l) {
    const double x = (l[0] * l[0] + l[2] * l[2] - l[1] * l[1]) / (2 * l[0]);
    p[0] = Eigen::Vector2d::Zero();
    p[1] = Eigen::Vector2d(l[0], 0);
    p[2] = Eigen::Vector2d(x, std::sqrt(std::max(0.0, l[2] * l[2] - x * x)));
    area = 0.5 * l[0] * p[2].y();
  }
  // The cotangent of the angle at vertex k.
  double cot(int k) const {
    const Eigen::Vector2d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
    return a.dot(b) / std::abs(a.x() * b.y() - a.y() * b.x());
  }
};

}  // namespace

HeatMethod::HeatMethod(const Points& points, const laplace::Result& lap, const Options& o) : points_(points), lap_(lap) {
  if (lap.op.faces.vertices.empty() && lap.soup.empty())
    fail(Exit::data, "", "no triangles: the points span no surface (all on a line?), so there is no distance along one");
  if (lap.op.faces.vertices.empty())
    fail(Exit::internal, "", "the heat method needs the Laplacian's faces (laplace::Options::keep_faces)");
  double sum = 0;
  std::size_t count = 0;
  for (const auto& l : lap.op.faces.lengths)
    for (double e : l) sum += e, ++count;
  const double mean_edge = count ? sum / double(count) : 0.0;
  t_ = o.time_factor * mean_edge * mean_edge;
  components_ = graph_components(lap.op.C, points);
  const auto start = std::chrono::steady_clock::now();
  Eigen::SparseMatrix<double> M(lap.op.M.size(), lap.op.M.size());
  M.reserve(Eigen::VectorXi::Ones(lap.op.M.size()));
  for (Eigen::Index i = 0; i < lap.op.M.size(); ++i) M.insert(i, i) = lap.op.M[i];
  heat_ = std::make_unique<spectral::CholmodFactor>(M + t_ * lap.op.C);
  // C is singular (a constant per component): a shift far below its smallest nonzero
  // eigenvalue makes it definite and leaves the field's divergence, which sums to zero on each
  // component, alone but for a constant the shift below removes.
  const double shift = 1e-10 * lap.op.C.diagonal().maxCoeff() / lap.op.M.maxCoeff();
  poisson_ = std::make_unique<spectral::CholmodFactor>(lap.op.C + shift * M);
  factorize_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

HeatMethod::~HeatMethod() = default;

Eigen::VectorXd HeatMethod::distance(const std::vector<std::uint32_t>& sources) const {
  const Eigen::Index n = lap_.op.M.size();
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(n), u(n), div = Eigen::VectorXd::Zero(n), phi(n);
  for (std::uint32_t s : sources) delta[s] = 1;
  heat_->solve(delta.data(), u.data());
  // X = −∇u / |∇u| on each face, and its integrated divergence at the vertices,
  // ½ Σ cot θ₁ (e₁·X) + cot θ₂ (e₂·X) (e the edges from the vertex, θ the angles opposite).
  const auto& F = lap_.op.faces;
  for (std::size_t f = 0; f < F.vertices.size(); ++f) {
    const Layout L(F.lengths[f]);
    if (!(L.area > 0)) continue;
    const auto& v = F.vertices[f];
    Eigen::Vector2d grad = Eigen::Vector2d::Zero();  // ∇u × 2A: Σ u_k (the edge opposite k, turned a quarter)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d e = L.p[(k + 2) % 3] - L.p[(k + 1) % 3];
      grad += u[v[std::size_t(k)]] * Eigen::Vector2d(-e.y(), e.x());
    }
    if (!(grad.norm() > 0)) continue;
    const Eigen::Vector2d X = -grad.normalized();
    const double c[3] = {L.cot(0), L.cot(1), L.cot(2)};
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      div[v[std::size_t(i)]] += 0.5 * F.scale * (c[k] * (L.p[j] - L.p[i]).dot(X) + c[j] * (L.p[k] - L.p[i]).dot(X));
    }
  }
  // C = −scale × the cotan Laplacian: C φ = −div.
  const Eigen::VectorXd rhs = -div;
  poisson_->solve(rhs.data(), phi.data());
  // Each component shifted so that its least value is 0; those without a source are out of reach.
  const int parts = components_.count();
  std::vector<double> low(std::size_t(parts), std::numeric_limits<double>::infinity());
  std::vector<std::uint8_t> has_source(std::size_t(parts), 0);
  for (std::uint32_t s : sources) has_source[std::size_t(components_.of[s])] = 1;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!lap_.op.unreferenced[std::size_t(i)]) low[std::size_t(components_.of[std::size_t(i)])] = std::min(low[std::size_t(components_.of[std::size_t(i)])], phi[i]);
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = std::size_t(components_.of[std::size_t(i)]);
    d[i] = lap_.op.unreferenced[std::size_t(i)] || !has_source[k] ? std::numeric_limits<double>::infinity() : phi[i] - low[k];
  }
  for (std::uint32_t s : sources)
    if (!lap_.op.unreferenced[s]) d[s] = 0;
  return d;
}

}  // namespace tec::geodesic
