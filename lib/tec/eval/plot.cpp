#include "tec/eval/plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/eval/aggregate.hpp"
#include "tec/geometry/axes.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/format.hpp"

namespace tec::eval {
namespace {

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// A drawing surface that ends as PNG or SVG bytes, written to `out` (committed by its owner).
class Canvas {
 public:
  Canvas(io::AtomicOutput& out, int w, int h) : out_(out), path_(out.path()), w_(w), h_(h) {
    const std::string& path = path_;
    const std::string ext = to_lower(path.substr(path.find_last_of('.') + 1));
    svg_ = ext == "svg";
    if (!svg_ && ext != "png") fail(Exit::usage, path, "figures are .png or .svg");
    surface_ = svg_ ? cairo_svg_surface_create_for_stream(append, &bytes_, w, h)
                    : cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cr_ = cairo_create(surface_);
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, 13);
  }
  ~Canvas() {
    if (cr_) cairo_destroy(cr_);
    if (surface_) cairo_surface_destroy(surface_);
  }
  cairo_t* cr() { return cr_; }
  void finish() {
    cairo_destroy(cr_);
    cr_ = nullptr;
    if (!svg_ && cairo_surface_write_to_png_stream(surface_, append, &bytes_) != CAIRO_STATUS_SUCCESS)
      fail(Exit::io, path_, "cannot encode the PNG");
    cairo_surface_finish(surface_);
    if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) fail(Exit::io, path_, "cannot draw the figure");
    cairo_surface_destroy(surface_);
    surface_ = nullptr;
    out_.write(bytes_);
  }

 private:
  io::AtomicOutput& out_;
  std::string path_, bytes_;
  int w_, h_;
  bool svg_ = false;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

void text(cairo_t* cr, double x, double y, const std::string& s, double align_x = 0, double align_y = 0) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align_x * e.width - e.x_bearing, y - align_y * e.height - e.y_bearing);
  cairo_show_text(cr, s.c_str());
}

// "Nice" tick values covering [lo, hi].
std::vector<double> ticks(double lo, double hi, int target = 6) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / target, mag = std::pow(10, std::floor(std::log10(raw)));
  const double step = raw / mag < 1.5 ? mag : raw / mag < 3 ? 2 * mag : raw / mag < 7 ? 5 * mag : 10 * mag;
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::abs(v) < 1e-12 * step ? 0 : v);
  return t;
}

// Whole powers of ten in a log10 range (at least the two ends when it spans less than one).
std::vector<double> decades(double lo, double hi) {
  std::vector<double> t;
  // Fewer than three decades: 1, 2 and 5 of each.
  const bool fine = hi - lo < 3;
  for (double d = std::floor(lo); d <= hi + 1e-9; d += 1)
    for (double m : fine ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
      const double v = d + std::log10(m);
      if (v >= lo - 1e-9 && v <= hi + 1e-9) t.push_back(v);
    }
  if (t.size() < 2) t = {lo, hi};
  return t;
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// The plot frame: maps data to the canvas inside margins; draws axes, ticks, labels.
struct Frame {
  Frame(double x0_, double x1_, double y0_, double y1_, double w, double h) : x0(x0_), x1(x1_), y0(y0_), y1(y1_), W(w), H(h) {}
  double x0, x1, y0, y1;  // data range
  double W, H;
  double left = 80, right = 30, top = 40, bottom = 60;
  bool log_x = false, log_y = false;  // the range is log10 of the data: ticks at decades
  // Saves the state and clips drawing to the plot area (the caller restores).
  void clip(cairo_t* cr) const {
    cairo_save(cr);
    cairo_rectangle(cr, left, top, W - left - right, H - top - bottom);
    cairo_clip(cr);
  }
  double px(double x) const { return left + (x - x0) / (x1 - x0) * (W - left - right); }
  double py(double y) const { return H - bottom - (y - y0) / (y1 - y0) * (H - top - bottom); }
  void axes(cairo_t* cr, const std::string& xlabel, const std::string& ylabel, const std::string& title,
            bool x_ticks = true) const {
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, left, top, W - left - right, H - top - bottom);
    cairo_stroke(cr);
    for (double t : log_y ? decades(y0, y1) : ticks(y0, y1)) {
      cairo_move_to(cr, left - 5, py(t));
      cairo_line_to(cr, left, py(t));
      cairo_stroke(cr);
      text(cr, left - 8, py(t), short_number(log_y ? std::pow(10.0, t) : t), 1, 0.5);
    }
    if (x_ticks)
      for (double t : log_x ? decades(x0, x1) : ticks(x0, x1)) {
        cairo_move_to(cr, px(t), H - bottom);
        cairo_line_to(cr, px(t), H - bottom + 5);
        cairo_stroke(cr);
        text(cr, px(t), H - bottom + 8, short_number(log_x ? std::pow(10.0, t) : t), 0.5, 0);
      }
    text(cr, (left + W - right) / 2, H - 22, xlabel, 0.5, 0);
    cairo_save(cr);
    cairo_translate(cr, 18, (top + H - bottom) / 2);
    cairo_rotate(cr, -M_PI / 2);
    text(cr, 0, 0, ylabel, 0.5, 0.5);
    cairo_restore(cr);
    cairo_set_font_size(cr, 15);
    text(cr, W / 2, 12, title, 0.5, 0);
    cairo_set_font_size(cr, 13);
  }
};

