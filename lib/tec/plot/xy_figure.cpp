// Lines through points, with optional log axes: a timing against n_P.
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

FigureLayout plot_xy(io::AtomicOutput& out, const std::vector<XYLine>& lines, const XYAxes& ax, const FigureStyle& style) {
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
  Frame f;
  f.W = style.width_pt, f.H = style.height_pt, f.font = style.font_pt;
  f.x0 = xmin - padx, f.x1 = xmax + padx, f.y0 = ylo, f.y1 = ymax + pady;
  f.log_x = ax.log_x, f.log_y = ax.log_y;
  f.xlabel = ax.xlabel, f.ylabel = ax.ylabel, f.title = ax.title;
  Canvas c(out, style);
  cairo_t* cr = c.cr();
  const auto curves = [&](const Frame& fr) {
    Curves outl;
    for (const XYLine& l : lines) {
      std::vector<Eigen::Vector2d> p;
      for (std::size_t i = 0; i < l.x.size(); ++i) p.push_back({fr.px(tx(l.x[i])), fr.py(ty(l.y[i]))});
      outl.push_back(std::move(p));
    }
    return outl;
  };
  Legend legend{{}, style.font_pt};
  for (std::size_t g = 0; g < lines.size(); ++g) legend.entries.push_back({lines[g].label, series(g), true, true});
  const double lw = style.font_pt / 7;
  FigureLayout L = place_legend(cr, f, legend, curves, 0.35 * style.font_pt);
  f.clip(cr);
  for (std::size_t g = 0; g < lines.size(); ++g) {
    const XYLine& l = lines[g];
    const Series st = series(g);
    set_color(cr, st.color);
    cairo_set_line_width(cr, lw);
    set_dash(cr, st.dash, lw * 1.2);
    for (std::size_t i = 0; i < l.x.size(); ++i) (i ? cairo_line_to : cairo_move_to)(cr, f.px(tx(l.x[i])), f.py(ty(l.y[i])));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    for (std::size_t i = 0; i < l.x.size(); ++i) marker(cr, st.marker, f.px(tx(l.x[i])), f.py(ty(l.y[i])), 0.28 * style.font_pt);
  }
  cairo_restore(cr);
  if (style.legend) legend.draw(cr, L.legend);
  f.axes(cr);
  c.finish();
  return L;
}

// The single-figure form: the figure alone, committed at once.
FigureLayout plot_xy(const std::string& path, const std::vector<XYLine>& lines, const XYAxes& axes, const FigureStyle& style) {
  io::AtomicOutput out(path);
  const FigureLayout L = plot_xy(out, lines, axes, style);
  out.commit();
  return L;
}

}  // namespace tec::plot
