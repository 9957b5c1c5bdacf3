#include "tec/laplace/fans.hpp"
#include "tec/laplace/detail.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "tec/core/error.hpp"
#include "tec/geometry/kdtree.hpp"

namespace tec::laplace {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The reference's "innocent numerical parameters", in units of the neighbourhood's length scale.
constexpr double kPerturb = 1e-7;
constexpr double kCollinear = 1e-5;
constexpr double kOutside = 1e-4;

struct V2 {
  double x, y;
};
V2 operator-(V2 a, V2 b) { return {a.x - b.x, a.y - b.y}; }
V2 operator*(double s, V2 a) { return {s * a.x, s * a.y}; }
V2 operator+(V2 a, V2 b) { return {a.x + b.x, a.y + b.y}; }
double norm(V2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }
double norm2(V2 a) { return a.x * a.x + a.y * a.y; }
double cross(V2 a, V2 b) { return a.x * b.y - a.y * b.x; }
V2 unit(V2 a) { return (1.0 / norm(a)) * a; }
V2 rot90(V2 a) { return {-a.y, a.x}; }

// Triangles of the Delaunay triangulation of `pts` (the centre at the origin) that are incident
// on the centre, found by walking the angularly sorted neighbours.
// Long because the walk round the centre and its two compatibility branches (robust_laplacian's
// own choices, kept bit for bit under --compat) share the sorted neighbours and the open fan.
void fan(const std::vector<V2>& coords, std::uint32_t centre, const std::uint32_t* nbr, Compat compat,
         std::vector<Triangle>& out, std::uint8_t& boundary) {
  const std::size_t n = coords.size();
  const double scale = norm(coords.back());
  if (!std::isfinite(scale) || scale <= 0) return;  // hopelessly degenerate: no triangles
  std::vector<V2> p = coords;
  for (std::size_t i = 0; i < n; ++i) {
    if (norm(p[i]) >= scale * kPerturb) continue;
    // Push neighbours sitting on the centre out a little, at index-dependent radii so that
    // they do not become co-circular.
    V2 dir = unit(p[i]);
    if (!std::isfinite(dir.x) || !std::isfinite(dir.y)) {
      const double a = 2.0 * kPi * double(i) / double(n);
      dir = {std::cos(a), std::sin(a)};
    }
    p[i] = ((1.0 + double(i) / double(n)) * scale * kPerturb * 10) * dir;
  }
  std::size_t closest = 0;
  double closest_dist = INFINITY;
  for (std::size_t i = 0; i < n; ++i)
    if (norm(p[i]) < closest_dist) {
      closest_dist = norm(p[i]);
      closest = i;
    }
  std::vector<double> angle(n);
  for (std::size_t i = 0; i < n; ++i) angle[i] = std::atan2(p[i].y, p[i].x);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return angle[a] < angle[b]; });
  double largest_gap = -1;
  std::size_t gap_end = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const double ai = angle[order[i]], aj = angle[order[j]];
    double gap = aj - ai;
    if (i + 1 == n) gap = compat == Compat::robust_laplacian ? aj - (ai + 2 * kPi) : aj + 2 * kPi - ai;
    if (gap > largest_gap) {
      largest_gap = gap;
      gap_end = j;
    }
  }
  const bool has_boundary = largest_gap > kPi - kCollinear;
  const std::size_t first = has_boundary ? gap_end : std::size_t(std::find(order.begin(), order.end(), closest) - order.begin());
  std::rotate(order.begin(), order.begin() + std::ptrdiff_t(first), order.end());
  boundary = has_boundary;

  const std::size_t search_end = n + (has_boundary ? 0 : 1);
  std::size_t start = 0;
  while (start < n) {
    const std::size_t is = order[start];
    const V2 sp = p[is], sd = unit(sp);
    bool found = false;
    for (std::size_t end = start + 1; end < search_end; ++end) {
      const std::size_t ie = order[end % n];
      const V2 ep = p[ie], ed = unit(ep);
      if (std::fabs(cross(sd, ed)) < kCollinear) continue;
      // Circumcentre: where the perpendicular bisectors of the two legs meet.
      const V2 o1 = 0.5 * sp, d1 = rot90(sd), o2 = 0.5 * ep, d2 = -1.0 * rot90(ed);
      const double t = cross(o2 - o1, d2) / cross(d1, d2);
      const V2 cc = o1 + t * d1;
      const double radius = norm(cc);
      double nearest2 = INFINITY;
      double conservative = radius - scale * kOutside;
      conservative *= conservative;
      for (std::size_t q = 0; q < n; ++q) {
        if (q == is || q == ie) continue;
        nearest2 = std::fmin(nearest2, norm2(cc - p[q]));
        if (nearest2 < conservative) break;  // strictly inside already
      }
      // Accept a barely empty circle: the angular walk already prevents overlapping triangles,
      // the risk is finding none.
      if (std::sqrt(nearest2) + scale * kOutside > radius) {
        out.push_back({centre, nbr[is], nbr[ie]});
        start = end;
        found = true;
        break;
      }
    }
    if (!found) ++start;
  }
}

}  // namespace