const Eigen::Vector3d kPalette[] = {{0.12, 0.47, 0.71}, {1.0, 0.5, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                                    {0.58, 0.4, 0.74},  {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.5, 0.5, 0.5}};

// A swatch of each line's palette colour at swatch_x and its label at text_x, one row each
// from the top of the frame.
void legend(cairo_t* cr, const Frame& f, double swatch_x, double text_x, const std::vector<std::string>& labels) {
  for (std::size_t g = 0; g < labels.size(); ++g) {
    const Eigen::Vector3d col = kPalette[g % 8];
    const double ly = f.top + 14 + 18 * double(g);
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_rectangle(cr, swatch_x, ly - 5, 18, 4);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, text_x, ly - 3, labels[g], 0, 0.5);
  }
}

}  // namespace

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

namespace {
// The largest finite value (NaN marks a gap: a sample out of contact, say).
double finite_max(const Eigen::VectorXd& v) {
  double m = -INFINITY;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i])) m = std::max(m, v[i]);
  return m;
}
// A line through (t dt, v[t]), broken where v is not finite.
void polyline(cairo_t* cr, const Frame& f, const Eigen::VectorXd& v, double dt) {
  bool open = false;
  for (Eigen::Index t = 0; t < v.size(); ++t) {
    if (!std::isfinite(v[t])) {
      open = false;
      continue;
    }
    (open ? cairo_line_to : cairo_move_to)(cr, f.px(double(t) * dt), f.py(v[t]));
    open = true;
  }
  cairo_stroke(cr);
}
}  // namespace

