#include "tec/laplace/laplace.hpp"

#include <omp.h>

#include <chrono>
#include <numeric>

#include "tec/core/error.hpp"
#include "tec/laplace/detail.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/geometry/order.hpp"

namespace tec::laplace {
namespace {

using detail::Clock;
using detail::since;

// omp_set_num_threads for one scope.
struct ScopedThreads {
  int before = omp_get_max_threads();
  explicit ScopedThreads(int n) { omp_set_num_threads(n); }
  ~ScopedThreads() { omp_set_num_threads(before); }
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;
};

void check_points(const Points& p) {
  if (p.rows() == 0) fail(Exit::data, "", "no points");
  if (p.rows() >= Eigen::Index(UINT32_MAX)) fail(Exit::data, "", "more than 2^32 points");
  if (!p.allFinite()) fail(Exit::data, "", "non-finite coordinates");
}

std::vector<Triangle> mesh_triangles(const Points& p, const Faces& f) {
  std::vector<Triangle> soup;
  soup.reserve(std::size_t(f.rows()));
  for (Eigen::Index i = 0; i < f.rows(); ++i) {
    const Triangle t{std::uint32_t(f(i, 0)), std::uint32_t(f(i, 1)), std::uint32_t(f(i, 2))};
    for (auto v : t)
      if (Eigen::Index(v) >= p.rows()) fail(Exit::data, "", "face " + std::to_string(i) + " refers to a missing vertex");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // a collapsed face has no area or edges to glue
    soup.push_back(t);
  }
  return soup;
}

void finish(Result& r) {
  r.seconds.cover = r.op.stats.seconds_cover;
  r.seconds.flips = r.op.stats.seconds_flips;
  r.seconds.assembly = r.op.stats.seconds_assembly;
}

// Maps a result computed on points p(order) back to the input numbering.
Result to_input_order(Result r, const std::vector<std::uint32_t>& order) {
  const std::size_t n = order.size();
  auto back = [&](std::uint32_t k) { return order[k]; };
  std::vector<std::uint32_t> inv(n);
  for (std::size_t k = 0; k < n; ++k) inv[order[k]] = std::uint32_t(k);
  // Column j of the result is column inv[j] of the computed matrix, rows renamed.
  const Eigen::SparseMatrix<double>& c = r.op.C;
  std::vector<int> outer(n + 1, 0), inner(std::size_t(c.nonZeros()));
  std::vector<double> value(std::size_t(c.nonZeros()));
  for (std::size_t j = 0; j < n; ++j) outer[j + 1] = outer[j] + (c.outerIndexPtr()[inv[j] + 1] - c.outerIndexPtr()[inv[j]]);
#pragma omp parallel
  {
    std::vector<std::pair<int, double>> col;
#pragma omp for schedule(dynamic, 4096)
    for (std::int64_t j = 0; j < std::int64_t(n); ++j) {
      col.clear();
      for (int k = c.outerIndexPtr()[inv[std::size_t(j)]]; k < c.outerIndexPtr()[inv[std::size_t(j)] + 1]; ++k)
        col.emplace_back(int(back(std::uint32_t(c.innerIndexPtr()[k]))), c.valuePtr()[k]);
      std::sort(col.begin(), col.end());
      for (std::size_t k = 0; k < col.size(); ++k) {
        inner[std::size_t(outer[std::size_t(j)]) + k] = col[k].first;
        value[std::size_t(outer[std::size_t(j)]) + k] = col[k].second;
      }
    }
  }
  Result out;
  out.op.C = Eigen::Map<const Eigen::SparseMatrix<double>>(Eigen::Index(n), Eigen::Index(n), c.nonZeros(), outer.data(),
                                                           inner.data(), value.data());
  out.op.M.resize(Eigen::Index(n));
  out.op.unreferenced.resize(n);
  out.boundary.resize(r.boundary.size());
  out.normals.resize(r.normals.rows(), 3);
  for (std::size_t k = 0; k < n; ++k) {
    out.op.M[order[k]] = r.op.M[Eigen::Index(k)];
    out.op.unreferenced[order[k]] = r.op.unreferenced[k];
    if (!r.boundary.empty()) out.boundary[order[k]] = r.boundary[k];
    if (r.normals.rows()) out.normals.row(order[k]) = r.normals.row(Eigen::Index(k));
  }
  out.soup = std::move(r.soup);
  for (Triangle& t : out.soup)
    for (auto& v : t) v = back(v);
  out.op.faces = std::move(r.op.faces);
  for (auto& t : out.op.faces.vertices)
    for (auto& v : t) v = back(v);
  out.op.unreferenced_count = r.op.unreferenced_count;
  out.op.components = r.op.components;
  out.op.stats = r.op.stats;
  out.boundary_count = r.boundary_count;
  out.seconds = r.seconds;
  return out;
}

// k nearest neighbours in the input numbering, found on a spatially sorted copy (much faster
// for unordered clouds); each row ordered by distance, then label.
std::vector<std::uint32_t> neighbors_by_label(const Points& p, int k) {
  const std::vector<std::uint32_t> order = morton_order(p);
  Points q(p.rows(), 3);
  for (Eigen::Index r = 0; r < p.rows(); ++r) q.row(r) = p.row(order[std::size_t(r)]);
  const std::vector<std::uint32_t> t = nearest_neighbors(q, k);
  std::vector<std::uint32_t> out(t.size());
  const std::size_t kk = std::size_t(k);
#pragma omp parallel
  {
    std::vector<std::pair<double, std::uint32_t>> row(kk);
#pragma omp for schedule(static)
    for (std::int64_t r = 0; r < std::int64_t(order.size()); ++r) {
      const std::uint32_t i = order[std::size_t(r)];
      for (std::size_t j = 0; j < kk; ++j) {
        const std::uint32_t v = order[t[std::size_t(r) * kk + j]];
        row[j] = {(p.row(v) - p.row(i)).squaredNorm(), v};
      }
      std::sort(row.begin(), row.end());
      for (std::size_t j = 0; j < kk; ++j) out[std::size_t(i) * kk + j] = row[j].second;
    }
  }
  return out;
}

// An order of the points that depends only on the geometry and the input labels, not on
// where the cloud sits or how it is turned: breadth first over the neighbour graph, from the
// lowest unvisited label, neighbours nearest first. It is spatially coherent (fast), and with
// it every later tie resolves the same way for a moved or rotated copy of the cloud.
std::vector<std::uint32_t> canonical_order(std::size_t n, const std::vector<std::uint32_t>& nbr, int k) {
  std::vector<std::uint32_t> order;
  order.reserve(n);
  std::vector<char> seen(n, 0);
  for (std::size_t s = 0; s < n; ++s) {
    if (seen[s]) continue;
    seen[s] = 1;
    std::size_t head = order.size();
    order.push_back(std::uint32_t(s));
    while (head < order.size()) {
      const std::uint32_t v = order[head++];
      for (int j = 0; j < k; ++j) {
        const std::uint32_t w = nbr[std::size_t(v) * std::size_t(k) + std::size_t(j)];
        if (!seen[w]) {
          seen[w] = 1;
          order.push_back(w);
        }
      }
    }
  }
  return order;
}

// Triangles as (lowest, middle, highest label), sorted, duplicates by the fan that made them:
// the tufted cover then depends on which triangles there are, not on the order or
// orientation in which the fans emitted them.
void canonical_soup(std::vector<Triangle>& soup, std::size_t n) {
  struct Keyed {
    Triangle t;
    std::uint32_t owner;
  };
  std::vector<Keyed> keyed(soup.size());
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::size_t i = 0; i < soup.size(); ++i) {
    Triangle t = soup[i];
    std::sort(t.begin(), t.end());
    keyed[i] = {t, soup[i][0]};
    ++start[t[0] + 1];
  }
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<Keyed> bucketed(soup.size());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const Keyed& k : keyed) bucketed[fill[k.t[0]]++] = k;
  }
