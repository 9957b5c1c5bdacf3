#include "tec/synth/solids.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace tec::synth {
namespace {


Patch rect(const Eigen::Vector3d& o, const Eigen::Vector3d& U, const Eigen::Vector3d& V, const Eigen::Vector3d& n) {
  Patch p;
  p.kind = Patch::rect, p.o = o, p.U = U, p.V = V, p.n = n;
  return p;
}

// Nodes from a to b (both exact) over m intervals whose lengths grow by `grading` in all.
std::vector<double> graded(double a, double b, std::size_t m, double grading) {
  m = std::max<std::size_t>(m, 1);
  std::vector<double> w(m);
  double total = 0;
  for (std::size_t k = 0; k < m; ++k) total += w[k] = m > 1 ? std::pow(grading, double(k) / double(m - 1)) : 1.0;
  std::vector<double> nodes{a};
  double at = 0;
  for (std::size_t k = 0; k + 1 < m; ++k) nodes.push_back(a + (b - a) * ((at += w[k]) / total));
  nodes.push_back(b);
  return nodes;
}
// Graded nodes on consecutive segments through `breaks` (each segment graded alike), with
// about one interval per `spacing`.
std::vector<double> axis_nodes(const std::vector<double>& breaks, double spacing, double grading) {
  std::vector<double> nodes{breaks.front()};
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double L = breaks[k + 1] - breaks[k];
    const auto seg = graded(breaks[k], breaks[k + 1], std::size_t(std::max(1.0, std::round(L / spacing))), grading);
    nodes.insert(nodes.end(), seg.begin() + 1, seg.end());
  }
  return nodes;
}

// Builds a mesh with vertices merged by their exact coordinates, and each vertex's normal the
// normalized sum of the distinct patches' normals it lies on.
class MeshBuilder {
 public:
  int vertex(const Eigen::Vector3d& p, int patch, const Eigen::Vector3d& patch_normal) {
    const std::array<double, 3> key{p.x() == 0 ? 0.0 : p.x(), p.y() == 0 ? 0.0 : p.y(), p.z() == 0 ? 0.0 : p.z()};  // −0 is 0
    auto [it, fresh] = index_.emplace(key, int(points_.size()));
    if (fresh) points_.push_back(p), normals_.emplace_back(Eigen::Vector3d::Zero()), patches_.emplace_back();
    auto& seen = patches_[std::size_t(it->second)];
    if (std::find(seen.begin(), seen.end(), patch) == seen.end()) seen.push_back(patch), normals_[std::size_t(it->second)] += patch_normal;
    return it->second;
  }
  // A triangle wound counterclockwise seen from `outward`.
  void triangle(int a, int b, int c, const Eigen::Vector3d& outward) {
    const Eigen::Vector3d e = (points_[std::size_t(b)] - points_[std::size_t(a)]).cross(points_[std::size_t(c)] - points_[std::size_t(a)]);
    if (e.dot(outward) < 0) std::swap(b, c);
    faces_.push_back({a, b, c});
  }
  void finish(Points& P, Points& N, Faces& F) const {
    P.resize(Eigen::Index(points_.size()), 3);
    N.resize(P.rows(), 3);
    for (std::size_t i = 0; i < points_.size(); ++i) P.row(Eigen::Index(i)) = points_[i].transpose(), N.row(Eigen::Index(i)) = normals_[i].normalized().transpose();
    F.resize(Eigen::Index(faces_.size()), 3);
    for (std::size_t f = 0; f < faces_.size(); ++f) F.row(Eigen::Index(f)) << faces_[f][0], faces_[f][1], faces_[f][2];
  }

 private:
  std::map<std::array<double, 3>, int> index_;
  std::vector<Eigen::Vector3d> points_, normals_;
  std::vector<std::vector<int>> patches_;
  std::vector<std::array<int, 3>> faces_;
};

// An axis-aligned rectangle meshed on the nodes of its two axes within their ranges.
struct AxisRect {
  int k;        // the constant axis
  double at;    // its value
  double lo[3], hi[3];  // the ranges of the other two (index by axis)
  int sign;     // outward along axis k
};