void plot_metric(io::AtomicOutput& out, const std::vector<LineSet>& sets, double dt, const std::string& ylabel,
                 const std::string& title) {
  Canvas c(out, 900, 560);
  cairo_t* cr = c.cr();
  double ymax = 0, tmax = 0;
  for (const LineSet& s : sets) {
    for (const auto& r : s.runs) {
      if (r.size()) ymax = std::max(ymax, finite_max(r));
      tmax = std::max(tmax, double(r.size() - 1) * dt);
    }
    if (s.mean.size()) {
      ymax = std::max(ymax, finite_max(s.mean + s.std));
      tmax = std::max(tmax, double(s.mean.size() - 1) * dt);
    }
  }
  const Frame f(0, std::max(tmax, dt), 0, ymax > 0 ? 1.05 * ymax : 1, 900, 560);
  f.clip(cr);
  for (std::size_t g = 0; g < sets.size(); ++g) {
    const LineSet& s = sets[g];
    const Eigen::Vector3d col = kPalette[g % 8];
    cairo_set_source_rgba(cr, col[0], col[1], col[2], 0.35);
    cairo_set_line_width(cr, 0.8);
    for (const auto& r : s.runs) polyline(cr, f, r, dt);
    if (s.mean.size() == 0) continue;
    // ± std band (where there is one), then the mean.
    if (s.std.size() == s.mean.size() && s.std.cwiseAbs().maxCoeff() > 0) {
      cairo_set_source_rgba(cr, col[0], col[1], col[2], 0.2);
      for (Eigen::Index t = 0; t < s.mean.size(); ++t)
        (t ? cairo_line_to : cairo_move_to)(cr, f.px(double(t) * dt), f.py(s.mean[t] + s.std[t]));
      for (Eigen::Index t = s.mean.size() - 1; t >= 0; --t) cairo_line_to(cr, f.px(double(t) * dt), f.py(std::max(0.0, s.mean[t] - s.std[t])));
      cairo_close_path(cr);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_set_line_width(cr, 2.5);
    polyline(cr, f, s.mean, dt);
  }
  cairo_restore(cr);
  std::vector<std::string> labels;  // legend, outside the clip
  for (const LineSet& s : sets) labels.push_back(s.label + (s.runs.empty() ? "" : " (n=" + std::to_string(s.runs.size()) + ")"));
  legend(cr, f, f.W - f.right - 230, f.W - f.right - 205, labels);
  f.axes(cr, "time (s)", ylabel, title);
  c.finish();
}

void plot_boxes(io::AtomicOutput& out, const std::vector<Box>& boxes, const std::string& xlabel,
                const std::string& ylabel, const std::string& title) {
  const std::string& path = out.path();
  if (boxes.empty()) fail(Exit::usage, path, "no groups to draw");
  Canvas c(out, 800, 520);
  cairo_t* cr = c.cr();
  double ymax = 0;
  for (const Box& b : boxes)
    for (double v : b.values) ymax = std::max(ymax, v);
  const Frame f(0, double(boxes.size()), 0, ymax > 0 ? 1.05 * ymax : 1, 800, 520);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    std::vector<double> v = boxes[i].values;
    std::sort(v.begin(), v.end());
    const double q1 = quantile(v, 0.25), q2 = quantile(v, 0.5), q3 = quantile(v, 0.75), iqr = q3 - q1;
    double lo = q1, hi = q3;
    for (double x : v) {
      if (x >= q1 - 1.5 * iqr) lo = std::min(lo, x);
      if (x <= q3 + 1.5 * iqr) hi = std::max(hi, x);
    }
    const double cx = f.px(double(i) + 0.5), half = 0.3 * (f.px(1) - f.px(0));
    const Eigen::Vector3d col = kPalette[i % 8];
    cairo_set_source_rgba(cr, col[0], col[1], col[2], 0.5);
    cairo_rectangle(cr, cx - half, f.py(q3), 2 * half, f.py(q1) - f.py(q3));
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    cairo_set_line_width(cr, 2);
    cairo_move_to(cr, cx - half, f.py(q2));
    cairo_line_to(cr, cx + half, f.py(q2));
    cairo_stroke(cr);
    cairo_set_line_width(cr, 1);
    for (auto [a, b] : {std::pair{q3, hi}, std::pair{q1, lo}}) {
      cairo_move_to(cr, cx, f.py(a));
      cairo_line_to(cr, cx, f.py(b));
      cairo_move_to(cr, cx - half / 2, f.py(b));
      cairo_line_to(cr, cx + half / 2, f.py(b));
      cairo_stroke(cr);
    }
    for (double x : v)
      if (x < lo || x > hi) {
        cairo_arc(cr, cx, f.py(x), 2.5, 0, 2 * M_PI);
        cairo_fill(cr);
      }
    text(cr, cx, f.H - f.bottom + 8, boxes[i].label, 0.5, 0);
  }
  f.axes(cr, xlabel, ylabel, title, false);
  c.finish();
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
  const double bar = 90;  // room for the colour bar
  const double W = r.width, H = r.height, margin = 30;
  const double su = (W - bar - 2 * margin) / std::max(u.maxCoeff() - u.minCoeff(), 1e-12);
  const double sv = (H - 2 * margin - 20) / std::max(v.maxCoeff() - v.minCoeff(), 1e-12);
  const double s = std::min(su, sv);
  const double cu = (u.maxCoeff() + u.minCoeff()) / 2, cv = (v.maxCoeff() + v.minCoeff()) / 2;
  const auto X = [&](double a) { return (W - bar) / 2 + (a - cu) * s; };
  const auto Y = [&](double b) { return H / 2 + 10 - (b - cv) * s; };
  const double dot = std::max(1.5, 0.8 * mean_spacing(points) * s);
  double lo = value.minCoeff(), hi = value.maxCoeff();
  if (!(hi > lo)) hi = lo + 1;
  Canvas c(out, r.width, r.height);
  cairo_t* cr = c.cr();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return depth[a] > depth[b]; });
  for (Eigen::Index i : order) {  // far first: nearer points paint over
    const Eigen::Vector3d col = colormap(r.colormap, (value[i] - lo) / (hi - lo));
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_arc(cr, X(u[i]), Y(v[i]), dot, 0, 2 * M_PI);
    cairo_fill(cr);
  }
  if (trajectory.size() > 1) {
    cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
    cairo_set_line_width(cr, 1.6);
    for (std::size_t t = 0; t < trajectory.size(); ++t) {
      const Eigen::Vector3d q = trajectory[t] - mean.transpose();
      (t ? cairo_line_to : cairo_move_to)(cr, X(q.dot(right)), Y(q.dot(up)));
    }
    cairo_stroke(cr);
  }
  if (!trajectory.empty()) {
    const Eigen::Vector3d a = trajectory.front() - mean.transpose(), b = trajectory.back() - mean.transpose();
    cairo_set_source_rgb(cr, 0.0, 0.75, 0.0);
    cairo_arc(cr, X(a.dot(right)), Y(a.dot(up)), 6, 0, 2 * M_PI);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_rectangle(cr, X(b.dot(right)) - 5, Y(b.dot(up)) - 5, 10, 10);
    cairo_fill(cr);
  }
  // Colour bar.
  const double bx = W - bar + 20, by0 = 50, by1 = H - 50;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d col = colormap(r.colormap, double(k) / 199);
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_rectangle(cr, bx, by1 - (by1 - by0) * (k + 1) / 200.0, 18, (by1 - by0) / 200.0 + 0.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, bx, by0, 18, by1 - by0);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 11);
  text(cr, bx + 9, by0 - 6, short_number(hi), 0.5, 1);
  text(cr, bx + 9, by1 + 6, short_number(lo), 0.5, 0);
  cairo_set_font_size(cr, 14);
  text(cr, (W - bar) / 2, 10, r.title.empty() ? r.label : r.title + " — " + r.label, 0.5, 0);
  c.finish();
  return r;
}