std::vector<std::uint32_t> nearest_neighbors(const Points& p, int k) {
  const Eigen::Index n = p.rows();
  if (k < 1) fail(Exit::usage, "", "the neighbour count must be at least 1");
  if (Eigen::Index(k) + 1 > n)
    fail(Exit::data, "", std::to_string(n) + " points are too few for " + std::to_string(k) +
                             " neighbours each (need at least " + std::to_string(k + 1) + ")");
  KdTree tree(p);
  std::vector<std::uint32_t> table(std::size_t(n) * std::size_t(k));
#pragma omp parallel
  {
    std::vector<std::uint32_t> idx;
    std::vector<double> d2;
#pragma omp for schedule(dynamic, 1024)
    for (Eigen::Index i = 0; i < n; ++i) {
      tree.knn(p.row(i).transpose(), std::size_t(k) + 1, idx, d2);
      auto self = std::find(idx.begin(), idx.end(), std::uint32_t(i));
      if (self != idx.end()) idx.erase(self);
      idx.resize(std::size_t(k));  // more than k+1 coincident points: the last one goes
      std::copy(idx.begin(), idx.end(), table.begin() + std::ptrdiff_t(std::size_t(i) * std::size_t(k)));
    }
  }
  return table;
}

Points neighbor_normals(const Points& p, const std::vector<std::uint32_t>& nbr, int k, Compat compat) {
  const Eigen::Index n = p.rows();
  Points normals(n, 3);
  // The reference divides the neighbour sum by k+1, which pulls the "centroid" toward the origin.
  const double divisor = compat == Compat::robust_laplacian ? k + 1.0 : double(k);
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::uint32_t* row = nbr.data() + std::size_t(i) * std::size_t(k);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int j = 0; j < k; ++j) c += p.row(row[j]).transpose();
    c /= divisor;
    if (compat == Compat::robust_laplacian) {
      // The reference's SVD, for its sign too: a mirrored tangent frame walks the fan the
      // other way round and can resolve near-co-circular neighbours differently.
      Eigen::Matrix<double, 3, Eigen::Dynamic> a(3, k);
      for (int j = 0; j < k; ++j) a.col(j) = p.row(row[j]).transpose() - c;
      Eigen::JacobiSVD<Eigen::Matrix<double, 3, Eigen::Dynamic>> svd(a, Eigen::ComputeThinU);
      normals.row(i) = svd.matrixU().col(2).normalized().transpose();
      continue;
    }
    // Smallest left singular vector of the 3×k offsets = eigenvector of the smallest
    // eigenvalue of their 3×3 scatter matrix.
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    for (int j = 0; j < k; ++j) {
      const Eigen::Vector3d d = p.row(row[j]).transpose() - c;
      s += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s);
    Eigen::Vector3d nn = es.eigenvectors().col(0).normalized();
    // A sign the geometry fixes: the two nearest non-collinear neighbours turn counter-
    // clockwise about n. (An eigensolver's sign can flip for a moved or turned copy, and a
    // mirrored tangent frame walks the fan the other way round.)
    const Eigen::Vector3d d0 = p.row(row[0]).transpose() - p.row(i).transpose();
    for (int j = 1; j < k; ++j) {
      const Eigen::Vector3d dj = p.row(row[j]).transpose() - p.row(i).transpose();
      const double turn = nn.dot(d0.cross(dj));
      if (std::abs(turn) > 1e-6 * d0.norm() * dj.norm()) {
        if (turn < 0) nn = -nn;
        break;
      }
    }
    normals.row(i) = nn.transpose();
  }
  return normals;
}

FanResult delaunay_fans(const Points& p, const Points& normals, const std::vector<std::uint32_t>& nbr, int k,
                        Compat compat) {
  const Eigen::Index n = p.rows();
  std::vector<std::vector<Triangle>> per_point(static_cast<std::size_t>(n));
  FanResult r;
  r.boundary.assign(std::size_t(n), 0);
#pragma omp parallel
  {
    std::vector<V2> coords(static_cast<std::size_t>(k));
#pragma omp for schedule(dynamic, 256)
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d c = p.row(i).transpose(), nn = normals.row(i).transpose();
      Eigen::Vector3d bx, by;
      detail::tangent_basis(nn, bx, by);
      const std::uint32_t* row = nbr.data() + std::size_t(i) * std::size_t(k);
      for (int j = 0; j < k; ++j) {
        Eigen::Vector3d v = p.row(row[j]).transpose() - c;
        v -= v.dot(nn) * nn;
        coords[std::size_t(j)] = {bx.dot(v), by.dot(v)};
      }
      fan(coords, std::uint32_t(i), row, compat, per_point[std::size_t(i)], r.boundary[std::size_t(i)]);
    }
  }
  std::size_t total = 0;
  for (const auto& t : per_point) total += t.size();
  r.triangles.reserve(total);
  for (auto& t : per_point) r.triangles.insert(r.triangles.end(), t.begin(), t.end());
  return r;
}

}  // namespace tec::laplace
