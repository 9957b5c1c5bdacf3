#include "tec/target/target.hpp"

#include <stb/stb_image.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/laplace/fans.hpp"

namespace tec::target {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (char ch : s) {
    if (ch == sep) out.emplace_back();
    else out.back() += ch;
  }
  return out;
}

Eigen::Vector3d rgb_of(const Colors& c, Eigen::Index i) { return c.row(i).cast<double>().transpose(); }

double parse_number(const std::string& s, const std::string& spec) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  fail(Exit::usage, "", "--hsv '" + spec + "': '" + s + "' is not a number");
}

// Common to both cameras: per point, image-plane coordinates (u, v) in the units the depth
// buffer uses, depth, pixel, whether it can face the camera, and the slope of the surface
// there seen from the camera (tan of the angle between normal and view ray).
struct Seen {
  double u, v, depth;
  double col, row;
  bool facing;
  double slope;
};

// Splatted depth buffer over the image plane: each point writes its depth into the cells
// within `splat` of it (so no gaps between points), a point is visible when nothing is
// nearer by more than its tolerance: a base of three spacings plus what its own slope adds
// over the splat radius.
Projection sample(const Image& img, const std::vector<Seen>& seen, double splat, double h_depth) {
  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
  for (const Seen& s : seen)
    if (s.facing) u0 = std::min(u0, s.u), v0 = std::min(v0, s.v), u1 = std::max(u1, s.u), v1 = std::max(v1, s.v);
  Projection out;
  out.values = Eigen::VectorXd::Zero(Eigen::Index(seen.size()));
  if (!(u0 <= u1)) return out;
  double cell = splat / 3;
  while ((u1 - u0) / cell * (v1 - v0) / cell > 6.4e7) cell *= 2;  // bounded memory
  const auto nu = std::int64_t((u1 - u0 + 2 * splat) / cell) + 2, nv = std::int64_t((v1 - v0 + 2 * splat) / cell) + 2;
  std::vector<double> near(std::size_t(nu * nv), INFINITY);
  const auto iu = [&](double u) { return std::int64_t(std::floor((u - u0 + splat) / cell)); };
  const auto iv = [&](double v) { return std::int64_t(std::floor((v - v0 + splat) / cell)); };
  const int reach = int(std::ceil(splat / cell));
  for (const Seen& s : seen) {
    if (!s.facing) continue;
    const std::int64_t a = iu(s.u), b = iv(s.v);
    for (int da = -reach; da <= reach; ++da)
      for (int db = -reach; db <= reach; ++db) {
        if (double(da * da + db * db) * cell * cell > splat * splat + 1e-30) continue;
        const std::int64_t x = a + da, y = b + db;
        if (x < 0 || y < 0 || x >= nu || y >= nv) continue;
        double& z = near[std::size_t(x * nv + y)];
        z = std::min(z, s.depth);
      }
  }
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const Seen& s = seen[i];
    if (!s.facing) continue;
    const double tolerance = h_depth * (3 + 4 * std::min(s.slope, 20.0));
    if (s.depth > near[std::size_t(iu(s.u) * nv + iv(s.v))] + tolerance) continue;
    ++out.visible;
    const double col = std::floor(s.col), row = std::floor(s.row);
    if (col < 0 || row < 0 || col >= img.width || row >= img.height) continue;
    ++out.in_image;
    out.values[Eigen::Index(i)] = img.at(int(col), int(row));
  }
  return out;
}

// Normals for the slope: the cloud's, else PCA normals of ten neighbours (sign unknown,
// which the slope does not need).
Points slope_normals(const Cloud& c) {
  if (c.has_normals()) return c.normals;
  if (c.size() < 4) return Points::Zero(c.size(), 3);
  const int k = int(std::min<Eigen::Index>(10, c.size() - 1));
  return laplace::neighbor_normals(c.points, laplace::nearest_neighbors(c.points, k), k, laplace::Compat::none);
}

double slope_of(const Eigen::Vector3d& n, const Eigen::Vector3d& ray) {
  const double cos = std::abs(n.dot(ray)) / std::max(1e-300, n.norm() * ray.norm());
  return cos <= 0.05 ? 20.0 : std::sqrt(1 - cos * cos) / cos;
}

}  // namespace

