#include "tec/laplace/laplace.hpp"

#include <chrono>

#include "tec/core/error.hpp"
#include "tec/geometry/kdtree.hpp"

namespace tec::laplace {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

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

}  // namespace

Result point_cloud_laplacian(const Points& p, const Options& opt) {
  check_points(p);
  Result r;
  auto t = Clock::now();
  const std::vector<std::uint32_t> nbr = nearest_neighbors(p, opt.n_neighbors);
  r.seconds.knn = since(t);
  t = Clock::now();
  r.normals = neighbor_normals(p, nbr, opt.n_neighbors, opt.compat);
  r.seconds.normals = since(t);
  t = Clock::now();
  FanResult fans = delaunay_fans(p, r.normals, nbr, opt.n_neighbors, opt.compat);
  r.seconds.fans = since(t);
  r.boundary = std::move(fans.boundary);
  for (auto b : r.boundary) r.boundary_count += b;
  r.soup = std::move(fans.triangles);
  TuftedOptions to;
  to.mollify_factor = opt.mollify_factor;
  to.scale = 0.5 / 3.0;  // two sheets, and each triangle appears in about three fans
  r.op = tufted_laplacian(p, r.soup, to);
  finish(r);
  return r;
}

Result mesh_laplacian(const Points& p, const Faces& f, const Options& opt) {
  check_points(p);
  Result r;
  r.soup = mesh_triangles(p, f);
  TuftedOptions to;
  to.mollify_factor = opt.mollify_factor;
  to.scale = 0.5;
  r.op = tufted_laplacian(p, r.soup, to);
  finish(r);
  return r;
}

Result cotan_laplacian(const Points& p, const Faces& f) {
  check_points(p);
  Result r;
  r.soup = mesh_triangles(p, f);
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