void mesh_rect(MeshBuilder& m, int patch, const AxisRect& r, const std::array<std::vector<double>, 3>& nodes) {
  const int i = (r.k + 1) % 3, j = (r.k + 2) % 3;
  std::vector<double> ni, nj;
  for (double v : nodes[std::size_t(i)])
    if (v >= r.lo[i] && v <= r.hi[i]) ni.push_back(v);
  for (double v : nodes[std::size_t(j)])
    if (v >= r.lo[j] && v <= r.hi[j]) nj.push_back(v);
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[r.k] = r.sign;
  std::vector<int> id(ni.size() * nj.size());
  for (std::size_t a = 0; a < ni.size(); ++a)
    for (std::size_t b = 0; b < nj.size(); ++b) {
      Eigen::Vector3d p;
      p[r.k] = r.at, p[i] = ni[a], p[j] = nj[b];
      id[a * nj.size() + b] = m.vertex(p, patch, n);
    }
  for (std::size_t a = 0; a + 1 < ni.size(); ++a)
    for (std::size_t b = 0; b + 1 < nj.size(); ++b) {
      const int v00 = id[a * nj.size() + b], v10 = id[(a + 1) * nj.size() + b], v01 = id[a * nj.size() + b + 1], v11 = id[(a + 1) * nj.size() + b + 1];
      m.triangle(v00, v10, v11, n);
      m.triangle(v00, v11, v01, n);
    }
}

// The box's and stepped block's faces as axis-aligned rectangles.
std::vector<AxisRect> axis_rects(SolidKind kind, double s, double h) {
  const double a = -s / 2, b = s / 2;
  if (kind == SolidKind::box)
    return {{2, 0, {a, a, 0}, {b, b, 0}, -1}, {2, h, {a, a, 0}, {b, b, 0}, 1}, {0, a, {0, a, 0}, {0, b, h}, -1},
            {0, b, {0, a, 0}, {0, b, h}, 1},  {1, a, {a, 0, 0}, {b, 0, h}, -1}, {1, b, {a, 0, 0}, {b, 0, h}, 1}};
  const double m = h / 2;
  return {{2, 0, {a, a, 0}, {b, b, 0}, -1}, {2, h, {a, a, 0}, {0, b, 0}, 1},  {2, m, {0, a, 0}, {b, b, 0}, 1},
          {0, 0, {0, a, m}, {0, b, h}, 1},  {0, a, {0, a, 0}, {0, b, h}, -1}, {0, b, {0, a, 0}, {0, b, m}, 1},
          {1, a, {a, 0, 0}, {0, 0, h}, -1}, {1, a, {0, 0, 0}, {b, 0, m}, -1}, {1, b, {a, 0, 0}, {0, 0, h}, 1},
          {1, b, {0, 0, 0}, {b, 0, m}, 1}};
}

}  // namespace

double Patch::area() const {
  switch (kind) {
    case rect: return U.cross(V).norm();
    case cap: return M_PI * radius * radius;
    case side: return 2 * M_PI * radius * height;
    case tube: return 0.5 * M_PI * radius * V.norm();
    case ball: return 0.5 * M_PI * radius * radius;
  }
  return 0;
}

void Patch::at(double a, double b, Eigen::Vector3d& p, Eigen::Vector3d& normal) const {
  switch (kind) {
    case rect: p = o + a * U + b * V, normal = n; return;
    case cap: {  // √a: uniform in area
      const double r = radius * std::sqrt(a), phi = 2 * M_PI * b;
      p = o + Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), 0), normal = n;
      return;
    }
    case side: {
      const double phi = 2 * M_PI * a;
      normal = Eigen::Vector3d(std::cos(phi), std::sin(phi), 0);
      p = Eigen::Vector3d(radius * normal.x(), radius * normal.y(), o.z() + b * height);
      return;
    }
    case tube: {
      const double phi = 0.5 * M_PI * a;
      normal = std::cos(phi) * U + std::sin(phi) * n;
      p = o + b * V + radius * normal;
      return;
    }
    case ball: {  // the height along the third axis uniform: uniform in area (Archimedes)
      const double w = a, r = std::sqrt(std::max(0.0, 1 - w * w)), phi = 0.5 * M_PI * b;
      normal = Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), w).cwiseProduct(U);
      p = o + radius * normal;
      return;
    }
  }
}