Eigen::VectorXd red_full(const Colors& c) {
  Eigen::VectorXd p(c.rows());
  for (Eigen::Index i = 0; i < c.rows(); ++i) p[i] = c(i, 0) == 255 ? 1.0 : 0.0;
  return p;
}

Eigen::Vector3d rgb_to_hsv(const Eigen::Vector3d& rgb) {
  const Eigen::Vector3d x = rgb / 255.0;
  const double hi = x.maxCoeff(), lo = x.minCoeff(), d = hi - lo;
  double h = 0;
  if (d > 0) {
    if (hi == x[0]) h = 60 * std::fmod((x[1] - x[2]) / d + 6, 6.0);
    else if (hi == x[1]) h = 60 * ((x[2] - x[0]) / d + 2);
    else h = 60 * ((x[0] - x[1]) / d + 4);
  }
  return {h, hi > 0 ? d / hi : 0.0, hi};
}

HsvRange parse_hsv(const std::string& spec) {
  const std::vector<std::string> parts = split(spec, ',');
  if (parts.size() != 3) fail(Exit::usage, "", "--hsv '" + spec + "': want H0:H1,S0:S1,V0:V1 (e.g. 340:20,0.5:1,0.3:1)");
  double v[6];
  for (int i = 0; i < 3; ++i) {
    const std::vector<std::string> range = split(parts[std::size_t(i)], ':');
    if (range.size() != 2) fail(Exit::usage, "", "--hsv '" + spec + "': each range is LO:HI");
    v[2 * i] = parse_number(range[0], spec);
    v[2 * i + 1] = parse_number(range[1], spec);
  }
  HsvRange r{v[0], v[1], v[2], v[3], v[4], v[5]};
  if (r.h0 < 0 || r.h0 > 360 || r.h1 < 0 || r.h1 > 360) fail(Exit::usage, "", "--hsv '" + spec + "': hue is in degrees, 0 to 360");
  if (r.s0 > r.s1 || r.v0 > r.v1) fail(Exit::usage, "", "--hsv '" + spec + "': saturation and value ranges are LO:HI");
  return r;
}

Eigen::VectorXd hsv_select(const Colors& c, const HsvRange& r) {
  Eigen::VectorXd p(c.rows());
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    const Eigen::Vector3d hsv = rgb_to_hsv(rgb_of(c, i));
    const bool hue = r.h0 <= r.h1 ? hsv[0] >= r.h0 && hsv[0] <= r.h1 : hsv[0] >= r.h0 || hsv[0] <= r.h1;
    p[i] = hue && hsv[1] >= r.s0 && hsv[1] <= r.s1 && hsv[2] >= r.v0 && hsv[2] <= r.v1 ? 1.0 : 0.0;
  }
  return p;
}

Eigen::VectorXd color_within(const Colors& c, const Eigen::Vector3d& rgb, double tolerance) {
  Eigen::VectorXd p(c.rows());
  for (Eigen::Index i = 0; i < c.rows(); ++i) p[i] = (rgb_of(c, i) - rgb).norm() <= tolerance ? 1.0 : 0.0;
  return p;
}

Eigen::VectorXd color_soft(const Colors& c, const Eigen::Vector3d& rgb, double sigma) {
  Eigen::VectorXd p(c.rows());
  for (Eigen::Index i = 0; i < c.rows(); ++i) p[i] = std::exp(-(rgb_of(c, i) - rgb).squaredNorm() / (2 * sigma * sigma));
  return p;
}

Image read_image(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  // 16-bit PNG/PGM keep their precision.
  stbi_us* data = stbi_load_16(path.c_str(), &w, &h, &channels, 0);
  if (!data) {
    const char* why = stbi_failure_reason();
    fail(Exit::data, path, std::string("cannot read the image: ") + (why ? why : "unknown format"));
  }
  Image img;
  img.width = w;
  img.height = h;
  img.value.resize(std::size_t(w) * std::size_t(h));
  for (std::size_t i = 0; i < img.value.size(); ++i) {
    const stbi_us* px = data + i * std::size_t(channels);
    double lum = channels >= 3 ? 0.2126 * px[0] + 0.7152 * px[1] + 0.0722 * px[2] : px[0];
    if (channels == 2 || channels == 4) lum *= px[channels - 1] / 65535.0;
    img.value[i] = float(lum / 65535.0);
  }
  stbi_image_free(data);
  return img;
}