#pragma omp parallel for schedule(dynamic, 4096)
  for (std::int64_t v = 0; v < std::int64_t(n); ++v)
    std::sort(bucketed.begin() + start[std::size_t(v)], bucketed.begin() + start[std::size_t(v) + 1],
              [](const Keyed& a, const Keyed& b) {
                return std::tie(a.t[1], a.t[2], a.owner) < std::tie(b.t[1], b.t[2], b.owner);
              });
  for (std::size_t i = 0; i < soup.size(); ++i) soup[i] = bucketed[i].t;
}

Result from_neighbors(const Points& p, const std::vector<std::uint32_t>& nbr, const Options& opt, Result r) {
  auto t = Clock::now();
  report(opt.progress, "normals", -1);
  r.normals = neighbor_normals(p, nbr, opt.n_neighbors, opt.compat);
  r.seconds.normals = since(t);
  t = Clock::now();
  report(opt.progress, "fans", -1);
  FanResult fans = delaunay_fans(p, r.normals, nbr, opt.n_neighbors, opt.compat);
  r.seconds.fans = since(t);
  r.boundary = std::move(fans.boundary);
  for (auto b : r.boundary) r.boundary_count += b;
  r.soup = std::move(fans.triangles);
  if (opt.compat == Compat::none) canonical_soup(r.soup, std::size_t(p.rows()));
  TuftedOptions to;
  to.mollify_factor = opt.mollify_factor;
  to.scale = 0.5 / 3.0;  // two sheets, and each triangle appears in about three fans
  to.keep_faces = opt.keep_faces;
  report(opt.progress, "operator", -1);
  r.op = tufted_laplacian(p, r.soup, to);
  finish(r);
  return r;
}