namespace {

// The rounded box: six faces shrunk by the fillet radius r, twelve quarter tubes along the
// edges, eight ball octants at the corners; z from 0 to h.
std::vector<Patch> rounded_patches(double s, double h, double r) {
  std::vector<Patch> out;
  const Eigen::Vector3d half(s / 2, s / 2, h / 2), mid(0, 0, h / 2), inner = half - Eigen::Vector3d::Constant(r);
  for (int k = 0; k < 3; ++k)
    for (int sign : {-1, 1}) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      Eigen::Vector3d o = mid, U = Eigen::Vector3d::Zero(), V = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
      o[k] += sign * half[k], o[i] -= inner[i], o[j] -= inner[j];
      U[i] = 2 * inner[i], V[j] = 2 * inner[j], n[k] = sign;
      out.push_back(rect(o, U, V, n));
    }
  for (int k = 0; k < 3; ++k)  // the edges along axis k
    for (int si : {-1, 1})
      for (int sj : {-1, 1}) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        Patch t;
        t.kind = Patch::tube, t.radius = r;
        t.o = mid, t.o[i] += si * inner[i], t.o[j] += sj * inner[j], t.o[k] -= inner[k];
        t.V[k] = 2 * inner[k], t.U[i] = si, t.n = Eigen::Vector3d::Zero(), t.n[j] = sj;
        out.push_back(t);
      }
  for (int c = 0; c < 8; ++c) {
    Patch b;
    b.kind = Patch::ball, b.radius = r;
    b.U = Eigen::Vector3d(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
    b.o = mid + inner.cwiseProduct(b.U);
    out.push_back(b);
  }
  return out;
}

// The channel: floor z = 0 across x ∈ [−w/2, w/2], walls x = ±w/2 up to h, y ∈ [−s/2, s/2];
// normals into the channel.
std::vector<Patch> channel_patches(double s, double h, double w) {
  const Eigen::Vector3d Y(0, s, 0);
  return {rect(Eigen::Vector3d(-w / 2, -s / 2, 0), Eigen::Vector3d(w, 0, 0), Y, Eigen::Vector3d::UnitZ()),
          rect(Eigen::Vector3d(-w / 2, -s / 2, 0), Eigen::Vector3d(0, 0, h), Y, Eigen::Vector3d::UnitX()),
          rect(Eigen::Vector3d(w / 2, -s / 2, 0), Eigen::Vector3d(0, 0, h), Y, -Eigen::Vector3d::UnitX())};
}

}  // namespace

std::vector<Patch> solid_patches(SolidKind kind, double size, double height, double radius, double width) {
  if (kind == SolidKind::rounded) return rounded_patches(size, height, radius);
  if (kind == SolidKind::channel) return channel_patches(size, height, width);
  std::vector<Patch> out;
  if (kind == SolidKind::can) {
    Patch side;
    side.kind = Patch::side, side.radius = radius, side.height = height;
    Patch bottom, top;
    bottom.kind = top.kind = Patch::cap;
    bottom.radius = top.radius = radius;
    bottom.n = -Eigen::Vector3d::UnitZ(), top.o = Eigen::Vector3d(0, 0, height);
    return {bottom, top, side};
  }
  for (const AxisRect& r : axis_rects(kind, size, height)) {
    const int i = (r.k + 1) % 3, j = (r.k + 2) % 3;
    Eigen::Vector3d o, U = Eigen::Vector3d::Zero(), V = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
    o[r.k] = r.at, o[i] = r.lo[i], o[j] = r.lo[j];
    U[i] = r.hi[i] - r.lo[i], V[j] = r.hi[j] - r.lo[j], n[r.k] = r.sign;
    out.push_back(rect(o, U, V, n));
  }
  return out;
}

double solid_area(const std::vector<Patch>& patches) {
  double a = 0;
  for (const Patch& p : patches) a += p.area();
  return a;
}

std::size_t pick_patch(const std::vector<Patch>& patches, double r) {
  double at = r * solid_area(patches);
  for (std::size_t k = 0; k < patches.size(); ++k)
    if ((at -= patches[k].area()) < 0) return k;
  return patches.size() - 1;
}

void solid_lattice(const std::vector<Patch>& patches, std::size_t n, std::vector<Eigen::Vector3d>& points,
                   std::vector<Eigen::Vector3d>& normals) {
  const double spacing = std::sqrt(solid_area(patches) / double(std::max<std::size_t>(n, 1)));
  const auto count = [&](double length) { return std::size_t(std::max(1.0, std::round(length / spacing))); };
  Eigen::Vector3d p, nn;
  for (const Patch& f : patches) {
    if (f.kind == Patch::cap) {  // rings at one spacing, each with as many points as its length holds
      const std::size_t rings = count(f.radius);
      for (std::size_t k = 0; k < rings; ++k) {
        const double r = (double(k) + 0.5) / double(rings), m = double(count(2 * M_PI * r * f.radius));
        for (double q = 0; q < m; ++q) f.at(r * r, (q + 0.5 * double(k % 2)) / m, p, nn), points.push_back(p), normals.push_back(nn);
      }
      continue;
    }
    double lu = f.U.norm(), lv = f.V.norm();
    if (f.kind == Patch::side) lu = 2 * M_PI * f.radius, lv = f.height;
    if (f.kind == Patch::tube) lu = 0.5 * M_PI * f.radius;
    if (f.kind == Patch::ball) lu = lv = std::sqrt(f.area());  // (a, b) cells are equal in area
    const std::size_t mu = count(lu), mv = count(lv);
    for (std::size_t a = 0; a < mu; ++a)
      for (std::size_t b = 0; b < mv; ++b)
        f.at((double(a) + 0.5) / double(mu), (double(b) + 0.5) / double(mv), p, nn), points.push_back(p), normals.push_back(nn);
  }
}

