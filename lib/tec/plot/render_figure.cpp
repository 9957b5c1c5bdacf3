// The surface as shaded splats coloured by a value, the path over it hidden where it passes behind.
#include "tec/plot/figures.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <unordered_map>
#include <numeric>

#include "tec/geometry/axes.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/target/build.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/plot/canvas.hpp"
#include "tec/plot/frame.hpp"
#include "tec/plot/legend.hpp"
#include "tec/plot/series.hpp"
#include "tec/plot/text.hpp"
#include "tec/plot/ticks.hpp"

namespace tec::plot {

Eigen::Vector3d colormap(const std::string& name, double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  // Piecewise-linear through a few anchor colours of each map.
  std::vector<Eigen::Vector3d> anchors;
  if (name == "coolwarm") anchors = {{0.23, 0.30, 0.75}, {0.87, 0.87, 0.87}, {0.86, 0.0, 0.0}};
  else if (name == "viridis") anchors = {{0.27, 0.00, 0.33}, {0.23, 0.32, 0.55}, {0.13, 0.57, 0.55}, {0.37, 0.79, 0.38}, {0.99, 0.91, 0.14}};
  else if (name == "grey-red") anchors = {{0.75, 0.75, 0.75}, {1.0, 0.0, 0.0}};
  else fail(Exit::usage, "", "unknown colour map '" + name + "' (coolwarm, viridis, grey-red)");
  const double pos = t * double(anchors.size() - 1);
  const auto i = std::min<std::size_t>(std::size_t(pos), anchors.size() - 2);
  return anchors[i] + (pos - double(i)) * (anchors[i + 1] - anchors[i]);
}

void set_view(Render& r, const std::string& spec) {
  const std::string want = "want X,Y,Z (a direction) or AZIMUTH,ELEVATION in degrees (|EL| <= 90)";
  const std::size_t count = std::size_t(std::count(spec.begin(), spec.end(), ',')) + 1;
  if (count != 2 && count != 3) fail(Exit::usage, "", "--view '" + spec + "': " + want);
  const std::vector<double> v = target::parse_numbers(spec, count, "--view");
  if (count == 3) {
    if (Eigen::Vector3d(v[0], v[1], v[2]).norm() == 0) fail(Exit::usage, "", "--view '" + spec + "': the direction is zero");
    r.view = {v[0], v[1], v[2]};
    return;
  }
  if (std::abs(v[1]) > 90) fail(Exit::usage, "", "--view '" + spec + "': the elevation must be within [-90, 90] degrees");
  const double az = v[0] * M_PI / 180, el = v[1] * M_PI / 180;
  const Eigen::Vector3d viewer(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  r.view = -viewer;
  // Straight down or up: "up" on the page is the azimuth's direction.
  r.up = std::abs(v[1]) > 89.9 ? Eigen::Vector3d(std::cos(az), std::sin(az), 0) : Eigen::Vector3d(0, 0, 1);
}

namespace {

// The orthographic view: page coordinates of the points (u right, v up, depth along the view)
// and the page layout around them (the colour bar's room on the right, the title's on top).
struct Projection {
  Eigen::RowVector3d mean;
  Eigen::Vector3d d, up, right;  // the view direction and the page's axes in space
  Eigen::VectorXd u, v, depth;
  double font = 8, W = 0, H = 0, bar = 0, margin = 0, top = 0;
  double s = 1, cu = 0, cv = 0;  // points per metre, the centre
  double X(double a) const { return (W - bar) / 2 + (a - cu) * s; }
  double Y(double b) const { return top + (H - top - margin) / 2 - (b - cv) * s; }
  // A point in space (relative to the mean) on the page.
  double x_of(const Eigen::Vector3d& q) const { return X(q.dot(right)); }
  double y_of(const Eigen::Vector3d& q) const { return Y(q.dot(up)); }
};

// How much of `focus` (weights per point) and of the path a view along d shows: each point or
// path position in front, within a spacing, of what lies in its cell of a coarse depth grid.
std::pair<double, double> visible_along(const Points& points, const Eigen::VectorXd& focus,
                                        const std::vector<std::vector<Eigen::Vector3d>>& paths, const Eigen::Vector3d& d,
                                        double spacing) {
  const Eigen::Vector3d e1 = d.unitOrthogonal(), e2 = d.cross(e1);
  const double cell = 2 * spacing;
  std::unordered_map<std::uint64_t, double> nearest;  // per cell, the nearest depth (only looked up: any order)
  const auto key = [&](const Eigen::Vector3d& q) {
    const auto i = std::int64_t(std::floor(q.dot(e1) / cell)), j = std::int64_t(std::floor(q.dot(e2) / cell));
    return (std::uint64_t(i) << 32) ^ std::uint64_t(std::uint32_t(j));
  };
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d q = points.row(i).transpose();
    auto [it, fresh] = nearest.emplace(key(q), q.dot(d));
    if (!fresh) it->second = std::min(it->second, q.dot(d));
  }
  const auto shown = [&](const Eigen::Vector3d& q) {
    const auto it = nearest.find(key(q));
    return it == nearest.end() || q.dot(d) <= it->second + 1.5 * spacing;
  };
  double f = 0, ftotal = 0, pv = 0, ptotal = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const double w = focus.size() == points.rows() ? focus[i] : 1.0;
    ftotal += w;
    if (w > 0 && shown(points.row(i).transpose())) f += w;
  }
  for (const auto& path : paths)
    for (const Eigen::Vector3d& x : path) ptotal += 1, pv += shown(x);
  return {ftotal > 0 ? f / ftotal : 1.0, ptotal > 0 ? pv / ptotal : 1.0};
}

// The automatic view: of the principal axes and 42 directions spread over the sphere (both
// ways each), the one showing most of the focus and the path (half each), the least-spread
// axis on a tie; up +z unless the view is within 25° of vertical, then the most spread axis.
void choose_view(const Points& points, const std::vector<std::vector<Eigen::Vector3d>>& paths, Render& r) {
  const Eigen::Matrix3d axes = principal_axes(points);
  if (r.view.norm() == 0) {
    std::vector<Eigen::Vector3d> candidates{axes.col(0), -axes.col(0)};
    const double golden = M_PI * (3 - std::sqrt(5.0));
    for (int k = 0; k < 42; ++k) {  // a Fibonacci sphere: even directions, the same on every machine
      const double z = 1 - (2 * k + 1) / 42.0, rho = std::sqrt(1 - z * z);
      candidates.emplace_back(rho * std::cos(golden * k), rho * std::sin(golden * k), z);
    }
    const double spacing = mean_spacing(points);
    double best = -1;
    for (const Eigen::Vector3d& d : candidates) {
      const auto [f, pv] = visible_along(points, r.focus, paths, d, spacing);
      if (0.5 * f + 0.5 * pv > best + 1e-9) best = 0.5 * f + 0.5 * pv, r.view = d;
    }
  }
  if (r.up.norm() == 0) {
    const Eigen::Vector3d d = r.view.normalized();
    r.up = std::abs(d.z()) < std::cos(25 * M_PI / 180) ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(axes.col(2));
  }
}

Projection project(const Points& points, Render& r) {
  Projection p;
  const Eigen::Index n = points.rows();
  p.mean = points.colwise().mean();
  p.d = r.view.normalized();
  p.up = r.up - r.up.dot(p.d) * p.d;
  if (p.up.norm() < 1e-9) p.up = p.d.unitOrthogonal();
  p.up.normalize();
  p.right = p.d.cross(p.up);
  p.u.resize(n), p.v.resize(n), p.depth.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d q = (points.row(i) - p.mean).transpose();
    p.u[i] = q.dot(p.right), p.v[i] = q.dot(p.up), p.depth[i] = q.dot(p.d);
  }
  const FigureStyle& st = r.style;
  p.font = st.font_pt, p.W = st.width_pt, p.H = st.height_pt;
  p.bar = 6.5 * p.font;  // room for the colour bar, its ticks and label
  p.margin = 1.2 * p.font, p.top = r.title.empty() ? p.margin : 2.2 * p.font;
  const double su = (p.W - p.bar - 2 * p.margin) / std::max(p.u.maxCoeff() - p.u.minCoeff(), 1e-12);
  const double sv = (p.H - p.top - p.margin) / std::max(p.v.maxCoeff() - p.v.minCoeff(), 1e-12);
  p.s = std::min(su, sv);
  p.cu = (p.u.maxCoeff() + p.u.minCoeff()) / 2, p.cv = (p.v.maxCoeff() + p.v.minCoeff()) / 2;
  return p;
}