void plot_xy(io::AtomicOutput& out, const std::vector<XYLine>& lines, const XYAxes& ax) {
  const std::string& path = out.path();
  if (lines.empty()) fail(Exit::data, path, "nothing to draw: no record has both the x and the y key");
  const auto tx = [&](double v) { return ax.log_x ? std::log10(v) : v; };
  const auto ty = [&](double v) { return ax.log_y ? std::log10(v) : v; };
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const XYLine& l : lines)
    for (std::size_t i = 0; i < l.x.size(); ++i) {
      if ((ax.log_x && !(l.x[i] > 0)) || (ax.log_y && !(l.y[i] > 0)))
        fail(Exit::data, path, "a logarithmic axis needs positive values ('" + l.label + "' has " + short_number(ax.log_y ? l.y[i] : l.x[i]) + ")");
      xmin = std::min(xmin, tx(l.x[i])), xmax = std::max(xmax, tx(l.x[i]));
      ymin = std::min(ymin, ty(l.y[i])), ymax = std::max(ymax, ty(l.y[i]));
    }
  if (!(xmax > xmin)) xmin -= 0.5, xmax += 0.5;
  if (!(ymax > ymin)) ymin -= 0.5, ymax += 0.5;
  const double padx = 0.04 * (xmax - xmin), pady = 0.06 * (ymax - ymin);
  const double ylo = !ax.log_y && ymin >= 0 && ymin - pady < 0 ? 0.0 : ymin - pady;  // non-negative: from 0
  Frame f(xmin - padx, xmax + padx, ylo, ymax + pady, 900, 560);
  f.log_x = ax.log_x, f.log_y = ax.log_y;
  Canvas c(out, 900, 560);
  cairo_t* cr = c.cr();
  f.clip(cr);
  for (std::size_t g = 0; g < lines.size(); ++g) {
    const XYLine& l = lines[g];
    const Eigen::Vector3d col = kPalette[g % 8];
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_set_line_width(cr, 2);
    for (std::size_t i = 0; i < l.x.size(); ++i) (i ? cairo_line_to : cairo_move_to)(cr, f.px(tx(l.x[i])), f.py(ty(l.y[i])));
    cairo_stroke(cr);
    for (std::size_t i = 0; i < l.x.size(); ++i) {  // markers
      cairo_arc(cr, f.px(tx(l.x[i])), f.py(ty(l.y[i])), 3.5, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }
  cairo_restore(cr);
  std::vector<std::string> labels;  // legend, top left
  for (const XYLine& l : lines) labels.push_back(l.label);
  legend(cr, f, f.left + 12, f.left + 36, labels);
  f.axes(cr, ax.xlabel, ax.ylabel, ax.title);
  c.finish();
}

// The single-figure forms: the figure alone, committed at once.
void plot_metric(const std::string& path, const std::vector<LineSet>& sets, double dt, const std::string& ylabel,
                 const std::string& title) {
  io::AtomicOutput out(path);
  plot_metric(out, sets, dt, ylabel, title);
  out.commit();
}

void plot_boxes(const std::string& path, const std::vector<Box>& boxes, const std::string& xlabel, const std::string& ylabel,
                const std::string& title) {
  io::AtomicOutput out(path);
  plot_boxes(out, boxes, xlabel, ylabel, title);
  out.commit();
}

Render render_cloud(const std::string& path, const Points& points, const Eigen::VectorXd& value,
                    const std::vector<Eigen::Vector3d>& trajectory, Render r) {
  io::AtomicOutput out(path);
  const Render used = render_cloud(out, points, value, trajectory, std::move(r));
  out.commit();
  return used;
}

void plot_xy(const std::string& path, const std::vector<XYLine>& lines, const XYAxes& axes) {
  io::AtomicOutput out(path);
  plot_xy(out, lines, axes);
  out.commit();
}

}  // namespace tec::eval