// For each point the lowest label at exactly the same position (itself if none).
std::vector<std::uint32_t> coincident_representatives(const Points& p) {
  std::vector<std::uint32_t> idx(static_cast<std::size_t>(p.rows()));
  std::iota(idx.begin(), idx.end(), 0u);
  auto less = [&](std::uint32_t a, std::uint32_t b) {
    for (int k = 0; k < 3; ++k)
      if (p(a, k) != p(b, k)) return p(a, k) < p(b, k);
    return a < b;
  };
  std::sort(idx.begin(), idx.end(), less);
  std::vector<std::uint32_t> rep(idx.size());
  for (std::size_t i = 0; i < idx.size(); ++i)
    rep[idx[i]] = i > 0 && p.row(idx[i]) == p.row(idx[i - 1]) ? rep[idx[i - 1]] : idx[i];
  return rep;
}

// The operator of the distinct points, with every further copy of a point made an
// unreferenced point (C_ii = 1, M_ii = 1e-3 min M): coincident points have no area between
// them, and keeping them would make slivers whose tiny masses ruin the conditioning.
Result with_duplicates(const Points& p, const std::vector<std::uint32_t>& rep, const Options& opt) {
  std::vector<std::uint32_t> keep;
  for (std::size_t i = 0; i < rep.size(); ++i)
    if (rep[i] == i) keep.push_back(std::uint32_t(i));
  Points q(Eigen::Index(keep.size()), 3);
  for (std::size_t k = 0; k < keep.size(); ++k) q.row(Eigen::Index(k)) = p.row(keep[k]);
  Result u = point_cloud_laplacian(q, opt);
  const std::size_t n = rep.size();
  Result r;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(std::size_t(u.op.C.nonZeros()) + n - keep.size());
  for (int c = 0; c < u.op.C.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(u.op.C, c); it; ++it)
      t.emplace_back(int(keep[std::size_t(it.row())]), int(keep[std::size_t(it.col())]), it.value());
  r.op.M = Eigen::VectorXd::Zero(Eigen::Index(n));
  r.op.unreferenced.assign(n, 1);
  r.boundary.assign(n, 0);
  r.normals = Points::Zero(Eigen::Index(n), 3);
  double min_mass = INFINITY;
  for (std::size_t k = 0; k < keep.size(); ++k) {
    r.op.M[keep[k]] = u.op.M[Eigen::Index(k)];
    r.op.unreferenced[keep[k]] = u.op.unreferenced[k];
    r.boundary[keep[k]] = u.boundary[k];
    r.normals.row(keep[k]) = u.normals.row(Eigen::Index(k));
    if (!u.op.unreferenced[k]) min_mass = std::min(min_mass, u.op.M[Eigen::Index(k)]);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (rep[i] != i) {
      t.emplace_back(int(i), int(i), 1.0);
      r.op.M[Eigen::Index(i)] = 1e-3 * (std::isfinite(min_mass) ? min_mass : 1.0);
      r.normals.row(Eigen::Index(i)) = r.normals.row(rep[i]);
    }
  r.op.C.resize(Eigen::Index(n), Eigen::Index(n));
  r.op.C.setFromTriplets(t.begin(), t.end());
  r.op.unreferenced_count = u.op.unreferenced_count + (n - keep.size());
  r.op.components = u.op.components;
  r.op.stats = u.op.stats;
  r.duplicates = n - keep.size();
  r.boundary_count = u.boundary_count;
  r.soup = std::move(u.soup);
  for (Triangle& tri : r.soup)
    for (auto& v : tri) v = keep[v];
  r.op.faces = std::move(u.op.faces);
  for (auto& tri : r.op.faces.vertices)
    for (auto& v : tri) v = keep[v];
  r.seconds = u.seconds;
  return r;
}

}  // namespace

int construction_threads(Eigen::Index n) { return n < kParallelPoints ? 1 : omp_get_max_threads(); }