// Per point: a normal (the plane of its 8 nearest neighbours) for Lambert shading, and a splat
// radius from its own spacing (the 3rd neighbour), so sparse parts are closed, not speckled.
struct Splats {
  Eigen::VectorXd radius_pt, shade;
  Eigen::MatrixXd slope;  // d(depth)/d(page x, page y) of each point's tangent plane
  double mean_gap = 0;
};

Splats splats(const Points& points, const Projection& p, double splat) {
  const Eigen::Index n = points.rows();
  const KdTree tree(points);
  Splats out;
  out.mean_gap = mean_spacing(points);
  out.radius_pt.resize(n), out.shade.resize(n), out.slope.resize(n, 2);
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  const std::size_t k = std::size_t(std::min<Eigen::Index>(n, 9));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d q = points.row(i).transpose();
    tree.knn(q, k, idx, d2);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::uint32_t j : idx) c += points.row(j).transpose();
    c /= double(idx.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (std::uint32_t j : idx) {
      const Eigen::Vector3d e = points.row(j).transpose() - c;
      C += e * e.transpose();
    }
    const Eigen::Vector3d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvectors().col(0);
    // Two-sided: a capture's normals need not be oriented; a light from over the viewer's
    // left shoulder gives the surface its shape.
    const Eigen::Vector3d light = (-p.d + 0.45 * p.up - 0.35 * p.right).normalized();
    out.shade[i] = 0.62 + 0.38 * std::abs(normal.dot(light));
    const double spacing = std::sqrt(d2[std::min<std::size_t>(3, d2.size() - 1)]);
    out.radius_pt[i] = std::max(0.25, std::min(splat * spacing, 3 * out.mean_gap) * p.s);
    // Page y grows downwards; edge-on planes (|n·d| small) are capped at 1:1.
    const double nd = std::max(0.3, std::abs(normal.dot(p.d))) * (normal.dot(p.d) < 0 ? -1 : 1);
    out.slope(i, 0) = -normal.dot(p.right) / nd / p.s;
    out.slope(i, 1) = normal.dot(p.up) / nd / p.s;
  }
  return out;
}

