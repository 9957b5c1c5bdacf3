// The metric over time (Fig. 9): thin runs, a thick mean, a ± band.
#include "tec/plot/figures.hpp"

#include <algorithm>
#include <cmath>

#include "tec/core/error.hpp"
#include "tec/plot/canvas.hpp"
#include "tec/plot/frame.hpp"
#include "tec/plot/legend.hpp"
#include "tec/plot/series.hpp"
#include "tec/plot/text.hpp"
#include "tec/plot/ticks.hpp"

namespace tec::plot {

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

bool has_band(const LineSet& s) { return s.std.size() == s.mean.size() && s.mean.size() && s.std.cwiseAbs().maxCoeff() > 0; }

// Time from 0 to the longest series, the metric from 0 to 5 % above the largest value drawn.
Frame metric_frame(const std::vector<LineSet>& sets, double dt, const std::string& ylabel, const std::string& title,
                   const FigureStyle& style) {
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
  Frame f;
  f.W = style.width_pt, f.H = style.height_pt, f.font = style.font_pt;
  f.x0 = 0, f.x1 = std::max(tmax, dt), f.y0 = 0, f.y1 = ymax > 0 ? 1.05 * ymax : 1;
  f.xlabel = "time (s)", f.ylabel = ylabel, f.title = title;
  return f;
}

// Everything drawn, on the page: thin runs, band edges and its inside, the mean (for placing
// the legend where none of it is).
Curves drawn_curves(const Frame& fr, const std::vector<LineSet>& sets, double dt) {
  Curves drawn;
  const auto line = [&](const Eigen::VectorXd& v) {
    std::vector<Eigen::Vector2d> l;
    for (Eigen::Index t = 0; t < v.size(); ++t) {
      if (!std::isfinite(v[t])) {
        if (!l.empty()) drawn.push_back(std::move(l)), l.clear();
        continue;
      }
      l.push_back({fr.px(double(t) * dt), fr.py(v[t])});
    }
    if (!l.empty()) drawn.push_back(std::move(l));
  };
  for (const LineSet& s : sets) {
    for (const auto& r : s.runs) line(r);
    if (s.mean.size()) line(s.mean);
    if (has_band(s)) {
      line(s.mean + s.std);
      line((s.mean - s.std).cwiseMax(0.0));
      for (Eigen::Index t = 0; t < s.mean.size(); t += std::max<Eigen::Index>(1, s.mean.size() / 200))
        drawn.push_back({{fr.px(double(t) * dt), fr.py(s.mean[t] + s.std[t])},
                         {fr.px(double(t) * dt), fr.py(std::max(0.0, s.mean[t] - s.std[t]))}});
    }
  }
  return drawn;
}

// Series g: its runs thin, its ± band, its mean thick and dashed with staggered markers.
void draw_set(cairo_t* cr, const Frame& f, const LineSet& s, std::size_t g, std::size_t sets, double dt, double lw, double font) {
  const Series st = series(g);
  set_color(cr, st.color, 0.35);
  cairo_set_line_width(cr, 0.35 * lw);
  for (const auto& r : s.runs) polyline(cr, f, r, dt);
  if (s.mean.size() == 0) return;
  if (has_band(s)) {
    set_color(cr, st.color, 0.18);
    for (Eigen::Index t = 0; t < s.mean.size(); ++t) (t ? cairo_line_to : cairo_move_to)(cr, f.px(double(t) * dt), f.py(s.mean[t] + s.std[t]));
    for (Eigen::Index t = s.mean.size() - 1; t >= 0; --t) cairo_line_to(cr, f.px(double(t) * dt), f.py(std::max(0.0, s.mean[t] - s.std[t])));
    cairo_close_path(cr);
    cairo_fill(cr);
  }
  set_color(cr, st.color);
  cairo_set_line_width(cr, lw);
  set_dash(cr, st.dash, lw * 1.2);
  polyline(cr, f, s.mean, dt);
  cairo_set_dash(cr, nullptr, 0, 0);
  // Markers at staggered samples: curves on top of each other still show each series.
  const Eigen::Index n = s.mean.size(), every = std::max<Eigen::Index>(1, n / 8);
  for (Eigen::Index t = (every * Eigen::Index(g)) / Eigen::Index(std::max<std::size_t>(1, sets)); t < n; t += every)
    if (std::isfinite(s.mean[t])) marker(cr, st.marker, f.px(double(t) * dt), f.py(s.mean[t]), 0.28 * font);
}

}  // namespace

FigureLayout plot_metric(io::AtomicOutput& out, const std::vector<LineSet>& sets, double dt, const std::string& ylabel,
                         const std::string& title, const FigureStyle& style) {
  Canvas c(out, style);
  cairo_t* cr = c.cr();
  Frame f = metric_frame(sets, dt, ylabel, title, style);
  Legend legend{{}, style.font_pt};
  for (std::size_t g = 0; g < sets.size(); ++g)
    legend.entries.push_back({display_label(sets[g].label) + (sets[g].runs.empty() ? "" : " (n = " + std::to_string(sets[g].runs.size()) + ")"),
                              series(g), true, true});
  const double lw = style.font_pt / 6;
  FigureLayout L = place_legend(cr, f, legend, [&](const Frame& fr) { return drawn_curves(fr, sets, dt); }, lw);
  f.clip(cr);
  for (std::size_t g = 0; g < sets.size(); ++g) draw_set(cr, f, sets[g], g, sets.size(), dt, lw, style.font_pt);
  cairo_restore(cr);
  if (style.legend) legend.draw(cr, L.legend);
  f.axes(cr);
  c.finish();
  return L;
}

// The single-figure form: the figure alone, committed at once.
FigureLayout plot_metric(const std::string& path, const std::vector<LineSet>& sets, double dt, const std::string& ylabel,
                         const std::string& title, const FigureStyle& style) {
  io::AtomicOutput out(path);
  const FigureLayout L = plot_metric(out, sets, dt, ylabel, title, style);
  out.commit();
  return L;
}

}  // namespace tec::plot