Projection project(const Cloud& c, const Image& img, const Orthographic& o, double spacing) {
  if (!(o.width > 0)) fail(Exit::usage, "", "orthographic projection: the image width must be positive");
  const Eigen::Vector3d d = o.direction.normalized();
  Eigen::Vector3d up = o.up - o.up.dot(d) * d;
  if (up.norm() < 1e-9) fail(Exit::usage, "", "orthographic projection: the up vector is parallel to the direction");
  up.normalize();
  const Eigen::Vector3d right = d.cross(up);
  const double pixel = o.width / img.width;
  const Points n = slope_normals(c);
  std::vector<Seen> seen(std::size_t(c.size()));
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    const Eigen::Vector3d q = c.points.row(i).transpose() - o.center;
    const double u = q.dot(right), v = q.dot(up);
    const bool facing = !c.has_normals() || c.normals.row(i).dot(-d) > 0;
    seen[std::size_t(i)] = {u, v, q.dot(d), u / pixel + img.width / 2.0, img.height / 2.0 - v / pixel, facing,
                            slope_of(n.row(i).transpose(), d)};
  }
  return sample(img, seen, 4 * spacing, spacing);
}

Projection project(const Cloud& c, const Image& img, const Pinhole& p, double spacing) {
  if (!(p.fx > 0 && p.fy > 0)) fail(Exit::usage, "", "pinhole projection: the focal lengths must be positive");
  const Eigen::Isometry3d world_to_camera = p.camera_to_world.inverse();
  const Eigen::Vector3d eye = p.camera_to_world.translation();
  const Points n = slope_normals(c);
  std::vector<Seen> seen(std::size_t(c.size()));
  std::vector<double> depths;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    const Eigen::Vector3d x = world_to_camera * Eigen::Vector3d(c.points.row(i).transpose());
    const bool in_front = x.z() > 0;
    if (in_front) depths.push_back(x.z());
    const Eigen::Vector3d ray = eye - c.points.row(i).transpose();
    const bool facing = in_front && (!c.has_normals() || c.normals.row(i).dot(ray) > 0);
    const double u = in_front ? x.x() / x.z() : 0, v = in_front ? x.y() / x.z() : 0;
    // Pixel centres at integer coordinates (OpenCV): pixel (col, row) spans col ± ½.
    seen[std::size_t(i)] = {u, v, x.z(), p.fx * u + p.cx + 0.5, p.fy * v + p.cy + 0.5, facing,
                            slope_of(n.row(i).transpose(), ray)};
  }
  if (depths.empty())
    fail(Exit::data, "", "the camera sees none of the " + std::to_string(c.size()) + " points: all are behind it (check --pose)");
  // Splat radius of four spacings at the median depth, in normalized image coordinates.
  std::nth_element(depths.begin(), depths.begin() + std::ptrdiff_t(depths.size() / 2), depths.end());
  const double z = depths[depths.size() / 2];
  return sample(img, seen, 4 * spacing / z, spacing);
}

Eigen::VectorXd graph_distance(const Points& p, const Eigen::Vector3d& from, int k) {
  const Eigen::Index n = p.rows();
  Eigen::VectorXd dist = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  if (n == 0) return dist;
  const KdTree tree(p);
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  // The kNN graph made symmetric: j is a neighbour of i if either lists the other.
  const std::size_t kk = std::min<std::size_t>(std::size_t(k) + 1, std::size_t(n));
  std::vector<std::vector<std::uint32_t>> adj(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    tree.knn(p.row(i).transpose(), kk, idx, d2);
    for (std::uint32_t j : idx)
      if (j != std::uint32_t(i)) {
        adj[std::size_t(i)].push_back(j);
        adj[j].push_back(std::uint32_t(i));
      }
  }
  std::vector<std::uint32_t> start;
  tree.knn(from, 1, start, d2);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[start[0]] = 0;
  queue.emplace(0.0, start[0]);
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > dist[i]) continue;
    for (std::uint32_t j : adj[i]) {
      const double nd = d + (p.row(i) - p.row(j)).norm();
      if (nd < dist[j]) {
        dist[j] = nd;
        queue.emplace(nd, j);
      }
    }
  }
  return dist;
}