// A depth buffer at quarter-point cells: what the path is hidden behind.
class DepthBuffer {
 public:
  DepthBuffer(double W, double H)
      : gw_(int(std::ceil(W / kCell)) + 1), gh_(int(std::ceil(H / kCell)) + 1),
        z_(std::size_t(gw_) * std::size_t(gh_), std::numeric_limits<float>::infinity()) {}
  static constexpr double kCell = 0.25;
  // A splat of radius `rad` at (x, y), its plane through `depth` with slope (sx, sy).
  void add(double x, double y, double rad, double depth, double sx, double sy) {
    for (int gy = std::max(0, int((y - rad) / kCell)); gy <= std::min(gh_ - 1, int((y + rad) / kCell)); ++gy)
      for (int gx = std::max(0, int((x - rad) / kCell)); gx <= std::min(gw_ - 1, int((x + rad) / kCell)); ++gx) {
        const double ex = gx * kCell - x, ey = gy * kCell - y;
        if (ex * ex + ey * ey <= rad * rad) {
          float& z = z_[std::size_t(gy) * std::size_t(gw_) + std::size_t(gx)];
          z = std::min(z, float(depth + sx * ex + sy * ey));
        }
      }
  }
  // In front of what was painted at (x, y), within `tolerance`.
  bool visible(double x, double y, double z, double tolerance) const {
    const int gx = int(std::lround(x / kCell)), gy = int(std::lround(y / kCell));
    if (gx < 0 || gy < 0 || gx >= gw_ || gy >= gh_) return true;
    return z <= double(z_[std::size_t(gy) * std::size_t(gw_) + std::size_t(gx)]) + tolerance;
  }

 private:
  int gw_, gh_;
  std::vector<float> z_;
};

// The points far first, so that nearer ones paint over, each a disk in its colour and shade.
void paint(cairo_t* cr, const Projection& p, const Splats& sp, const Eigen::VectorXd& value, const std::string& map, double lo,
           double hi, DepthBuffer& zbuf) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(p.u.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return p.depth[a] > p.depth[b]; });
  for (Eigen::Index i : order) {
    const Eigen::Vector3d col = sp.shade[i] * colormap(map, (value[i] - lo) / (hi - lo));
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_new_sub_path(cr);
    const double x = p.X(p.u[i]), y = p.Y(p.v[i]), rad = sp.radius_pt[i];
    cairo_arc(cr, x, y, rad, 0, 2 * M_PI);
    cairo_fill(cr);
    zbuf.add(x, y, rad, p.depth[i], sp.slope(i, 0), sp.slope(i, 1));
  }
}

