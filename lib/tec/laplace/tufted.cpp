#include "tec/laplace/tufted.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <numeric>

#include "tec/core/disjoint_sets.hpp"
#include "tec/core/error.hpp"
#include "tec/laplace/detail.hpp"

namespace tec::laplace {
namespace {

using detail::Clock;
using detail::since;

double heron(double a, double b, double c) {
  const double s = 0.5 * (a + b + c);
  return std::sqrt(std::fmax(0.0, s * (s - a) * (s - b) * (s - c)));
}

// Half the cotangent of the angle opposite edge l_ij in the triangle (l_ij, l_jk, l_ki).
double half_cot(double lij, double ljk, double lki) {
  return (-lij * lij + ljk * ljk + lki * lki) / (4.0 * heron(lij, ljk, lki)) / 2.0;
}

// Cover halfedges live in fixed slots, three per face: next() is the following slot. Face
// 2f is soup face f (a,b,c) as given, face 2f+1 its back (a,c,b).
inline std::uint32_t next_of(std::uint32_t h) { return h - h % 3 + (h % 3 + 1) % 3; }

struct Cover {
  std::vector<std::uint32_t> tail, twin, edge;  // per halfedge
  std::vector<std::uint32_t> half;              // per cover edge: its representative halfedge
  std::vector<double> length;                   // per cover edge
};

// The other sheet's copy of a front halfedge (and back to front): front slot j ↔ back slot 2−j.
inline std::uint32_t other_sheet(std::uint32_t h) {
  const std::uint32_t base = h - h % 6, j = h % 6;
  return base + (j < 3 ? 3 + (2 - j) : 2 - (j - 3));
}

struct SoupEdges {
  std::vector<std::uint32_t> sides;   // face-sides (3f+k) grouped by edge, each group in soup order
  std::vector<std::uint32_t> offset;  // edge e's sides are sides[offset[e] .. offset[e+1])
};

// Unique undirected edges of the soup, numbered by first appearance (face order, then side order).
SoupEdges group_edges(const std::vector<Triangle>& soup, std::size_t nverts) {
  const std::size_t ns = soup.size() * 3;
  auto lo = [&](std::uint32_t s) { const Triangle& t = soup[s / 3]; return std::min(t[s % 3], t[(s % 3 + 1) % 3]); };
  auto hi = [&](std::uint32_t s) { const Triangle& t = soup[s / 3]; return std::max(t[s % 3], t[(s % 3 + 1) % 3]); };
  // Bucket sides by their lower vertex (stable), then order each small bucket by upper vertex.
  std::vector<std::uint32_t> start(nverts + 1, 0);
  for (std::uint32_t s = 0; s < ns; ++s) ++start[lo(s) + 1];
  for (std::size_t v = 0; v < nverts; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> bucketed(ns);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t s = 0; s < ns; ++s) bucketed[fill[lo(s)]++] = s;
  }
#pragma omp parallel for schedule(dynamic, 4096)
  for (std::int64_t v = 0; v < std::int64_t(nverts); ++v)
    std::stable_sort(bucketed.begin() + start[v], bucketed.begin() + start[v + 1],
                     [&](std::uint32_t a, std::uint32_t b) { return hi(a) < hi(b); });
  // Runs of equal (lo, hi) are the edges; number them by their first side.
  std::vector<std::uint32_t> run_of_first(ns, UINT32_MAX);
  std::vector<std::uint32_t> run_begin;
  for (std::size_t i = 0; i < ns; ++i)
    if (i == 0 || lo(bucketed[i]) != lo(bucketed[i - 1]) || hi(bucketed[i]) != hi(bucketed[i - 1])) {
      run_of_first[bucketed[i]] = std::uint32_t(run_begin.size());
      run_begin.push_back(std::uint32_t(i));
    }
  run_begin.push_back(std::uint32_t(ns));
  SoupEdges out;
  out.sides.reserve(ns);
  out.offset.reserve(run_begin.size());
  for (std::uint32_t s = 0; s < ns; ++s) {
    const std::uint32_t r = run_of_first[s];
    if (r == UINT32_MAX) continue;
    out.offset.push_back(std::uint32_t(out.sides.size()));
    out.sides.insert(out.sides.end(), bucketed.begin() + run_begin[r], bucketed.begin() + run_begin[r + 1]);
  }
  out.offset.push_back(std::uint32_t(out.sides.size()));
  return out;
}

Cover build_cover(const Points& p, const std::vector<Triangle>& soup, const SoupEdges& se,
                  const std::vector<double>& soup_len) {
  const std::size_t nf = soup.size(), ne = se.offset.size() - 1;
  Cover c;
  c.tail.resize(6 * nf);
  c.twin.assign(6 * nf, UINT32_MAX);
  c.edge.resize(6 * nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const Triangle& t = soup[f];
    for (int j = 0; j < 3; ++j) c.tail[6 * f + j] = t[j];
    c.tail[6 * f + 3] = t[0];  // back face (a, c, b)
    c.tail[6 * f + 4] = t[2];
    c.tail[6 * f + 5] = t[1];
  }
  // Soup edge e with m sides becomes m cover edges: pair m−1 keeps id e, pairs 0..m−2 get new
  // ids after all soup edges, in soup edge order (as the reference creates them).
  std::vector<std::uint32_t> new_first(ne + 1, 0);
  for (std::size_t e = 0; e < ne; ++e) new_first[e + 1] = new_first[e] + (se.offset[e + 1] - se.offset[e] - 1);
  const std::size_t nce = ne + new_first[ne];
  c.half.resize(nce);
  c.length.resize(nce);
#pragma omp parallel
  {
    std::vector<std::pair<double, std::uint32_t>> around;
#pragma omp for schedule(dynamic, 1024)
    for (std::int64_t e = 0; e < std::int64_t(ne); ++e) {
      const std::uint32_t* s = se.sides.data() + se.offset[e];
      const std::uint32_t m = se.offset[e + 1] - se.offset[e];
      const std::uint32_t first_front = 6 * (s[0] / 3) + s[0] % 3;
      const std::uint32_t a = c.tail[first_front], b = c.tail[next_of(first_front)];
      const Eigen::Vector3d pa = p.row(a).transpose();
      Eigen::Vector3d bx, by;
      const Eigen::Vector3d dir = p.row(b).transpose() - pa;
      detail::tangent_basis(dir.normalized(), bx, by);
      around.clear();
      // The reference visits an edge's faces first, last, last-but-one, …, second (its sibling
      // cycle); equal angles (duplicate triangles) keep that order.
      for (std::uint32_t q = 0; q < m; ++q) {
        const std::uint32_t i = q == 0 ? 0 : m - q;
        const Triangle& t = soup[s[i] / 3];
        const Eigen::Vector3d out = (p.row(t[(s[i] % 3 + 2) % 3]).transpose() - pa).normalized();
        around.emplace_back(std::atan2(by.dot(out), bx.dot(out)), 6 * (s[i] / 3) + s[i] % 3);
      }
      std::stable_sort(around.begin(), around.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
      auto oriented = [&](std::uint32_t h) { return c.tail[h] == a; };
      std::uint32_t cur = around[0].second;
      if (!oriented(cur)) cur = other_sheet(cur);
      for (std::uint32_t i = 0; i < m; ++i) {
        std::uint32_t nxt = around[(i + 1) % m].second;
        if (oriented(cur) == oriented(nxt)) nxt = other_sheet(nxt);
        const std::uint32_t id = i + 1 == m ? std::uint32_t(e) : std::uint32_t(ne + new_first[e] + i);
        c.twin[cur] = nxt;
        c.twin[nxt] = cur;
        c.edge[cur] = c.edge[nxt] = id;
        c.half[id] = cur;
        c.length[id] = soup_len[std::size_t(e)];
        cur = other_sheet(nxt);
      }
    }
  }
  return c;
}

double layout_flip_length(double l01, double l12, double l23, double l30, double l02) {
  // Lay the two triangles out in the plane: p3 at the origin, p0 on the x axis, p2 and p1 above
  // and below the diagonal 0–2; the flipped edge is |p1 − p3|.
  auto place = [](Eigen::Vector2d pa, Eigen::Vector2d pb, double lbc, double lca) {
    const double lab = (pb - pa).norm();
    const double h = 2.0 * heron(lab, lbc, lca) / lab;
    const double w = (lab * lab - lbc * lbc + lca * lca) / (2.0 * lab);
    const Eigen::Vector2d u = (pb - pa) / lab;
    return Eigen::Vector2d(pa + w * u + h * Eigen::Vector2d(-u.y(), u.x()));
  };
  const Eigen::Vector2d p3(0, 0), p0(l30, 0);
  const Eigen::Vector2d p2 = place(p3, p0, l02, l23);
  const Eigen::Vector2d p1 = place(p2, p0, l01, l12);
  return (p1 - p3).norm();
}

std::size_t flip_to_delaunay(Cover& c, const TuftedOptions& opt) {
  const std::size_t ne = c.half.size();
  auto len = [&](std::uint32_t h) { return c.length[c.edge[h]]; };
  auto hcot = [&](std::uint32_t h) {
    const std::uint32_t h1 = next_of(h), h2 = next_of(h1);
    return half_cot(len(h), len(h1), len(h2));
  };
  std::deque<std::uint32_t> queue(ne);
  std::iota(queue.begin(), queue.end(), 0u);
  std::vector<char> queued(ne, 1);
  std::size_t flips = 0;
  while (!queue.empty()) {
    const std::uint32_t e = queue.front();
    queue.pop_front();
    queued[e] = 0;
    const std::uint32_t ha1 = c.half[e], hb1 = c.twin[ha1];
    const std::uint32_t ha2 = next_of(ha1), ha3 = next_of(ha2), hb2 = next_of(hb1), hb3 = next_of(hb2);
    if (ha2 == hb1 || hb2 == ha1 || ha1 / 3 == hb1 / 3) continue;  // degree-1 vertex or a face glued to itself
    if (hcot(ha1) + hcot(hb1) >= -opt.delaunay_eps) continue;
    const double l = layout_flip_length(len(ha2), len(ha3), len(hb2), len(hb3), len(ha1));
    if (!std::isfinite(l)) continue;
    const std::uint32_t vc = c.tail[ha3], vd = c.tail[hb3];
    // Rewire: face A becomes (vc, vd, vb) = [ha1, hb3, ha2], face B (vd, vc, va) = [hb1, ha3, hb2].
    // Four halfedges change slots; twins among them (faces sharing two edges) move along.
    const std::uint32_t A = ha1 - ha1 % 3, B = hb1 - hb1 % 3;
    const std::uint32_t a1 = A + (ha1 - A + 1) % 3, a2 = A + (ha1 - A + 2) % 3;
    const std::uint32_t b1 = B + (hb1 - B + 1) % 3, b2 = B + (hb1 - B + 2) % 3;
    const std::uint32_t from[4] = {hb3, ha2, ha3, hb2}, to[4] = {a1, a2, b1, b2};
    auto moved = [&](std::uint32_t h) {
      for (int k = 0; k < 4; ++k)
        if (h == from[k]) return to[k];
      return h;
    };
    std::uint32_t tail[4], twin[4], edge[4];
    for (int k = 0; k < 4; ++k) {
      tail[k] = c.tail[from[k]];
      twin[k] = moved(c.twin[from[k]]);
      edge[k] = c.edge[from[k]];
    }
    std::uint32_t rep[4];
    for (int k = 0; k < 4; ++k) rep[k] = moved(c.half[edge[k]]);
    c.tail[ha1] = vc;
    c.tail[hb1] = vd;
    for (int k = 0; k < 4; ++k) {
      c.tail[to[k]] = tail[k];
      c.twin[to[k]] = twin[k];
      c.edge[to[k]] = edge[k];
      c.twin[twin[k]] = to[k];
    }
    for (int k = 0; k < 4; ++k) c.half[edge[k]] = rep[k];
    c.length[e] = l;
    ++flips;
    for (std::uint32_t h : {a1, a2, b1, b2}) {
      const std::uint32_t ne2 = c.edge[h];
      if (!queued[ne2]) {
        queued[ne2] = 1;
        queue.push_back(ne2);
      }
    }
  }
  return flips;
}

int count_components(std::size_t n, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges,
                     const std::vector<std::uint8_t>& unreferenced) {
  DisjointSets sets(n);
  for (const auto& [u, v] : edges) sets.unite(u, v);
  int k = 0;
  for (std::size_t i = 0; i < n; ++i) k += !unreferenced[i] && sets.find(i) == i;
  return k;
}

}  // namespace

// Long because it is Sharp & Crane's pipeline on one set of halfedge buffers: glue the soup,
// mollify the lengths, flip to intrinsic Delaunay, assemble C and M, each stage timed; the
// buffers are what every stage reads and writes.
Operator tufted_laplacian(const Points& p, const std::vector<Triangle>& soup, const TuftedOptions& opt) {
  const std::size_t n = std::size_t(p.rows());
  if (soup.size() > (std::size_t(UINT32_MAX) - 6) / 6)
    fail(Exit::data, "", "too many triangles (" + std::to_string(soup.size()) + ") for 32-bit halfedge indices");
  Operator op;
  auto t0 = Clock::now();
  const SoupEdges se = group_edges(soup, n);
  const std::size_t ne = se.offset.size() - 1;
  std::vector<double> soup_len(ne);
  double sum = 0;
  for (std::size_t e = 0; e < ne; ++e) {
    const std::uint32_t s = se.sides[se.offset[e]];
    const Triangle& t = soup[s / 3];
    soup_len[e] = (p.row(t[s % 3]) - p.row(t[(s % 3 + 1) % 3])).norm();
    sum += soup_len[e];
  }
  op.stats.faces = soup.size();
  op.stats.soup_edges = ne;
  op.stats.mean_edge_length = ne ? sum / double(ne) : 0.0;
  // Intrinsic mollification: lengthen every edge by the least ε that makes every triangle
  // satisfy the triangle inequality with margin δ.
  if (opt.mollify_factor > 0 && ne > 0) {
    const double delta = opt.mollify_factor * op.stats.mean_edge_length;
    std::vector<double> side_len(soup.size() * 3);
    for (std::size_t e = 0; e < ne; ++e)
      for (std::uint32_t k = se.offset[e]; k < se.offset[e + 1]; ++k) side_len[se.sides[k]] = soup_len[e];
    double eps = 0;
    for (std::size_t f = 0; f < soup.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const double la = side_len[3 * f + k], lb = side_len[3 * f + (k + 1) % 3], lc = side_len[3 * f + (k + 2) % 3];
        eps = std::fmax(eps, lc - la - lb + delta);
      }
    for (double& l : soup_len) l += eps;
    op.stats.mollify_epsilon = eps;
  }
  Cover c = build_cover(p, soup, se, soup_len);
  op.stats.cover_edges = c.half.size();
  op.stats.seconds_cover = since(t0);

  t0 = Clock::now();
  if (opt.flip) op.stats.flips = flip_to_delaunay(c, opt);
  op.stats.seconds_flips = since(t0);

  t0 = Clock::now();
  const std::size_t nce = c.half.size(), nh = c.tail.size();
  // Half-cotangent of each halfedge and area of each face, in parallel (no shared writes).
  std::vector<double> hw(nh), area(nh / 3);
#pragma omp parallel for schedule(static)
  for (std::int64_t f = 0; f < std::int64_t(nh / 3); ++f) {
    const std::size_t h = 3 * std::size_t(f);
    const double l0 = c.length[c.edge[h]], l1 = c.length[c.edge[h + 1]], l2 = c.length[c.edge[h + 2]];
    area[std::size_t(f)] = heron(l0, l1, l2);
    hw[h] = half_cot(l0, l1, l2);
    hw[h + 1] = half_cot(l1, l2, l0);
    hw[h + 2] = half_cot(l2, l0, l1);
  }
  op.M = Eigen::VectorXd::Zero(Eigen::Index(n));
  for (std::size_t h = 0; h < nh; ++h) op.M[c.tail[h]] += area[h / 3] / 3.0;
  if (opt.keep_faces) {
    op.faces.scale = opt.scale;
    op.faces.vertices.resize(nh / 3);
    op.faces.lengths.resize(nh / 3);
    for (std::size_t f = 0; f < nh / 3; ++f)
      for (std::size_t k = 0; k < 3; ++k) {
        op.faces.vertices[f][k] = c.tail[3 * f + k];
        op.faces.lengths[f][k] = c.length[c.edge[3 * f + k]];
      }
  }
  std::vector<double> weight(nce);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ends(nce);
#pragma omp parallel for schedule(static)
  for (std::int64_t e = 0; e < std::int64_t(nce); ++e) {
    const std::uint32_t h = c.half[std::size_t(e)];
    weight[std::size_t(e)] = hw[h] + hw[c.twin[h]];
    ends[std::size_t(e)] = {c.tail[h], c.tail[c.twin[h]]};
  }
  // Rows gathered by counting sort: each cover edge (u, v, w) lands in rows u and v, in edge
  // order. A self-edge adds nothing to (e_i − e_j).
  std::vector<std::uint32_t> row_start(n + 1, 0);
  for (const auto& [u, v] : ends)
    if (u != v) {
      ++row_start[u + 1];
      ++row_start[v + 1];
    }
  for (std::size_t i = 0; i < n; ++i) row_start[i + 1] += row_start[i];
  std::vector<std::pair<std::uint32_t, double>> entries(row_start[n]);
  {
    std::vector<std::uint32_t> fill(row_start.begin(), row_start.end() - 1);
    for (std::size_t e = 0; e < nce; ++e) {
      const auto [u, v] = ends[e];
      if (u == v) continue;
      entries[fill[u]++] = {v, weight[e]};
      entries[fill[v]++] = {u, weight[e]};
    }
  }
  op.unreferenced.assign(n, 0);
  double min_mass = INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    op.unreferenced[i] = op.M[Eigen::Index(i)] == 0.0;
    if (!op.unreferenced[i]) min_mass = std::min(min_mass, opt.scale * op.M[Eigen::Index(i)]);
  }
  // Each row merged in place: stable by column, so C_ij and C_ji sum the same weights in the
  // same (edge) order and C is symmetric to the last bit. Columns of a symmetric matrix are
  // its rows: this is CSC directly, diagonal included.
  std::vector<int> outer(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 2048)
  for (std::int64_t ii = 0; ii < std::int64_t(n); ++ii) {
    const std::size_t i = std::size_t(ii);
    auto b = entries.begin() + row_start[i], en = entries.begin() + row_start[i + 1];
    std::stable_sort(b, en, [](const auto& x, const auto& y) { return x.first < y.first; });
    auto w = b;
    for (auto it = b; it != en;) {
      const std::uint32_t j = it->first;
      double wj = 0;
      for (; it != en && it->first == j; ++it) wj += it->second;
      *w++ = {j, wj};
    }
    outer[i + 1] = int(w - b) + 1;  // merged off-diagonals and the diagonal
  }
  for (std::size_t i = 0; i < n; ++i) outer[i + 1] += outer[i];
  std::vector<int> inner(static_cast<std::size_t>(outer[n]));
  std::vector<double> value(static_cast<std::size_t>(outer[n]));
#pragma omp parallel for schedule(dynamic, 2048)
  for (std::int64_t ii = 0; ii < std::int64_t(n); ++ii) {
    const std::size_t i = std::size_t(ii);
    const std::size_t count = std::size_t(outer[i + 1] - outer[i]) - 1;
    auto b = entries.begin() + row_start[i];
    double diag = 0;
    for (std::size_t k = 0; k < count; ++k) diag += b[std::ptrdiff_t(k)].second;
    std::size_t out = std::size_t(outer[i]);
    bool diag_done = false;
    for (std::size_t k = 0; k < count; ++k) {
      const auto [j, wij] = b[std::ptrdiff_t(k)];
      if (!diag_done && j > i) {
        inner[out] = int(i);
        value[out++] = op.unreferenced[i] ? 1.0 : diag * opt.scale;
        diag_done = true;
      }
      inner[out] = int(j);
      value[out++] = -wij * opt.scale;
    }
    if (!diag_done) {
      inner[out] = int(i);
      value[out] = op.unreferenced[i] ? 1.0 : diag * opt.scale;
    }
  }
  op.C = Eigen::Map<const Eigen::SparseMatrix<double>>(Eigen::Index(n), Eigen::Index(n), Eigen::Index(inner.size()),
                                                       outer.data(), inner.data(), value.data());
  for (std::size_t i = 0; i < n; ++i) {
    if (op.unreferenced[i]) {
      op.M[Eigen::Index(i)] = 1e-3 * (std::isfinite(min_mass) ? min_mass : 1.0);
      ++op.unreferenced_count;
    } else {
      op.M[Eigen::Index(i)] *= opt.scale;
    }
  }
  // Components from the merged pattern: one union per distinct pair, not per cover edge.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> links;
  links.reserve(inner.size() / 2);
  for (std::size_t j = 0; j < n; ++j)
    for (int k = outer[j]; k < outer[j + 1]; ++k)
      if (std::size_t(inner[std::size_t(k)]) < j) links.emplace_back(std::uint32_t(inner[std::size_t(k)]), std::uint32_t(j));
  op.components = count_components(n, links, op.unreferenced);
  op.stats.seconds_assembly = since(t0);
  return op;
}

}  // namespace tec::laplace
