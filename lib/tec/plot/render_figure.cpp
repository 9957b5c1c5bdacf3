// The surface as shaded splats coloured by a value, the path over it hidden where it passes behind.
#include "tec/plot/figures.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "tec/geometry/axes.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/target/build.hpp"
#include "tec/core/error.hpp"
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

Render render_cloud(io::AtomicOutput& out, const Points& points, const Eigen::VectorXd& value,
                    const std::vector<Eigen::Vector3d>& trajectory, Render r) {
  const std::string& path = out.path();
  const Eigen::Index n = points.rows();
  if (n == 0) fail(Exit::data, path, "nothing to render: no points");
  const Eigen::RowVector3d mean = points.colwise().mean();
  if (r.view.norm() == 0 || r.up.norm() == 0) {
    // Automatic: look along the direction of least spread, up along the most.
    const Eigen::Matrix3d axes = principal_axes(points);
    if (r.view.norm() == 0) r.view = axes.col(0);
    if (r.up.norm() == 0) r.up = axes.col(2);
  }
  const Eigen::Vector3d d = r.view.normalized();
  Eigen::Vector3d up = r.up - r.up.dot(d) * d;
  if (up.norm() < 1e-9) up = d.unitOrthogonal();
  up.normalize();
  const Eigen::Vector3d right = d.cross(up);
  Eigen::VectorXd u(n), v(n), depth(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d q = (points.row(i) - mean).transpose();
    u[i] = q.dot(right), v[i] = q.dot(up), depth[i] = q.dot(d);
  }
  const FigureStyle& st = r.style;
  const double font = st.font_pt, W = st.width_pt, H = st.height_pt;
  const double bar = 6.5 * font;  // room for the colour bar, its ticks and label
  const double margin = 1.2 * font, top = r.title.empty() ? margin : 2.2 * font;
  const double su = (W - bar - 2 * margin) / std::max(u.maxCoeff() - u.minCoeff(), 1e-12);
  const double sv = (H - top - margin) / std::max(v.maxCoeff() - v.minCoeff(), 1e-12);
  const double s = std::min(su, sv);
  const double cu = (u.maxCoeff() + u.minCoeff()) / 2, cv = (v.maxCoeff() + v.minCoeff()) / 2;
  const auto X = [&](double a) { return (W - bar) / 2 + (a - cu) * s; };
  const auto Y = [&](double b) { return top + (H - top - margin) / 2 - (b - cv) * s; };
  // Per point: a normal (the plane of its 8 nearest neighbours) for Lambert shading, and a splat
  // radius from its own spacing (the 3rd neighbour), so sparse parts are closed, not speckled.
  const KdTree tree(points);
  const double mean_gap = mean_spacing(points);
  Eigen::VectorXd radius_pt(n), shade(n);
  Eigen::MatrixXd slope(n, 2);  // d(depth)/d(page x, page y) of each point's tangent plane
  {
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
      const Eigen::Vector3d light = (-d + 0.45 * up - 0.35 * right).normalized();
      shade[i] = 0.62 + 0.38 * std::abs(normal.dot(light));
      const double spacing = std::sqrt(d2[std::min<std::size_t>(3, d2.size() - 1)]);
      radius_pt[i] = std::max(0.25, std::min(r.splat * spacing, 3 * mean_gap) * s);
      // Page y grows downwards; edge-on planes (|n·d| small) are capped at 1:1.
      const double nd = std::max(0.3, std::abs(normal.dot(d))) * (normal.dot(d) < 0 ? -1 : 1);
      slope(i, 0) = -normal.dot(right) / nd / s;
      slope(i, 1) = normal.dot(up) / nd / s;
    }
  }
  double lo = value.minCoeff(), hi = value.maxCoeff();
  if (!(hi > lo)) hi = lo + 1;
  // A diverging map is centred at 0 when the values straddle it.
  if (r.colormap == "coolwarm" && lo < 0 && hi > 0) lo = -std::max(-lo, hi), hi = -lo;
  Canvas c(out, st);
  cairo_t* cr = c.cr();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return depth[a] > depth[b]; });
  // A depth buffer at quarter-point cells: what the path is hidden behind.
  const double cell = 0.25;
  const int gw = int(std::ceil(W / cell)) + 1, gh = int(std::ceil(H / cell)) + 1;
  std::vector<float> zbuf(std::size_t(gw) * std::size_t(gh), std::numeric_limits<float>::infinity());
  for (Eigen::Index i : order) {  // far first: nearer points paint over
    const Eigen::Vector3d col = shade[i] * colormap(r.colormap, (value[i] - lo) / (hi - lo));
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_new_sub_path(cr);
    const double x = X(u[i]), y = Y(v[i]), rad = radius_pt[i];
    cairo_arc(cr, x, y, rad, 0, 2 * M_PI);
    cairo_fill(cr);
    for (int gy = std::max(0, int((y - rad) / cell)); gy <= std::min(gh - 1, int((y + rad) / cell)); ++gy)
      for (int gx = std::max(0, int((x - rad) / cell)); gx <= std::min(gw - 1, int((x + rad) / cell)); ++gx) {
        const double ex = gx * cell - x, ey = gy * cell - y;
        if (ex * ex + ey * ey <= rad * rad) {
          float& z = zbuf[std::size_t(gy) * std::size_t(gw) + std::size_t(gx)];
          z = std::min(z, float(depth[i] + slope(i, 0) * ex + slope(i, 1) * ey));
        }
      }
  }
  // The path where it is in front of the surface (within a spacing); behind it, thin and faint.
  const double tolerance = 1.5 * mean_gap;
  const auto visible = [&](double x, double y, double z) {
    const int gx = int(std::lround(x / cell)), gy = int(std::lround(y / cell));
    if (gx < 0 || gy < 0 || gx >= gw || gy >= gh) return true;
    return z <= double(zbuf[std::size_t(gy) * std::size_t(gw) + std::size_t(gx)]) + tolerance;
  };
  if (trajectory.size() > 1) {
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (std::size_t t = 0; t + 1 < trajectory.size(); ++t) {
      const Eigen::Vector3d qa = trajectory[t] - mean.transpose(), qb = trajectory[t + 1] - mean.transpose();
      const double xa = X(qa.dot(right)), ya = Y(qa.dot(up)), xb = X(qb.dot(right)), yb = Y(qb.dot(up));
      const int pieces = std::max(1, int(std::ceil(std::hypot(xb - xa, yb - ya) / cell)));
      for (int k = 0; k < pieces; ++k) {
        const double u0 = double(k) / pieces, u1 = double(k + 1) / pieces, um = (u0 + u1) / 2;
        const double z = (1 - um) * qa.dot(d) + um * qb.dot(d);
        const bool front = visible(xa + um * (xb - xa), ya + um * (yb - ya), z);
        if (front) cairo_set_source_rgb(cr, 0.05, 0.05, 0.05), cairo_set_line_width(cr, font / 7);
        else cairo_set_source_rgba(cr, 0.05, 0.05, 0.05, 0.18), cairo_set_line_width(cr, font / 14);
        cairo_move_to(cr, xa + u0 * (xb - xa), ya + u0 * (yb - ya));
        cairo_line_to(cr, xa + u1 * (xb - xa), ya + u1 * (yb - ya));
        cairo_stroke(cr);
      }
    }
  }
  if (!trajectory.empty()) {
    const Eigen::Vector3d a = trajectory.front() - mean.transpose(), b = trajectory.back() - mean.transpose();
    // Behind the surface, the markers are as faint as the path there.
    const double alpha_a = visible(X(a.dot(right)), Y(a.dot(up)), a.dot(d)) ? 1 : 0.25;
    const double alpha_b = visible(X(b.dot(right)), Y(b.dot(up)), b.dot(d)) ? 1 : 0.25;
    cairo_set_source_rgba(cr, 0.0, 0.62, 0.45, alpha_a);
    marker(cr, Marker::circle, X(a.dot(right)), Y(a.dot(up)), 0.45 * font);
    cairo_set_source_rgba(cr, 0, 0, 0, alpha_b);
    marker(cr, Marker::square, X(b.dot(right)), Y(b.dot(up)), 0.45 * font);
    // Which marker is which, bottom left.
    cairo_set_source_rgb(cr, 0.0, 0.62, 0.45);
    marker(cr, Marker::circle, margin, H - 0.8 * font, 0.35 * font);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, margin + 0.7 * font, H - 0.8 * font, "start", font, 0, 0.5);
    const double x2 = margin + 0.7 * font + measure(cr, "start", font).width + 1.2 * font;
    marker(cr, Marker::square, x2, H - 0.8 * font, 0.35 * font);
    text(cr, x2 + 0.7 * font, H - 0.8 * font, "end", font, 0, 0.5);
  }
  // Colour bar with ticks and its label.
  const double bw = 0.9 * font, bx = W - bar + 0.8 * font, by0 = top + 0.6 * font, by1 = H - margin - 0.6 * font;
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
  // Centred on the page and shrunk to it (a long title centred over the cloud alone would start
  // off the page).
  if (!r.title.empty()) text(cr, W / 2, 0.35 * font, display_label(r.title), fit(cr, display_label(r.title), 1.1 * font, W - font), 0.5, 0);
  c.finish();
  return r;
}

// The single-figure form: the figure alone, committed at once.
Render render_cloud(const std::string& path, const Points& points, const Eigen::VectorXd& value,
                    const std::vector<Eigen::Vector3d>& trajectory, Render r) {
  io::AtomicOutput out(path);
  const Render used = render_cloud(out, points, value, trajectory, std::move(r));
  out.commit();
  return used;
}

}  // namespace tec::plot