// The path where it is in front of the surface (within `tolerance`); behind it, thin and faint.
void draw_path(cairo_t* cr, const Projection& p, const std::vector<Eigen::Vector3d>& trajectory, const DepthBuffer& zbuf,
               double tolerance, const Eigen::Vector3d& colour, double width, double alpha) {
  if (trajectory.size() < 2) return;
  const double cell = DepthBuffer::kCell;
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t t = 0; t + 1 < trajectory.size(); ++t) {
    const Eigen::Vector3d qa = trajectory[t] - p.mean.transpose(), qb = trajectory[t + 1] - p.mean.transpose();
    const double xa = p.x_of(qa), ya = p.y_of(qa), xb = p.x_of(qb), yb = p.y_of(qb);
    const int pieces = std::max(1, int(std::ceil(std::hypot(xb - xa, yb - ya) / cell)));
    for (int k = 0; k < pieces; ++k) {
      const double u0 = double(k) / pieces, u1 = double(k + 1) / pieces, um = (u0 + u1) / 2;
      const double z = (1 - um) * qa.dot(p.d) + um * qb.dot(p.d);
      const bool front = zbuf.visible(xa + um * (xb - xa), ya + um * (yb - ya), z, tolerance);
      if (front) set_color(cr, colour, alpha), cairo_set_line_width(cr, width * p.font / 7);
      else set_color(cr, colour, 0.18 * alpha), cairo_set_line_width(cr, width * p.font / 14);
      cairo_move_to(cr, xa + u0 * (xb - xa), ya + u0 * (yb - ya));
      cairo_line_to(cr, xa + u1 * (xb - xa), ya + u1 * (yb - ya));
      cairo_stroke(cr);
    }
  }
}

// The start (green circle) and end (black square), and which is which at the bottom left.
void draw_ends(cairo_t* cr, const Projection& p, const std::vector<Eigen::Vector3d>& trajectory, const DepthBuffer& zbuf,
               double tolerance) {
  if (trajectory.empty()) return;
  const double font = p.font;
  const Eigen::Vector3d a = trajectory.front() - p.mean.transpose(), b = trajectory.back() - p.mean.transpose();
  // Behind the surface, the markers are as faint as the path there.
  const double alpha_a = zbuf.visible(p.x_of(a), p.y_of(a), a.dot(p.d), tolerance) ? 1 : 0.25;
  const double alpha_b = zbuf.visible(p.x_of(b), p.y_of(b), b.dot(p.d), tolerance) ? 1 : 0.25;
  cairo_set_source_rgba(cr, 0.0, 0.62, 0.45, alpha_a);
  marker(cr, Marker::circle, p.x_of(a), p.y_of(a), 0.45 * font);
  cairo_set_source_rgba(cr, 0, 0, 0, alpha_b);
  marker(cr, Marker::square, p.x_of(b), p.y_of(b), 0.45 * font);
  cairo_set_source_rgb(cr, 0.0, 0.62, 0.45);
  marker(cr, Marker::circle, p.margin, p.H - 0.8 * font, 0.35 * font);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, p.margin + 0.7 * font, p.H - 0.8 * font, "start", font, 0, 0.5);
  const double x2 = p.margin + 0.7 * font + measure(cr, "start", font).width + 1.2 * font;
  marker(cr, Marker::square, x2, p.H - 0.8 * font, 0.35 * font);
  text(cr, x2 + 0.7 * font, p.H - 0.8 * font, "end", font, 0, 0.5);
}

// A bar of a round length (1, 2 or 5 × 10^k m, at most a fifth of the drawing) at the bottom
// right, labelled in mm or m.
void draw_scale_bar(cairo_t* cr, const Projection& p) {
  const double room = 0.2 * (p.W - p.bar - 2 * p.margin) / p.s;  // metres a fifth of the drawing spans
  if (!(room > 0)) return;
  const double decade = std::pow(10.0, std::floor(std::log10(room)));
  const double len = room >= 5 * decade ? 5 * decade : room >= 2 * decade ? 2 * decade : decade;
  const double x1 = p.W - p.bar - p.margin, x0 = x1 - len * p.s, y = p.H - 0.8 * p.font;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, std::max(0.5, p.font / 10));
  cairo_move_to(cr, x0, y);
  cairo_line_to(cr, x1, y);
  for (double x : {x0, x1}) cairo_move_to(cr, x, y - 0.25 * p.font), cairo_line_to(cr, x, y + 0.25 * p.font);
  cairo_stroke(cr);
  const std::string label = len < 1 ? format_significant(len * 1000, 3) + " mm" : format_significant(len, 3) + " m";
  text(cr, (x0 + x1) / 2, y - 0.35 * p.font, label, 0.85 * p.font, 0.5, 1);
}