Eigen::VectorXd disk_of(const Eigen::VectorXd& d, double radius) { return (d.array() <= radius).cast<double>(); }

Eigen::VectorXd gaussian_of(const Eigen::VectorXd& d, double sigma) { return (-d.array().square() / (2 * sigma * sigma)).exp(); }

Eigen::VectorXd disk(const Points& p, const Eigen::Vector3d& center, double radius) {
  if (!(radius > 0)) fail(Exit::usage, "", "--disk: the radius must be positive");
  return disk_of(graph_distance(p, center), radius);
}

Eigen::VectorXd gaussian(const Points& p, const Eigen::Vector3d& center, double sigma) {
  if (!(sigma > 0)) fail(Exit::usage, "", "--gaussian: sigma must be positive");
  return gaussian_of(graph_distance(p, center), sigma);
}

Eigen::VectorXd combine(const std::vector<Eigen::VectorXd>& terms, const std::vector<double>& weights, Combine how) {
  if (terms.empty()) fail(Exit::usage, "", "no target source given (e.g. --red-full, --field NAME, --disk X,Y,Z,R)");
  if (!weights.empty() && weights.size() != terms.size())
    fail(Exit::usage, "", "--weights lists " + std::to_string(weights.size()) + " weights for " +
                              std::to_string(terms.size()) + " sources");
  Eigen::VectorXd p = Eigen::VectorXd::Zero(terms[0].size());
  for (std::size_t t = 0; t < terms.size(); ++t) {
    if (terms[t].size() != p.size()) fail(Exit::internal, "", "target sources of different lengths");
    const Eigen::VectorXd term = terms[t] * (weights.empty() ? 1.0 : weights[t]);
    p = how == Combine::sum || t == 0 ? Eigen::VectorXd(p + term) : Eigen::VectorXd(p.cwiseMax(term));
  }
  return p;
}

Eigen::VectorXd threshold(Eigen::VectorXd p, double t) {
  for (Eigen::Index i = 0; i < p.size(); ++i)
    if (p[i] < t) p[i] = 0;
  return p;
}

Eigen::VectorXd smooth(const Eigen::VectorXd& p, const Eigen::VectorXd& M, const Eigen::VectorXd& values,
                       const Eigen::MatrixXd& vectors, double tau) {
  const Eigen::VectorXd coef = (vectors.transpose() * M.cwiseProduct(p)).cwiseProduct((-tau * values.array()).exp().matrix());
  return (vectors * coef).cwiseMax(0.0);
}

Eigen::VectorXd normalize(const Eigen::VectorXd& p, const std::string& why) {
  if ((p.array() < 0).any() || !p.allFinite()) fail(Exit::data, "", "the target has negative or non-finite values (" + why + ")");
  const double total = p.sum();
  if (!(total > 0)) fail(Exit::data, "", "the target is zero everywhere, nothing to cover (" + why + ")");
  return p / total;
}

Transfer transfer(const Points& reference, const Eigen::VectorXd& previous, const Points& measured,
                  const Eigen::VectorXd& measured_values, double radius) {
  if (previous.size() != reference.rows())
    fail(Exit::data, "", "the previous target has " + std::to_string(previous.size()) + " values for " +
                             std::to_string(reference.rows()) + " reference points");
  if (measured_values.size() != measured.rows()) fail(Exit::internal, "", "measured values and points differ in number");
  if (!(radius > 0)) fail(Exit::usage, "", "--radius must be positive");
  Transfer t;
  t.values = previous;
  if (measured.rows() == 0) return t;
  const KdTree tree(measured);
  std::vector<std::pair<std::uint32_t, double>> near;
  for (Eigen::Index i = 0; i < reference.rows(); ++i) {
    tree.radius(reference.row(i).transpose(), radius, near);
    if (near.empty()) continue;
    double s = 0;
    for (const auto& [j, d2] : near) s += measured_values[j];
    t.values[i] = s / double(near.size());
    ++t.seen;
  }
  return t;
}

}  // namespace tec::target