Result point_cloud_laplacian(const Points& p, const Options& opt) {
  check_points(p);
  const ScopedThreads threads(construction_threads(p.rows()));
  Result r;
  auto t = Clock::now();
  report(opt.progress, "knn", -1);
  if (opt.compat == Compat::none) {
    const std::vector<std::uint32_t> rep = coincident_representatives(p);
    for (std::size_t i = 0; i < rep.size(); ++i)
      if (rep[i] != i) return with_duplicates(p, rep, opt);
  }
  if (opt.compat == Compat::robust_laplacian) {
    // The reference's order of work throughout, so that its ties resolve as they did there.
    const std::vector<std::uint32_t> nbr = nearest_neighbors(p, opt.n_neighbors);
    r.seconds.knn = since(t);
    return from_neighbors(p, nbr, opt, std::move(r));
  }
  if (Eigen::Index(opt.n_neighbors) + 1 > p.rows()) nearest_neighbors(p, opt.n_neighbors);  // its error message
  const std::vector<std::uint32_t> nbr0 = neighbors_by_label(p, opt.n_neighbors);
  r.seconds.knn = since(t);
  t = Clock::now();
  const std::size_t n = std::size_t(p.rows()), k = std::size_t(opt.n_neighbors);
  const std::vector<std::uint32_t> order = canonical_order(n, nbr0, opt.n_neighbors);
  std::vector<std::uint32_t> inv(n);
  for (std::size_t i = 0; i < n; ++i) inv[order[i]] = std::uint32_t(i);
  Points q(p.rows(), 3);
  std::vector<std::uint32_t> nbr(nbr0.size());
  for (std::size_t i = 0; i < n; ++i) {
    q.row(Eigen::Index(i)) = p.row(order[i]);
    for (std::size_t j = 0; j < k; ++j) nbr[i * k + j] = inv[nbr0[std::size_t(order[i]) * k + j]];
  }
  r.seconds.reorder = since(t);
  r = from_neighbors(q, nbr, opt, std::move(r));
  t = Clock::now();
  Result out = to_input_order(std::move(r), order);
  out.seconds.reorder += since(t);
  return out;
}

// Vertices on an edge that only one face uses: a mesh's boundary.
void mesh_boundary(const std::vector<Triangle>& soup, std::size_t n, Result& r) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(soup.size() * 3);
  for (const Triangle& t : soup)
    for (int k = 0; k < 3; ++k) edges.push_back(std::minmax(t[std::size_t(k)], t[std::size_t((k + 1) % 3)]));
  std::sort(edges.begin(), edges.end());
  r.boundary.assign(n, 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) r.boundary[edges[i].first] = r.boundary[edges[i].second] = 1;
    i = j;
  }
  for (auto b : r.boundary) r.boundary_count += b;
}

Result mesh_laplacian(const Points& p, const Faces& f, const Options& opt) {
  check_points(p);
  const ScopedThreads threads(construction_threads(p.rows()));
  Result r;
  r.soup = mesh_triangles(p, f);
  mesh_boundary(r.soup, std::size_t(p.rows()), r);
  TuftedOptions to;
  to.mollify_factor = opt.mollify_factor;
  to.scale = 0.5;
  to.keep_faces = opt.keep_faces;
  r.op = tufted_laplacian(p, r.soup, to);
  finish(r);
  return r;
}

Result cotan_laplacian(const Points& p, const Faces& f) {
  check_points(p);
  Result r;
  r.soup = mesh_triangles(p, f);
  mesh_boundary(r.soup, std::size_t(p.rows()), r);
  // The cover of a manifold mesh without flips is two copies of it: scale ½ undoes the doubling.
  TuftedOptions to;
  to.mollify_factor = 0;
  to.flip = false;
  to.scale = 0.5;
  r.op = tufted_laplacian(p, r.soup, to);
  finish(r);
  return r;
}

double neighbor_spacing(const Points& p, int k) {
  const Eigen::Index n = p.rows();
  if (n < 2) return 0.0;
  const int kk = int(std::min<Eigen::Index>(k, n - 1));
  KdTree tree(p);
  std::vector<double> mean(static_cast<std::size_t>(n));
#pragma omp parallel
  {
    std::vector<std::uint32_t> idx;
    std::vector<double> d2;
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i) {
      tree.knn(p.row(i).transpose(), std::size_t(kk) + 1, idx, d2);
      double s = 0;
      for (std::size_t j = 1; j < idx.size(); ++j) s += std::sqrt(d2[j]);
      mean[std::size_t(i)] = s / double(kk);
    }
  }
  double sum = 0;
  for (double m : mean) sum += m;
  return sum / double(n);
}

}  // namespace tec::laplace