void solid_mesh(SolidKind kind, double size, double height, double radius, std::size_t n, double grading, Points& points,
                Points& normals, Faces& faces) {
  const std::vector<Patch> patches = solid_patches(kind, size, height, radius);
  // Vertices of a lattice at spacing d number about area / d² (each cell one vertex).
  const double spacing = std::sqrt(solid_area(patches) / double(std::max<std::size_t>(n, 8)));
  MeshBuilder m;
  if (kind != SolidKind::can) {
    const double a = -size / 2, b = size / 2;
    const std::vector<double> xb = kind == SolidKind::step ? std::vector<double>{a, 0, b} : std::vector<double>{a, b};
    const std::vector<double> zb = kind == SolidKind::step ? std::vector<double>{0, height / 2, height} : std::vector<double>{0, height};
    const std::array<std::vector<double>, 3> nodes{axis_nodes(xb, spacing, grading), axis_nodes({a, b}, spacing, grading),
                                                   axis_nodes(zb, spacing, grading)};
    int patch = 0;
    for (const AxisRect& r : axis_rects(kind, size, height)) mesh_rect(m, patch++, r, nodes);
  } else {
    // The angle graded once round (its largest step next to its smallest), the height and the
    // caps' radius graded as the block's axes; the caps' rings share the side's rim vertices.
    const auto m_theta = std::size_t(std::max(8.0, std::round(2 * M_PI * radius / spacing)));
    std::vector<double> theta = graded(0, 2 * M_PI, m_theta, grading);
    theta.pop_back();  // 2π is 0
    // The caps' rings twice the spacing apart: each ring has the rim's count of vertices, so a
    // cap of rings at the spacing would hold twice its area's share.
    const std::vector<double> z = axis_nodes({0, height}, spacing, grading), r = axis_nodes({0, radius}, 2 * spacing, grading);
    const auto ring = [&](double rad, double zz, double t) {
      return Eigen::Vector3d(rad * std::cos(t), rad * std::sin(t), zz);
    };
    const std::size_t T = theta.size();
    std::vector<int> side(T * z.size());
    for (std::size_t q = 0; q < z.size(); ++q)
      for (std::size_t p = 0; p < T; ++p)
        side[q * T + p] = m.vertex(ring(radius, z[q], theta[p]), 2, Eigen::Vector3d(std::cos(theta[p]), std::sin(theta[p]), 0));
    for (std::size_t q = 0; q + 1 < z.size(); ++q)
      for (std::size_t p = 0; p < T; ++p) {
        const std::size_t p1 = (p + 1) % T;
        const Eigen::Vector3d out(std::cos(theta[p]), std::sin(theta[p]), 0);
        m.triangle(side[q * T + p], side[q * T + p1], side[(q + 1) * T + p1], out);
        m.triangle(side[q * T + p], side[(q + 1) * T + p1], side[(q + 1) * T + p], out);
      }
    for (int cap = 0; cap < 2; ++cap) {
      const double zz = cap == 0 ? 0 : height;
      const Eigen::Vector3d up(0, 0, cap == 0 ? -1 : 1);
      const int centre = m.vertex(Eigen::Vector3d(0, 0, zz), cap, up);
      std::vector<int> prev;
      for (std::size_t k = 1; k < r.size(); ++k) {
        std::vector<int> cur(T);
        for (std::size_t p = 0; p < T; ++p) cur[p] = m.vertex(ring(r[k], zz, theta[p]), cap, up);
        for (std::size_t p = 0; p < T; ++p) {
          const std::size_t p1 = (p + 1) % T;
          if (prev.empty()) {
            m.triangle(centre, cur[p], cur[p1], up);
          } else {
            m.triangle(prev[p], cur[p], cur[p1], up);
            m.triangle(prev[p], cur[p1], prev[p1], up);
          }
        }
        prev = std::move(cur);
      }
    }
  }
  m.finish(points, normals, faces);
}

}  // namespace tec::synth