// The colour bar on the right with its ticks and label.
void draw_colour_bar(cairo_t* cr, const Projection& p, const Render& r, double lo, double hi) {
  const double font = p.font, W = p.W;
  const double bw = 0.9 * font, bx = W - p.bar + 0.8 * font, by0 = p.top + 0.6 * font, by1 = p.H - p.margin - 0.6 * font;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d col = colormap(r.colormap, double(k) / 199);
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_rectangle(cr, bx, by1 - (by1 - by0) * (k + 1) / 200.0, bw, (by1 - by0) / 200.0 + 0.2);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, std::max(0.4, font / 16));
  cairo_rectangle(cr, bx, by0, bw, by1 - by0);
  cairo_stroke(cr);
  double step = 1;
  for (double t : ticks(lo, hi, &step, 4)) {
    const double y = by1 - (t - lo) / (hi - lo) * (by1 - by0);
    cairo_move_to(cr, bx + bw, y);
    cairo_line_to(cr, bx + bw + 0.3 * font, y);
    cairo_stroke(cr);
    text(cr, bx + bw + 0.45 * font, y, tick_label(t, step), 0.9 * font, 0, 0.5);
  }
  if (!r.label.empty()) text(cr, W - 0.3 * font, (by0 + by1) / 2, display_label(r.label), font, 0.5, 1, -M_PI / 2);
}

}  // namespace

Render render_cloud(io::AtomicOutput& out, const Points& points, const Eigen::VectorXd& value,
                    const std::vector<std::vector<Eigen::Vector3d>>& paths, Render r) {
  if (points.rows() == 0) fail(Exit::data, out.path(), "nothing to render: no points");
  choose_view(points, paths, r);
  std::tie(r.visible_focus, r.visible_path) = visible_along(points, r.focus, paths, r.view.normalized(), mean_spacing(points));
  const Projection p = project(points, r);
  const Splats sp = splats(points, p, r.splat);
  double lo = std::isnan(r.value_min) ? value.minCoeff() : r.value_min, hi = std::isnan(r.value_max) ? value.maxCoeff() : r.value_max;
  if (!(hi > lo)) hi = lo + 1;
  // A diverging map is centred at 0 when the values straddle it.
  if (r.colormap == "coolwarm" && lo < 0 && hi > 0) lo = -std::max(-lo, hi), hi = -lo;
  Canvas c(out, r.style);
  cairo_t* cr = c.cr();
  DepthBuffer zbuf(p.W, p.H);
  paint(cr, p, sp, value, r.colormap, lo, hi, zbuf);
  const double tolerance = 1.5 * sp.mean_gap;  // in front of the surface within a spacing
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const Eigen::Vector3d colour = k == 0 ? Eigen::Vector3d(0.05, 0.05, 0.05) : series(k).color;
    draw_path(cr, p, paths[k], zbuf, tolerance, colour, r.path_width, r.path_alpha);
  }
  if (!paths.empty()) draw_ends(cr, p, paths.front(), zbuf, tolerance);
  draw_colour_bar(cr, p, r, lo, hi);
  if (r.scale_bar) draw_scale_bar(cr, p);
  // Centred on the page and shrunk to it (a long title centred over the cloud alone would start
  // off the page).
  if (!r.title.empty())
    text(cr, p.W / 2, 0.35 * p.font, display_label(r.title), fit(cr, display_label(r.title), 1.1 * p.font, p.W - p.font), 0.5, 0);
  c.finish();
  return r;
}

// The single-figure form: the figure alone, committed at once.
Render render_cloud(const std::string& path, const Points& points, const Eigen::VectorXd& value,
                    const std::vector<Eigen::Vector3d>& trajectory, Render r) {
  io::AtomicOutput out(path);
  const std::vector<std::vector<Eigen::Vector3d>> paths = trajectory.empty() ? std::vector<std::vector<Eigen::Vector3d>>{}
                                                                              : std::vector<std::vector<Eigen::Vector3d>>{trajectory};
  const Render used = render_cloud(out, points, value, paths, std::move(r));
  out.commit();
  return used;
}

}  // namespace tec::plot
