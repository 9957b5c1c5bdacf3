// Box plots (Figs. 7–8) of a metric against a parameter.
#include "tec/plot/figures.hpp"

#include <algorithm>
#include <cmath>

#include "tec/eval/aggregate.hpp"
#include "tec/core/error.hpp"
#include "tec/plot/canvas.hpp"
#include "tec/plot/frame.hpp"
#include "tec/plot/legend.hpp"
#include "tec/plot/series.hpp"
#include "tec/plot/text.hpp"
#include "tec/plot/ticks.hpp"

namespace tec::plot {

FigureLayout plot_boxes(io::AtomicOutput& out, const std::vector<Box>& boxes, const std::string& xlabel,
                        const std::string& ylabel, const std::string& title, const FigureStyle& style) {
  const std::string& path = out.path();
  if (boxes.empty()) fail(Exit::usage, path, "no groups to draw");
  Canvas c(out, style);
  cairo_t* cr = c.cr();
  double ymax = 0;
  for (const Box& b : boxes)
    for (double v : b.values) ymax = std::max(ymax, v);
  Frame f;
  f.W = style.width_pt, f.H = style.height_pt, f.font = style.font_pt;
  f.x0 = 0, f.x1 = double(boxes.size()), f.y0 = 0, f.y1 = ymax > 0 ? 1.05 * ymax : 1;
  f.xlabel = xlabel, f.ylabel = ylabel, f.title = title, f.x_ticks = false;
  f.layout(cr);
  // Group labels wider than their slot are turned 40° (ending under their box) and get the
  // room they need below the plot, shrunk (to 60 % at most) so they take under 40 % of it.
  double widest = 0;
  for (const Box& b : boxes) widest = std::max(widest, measure(cr, display_label(b.label), f.font).width);
  const double slot = (f.W - f.left - f.right) / double(boxes.size());
  const bool turn = widest > 0.92 * slot;
  const double turn_angle = 40 * M_PI / 180;
  double label_font = f.font;
  if (turn) {
    label_font = std::max(0.6 * f.font, std::min(f.font, f.font * 0.4 * f.H / (widest * std::sin(turn_angle) + f.font)));
    f.bottom += (widest * label_font / f.font) * std::sin(turn_angle) + label_font * std::cos(turn_angle);
  } else {
    f.bottom += 1.3 * f.font;  // the group labels' row, above the x label
  }
  FigureLayout L;
  L.width_pt = f.W, L.height_pt = f.H, L.plot = f.area();
  const double lw = std::max(0.4, style.font_pt / 12);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    std::vector<double> v = boxes[i].values;
    std::sort(v.begin(), v.end());
    const double q1 = eval::quantile(v, 0.25), q2 = eval::quantile(v, 0.5), q3 = eval::quantile(v, 0.75), iqr = q3 - q1;
    double lo = q1, hi = q3;
    for (double x : v) {
      if (x >= q1 - 1.5 * iqr) lo = std::min(lo, x);
      if (x <= q3 + 1.5 * iqr) hi = std::max(hi, x);
    }
    const double cx = f.px(double(i) + 0.5), half = 0.3 * (f.px(1) - f.px(0));
    set_color(cr, series(i).color, 0.45);
    cairo_rectangle(cr, cx - half, f.py(q3), 2 * half, f.py(q1) - f.py(q3));
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, lw);
    cairo_stroke(cr);
    cairo_set_line_width(cr, 2 * lw);
    cairo_move_to(cr, cx - half, f.py(q2));
    cairo_line_to(cr, cx + half, f.py(q2));
    cairo_stroke(cr);
    cairo_set_line_width(cr, lw);
    for (auto [a, b] : {std::pair{q3, hi}, std::pair{q1, lo}}) {
      cairo_move_to(cr, cx, f.py(a));
      cairo_line_to(cr, cx, f.py(b));
      cairo_move_to(cr, cx - half / 2, f.py(b));
      cairo_line_to(cr, cx + half / 2, f.py(b));
      cairo_stroke(cr);
    }
    for (double x : v)
      if (x < lo || x > hi) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, cx, f.py(x), 0.22 * style.font_pt, 0, 2 * M_PI);
        cairo_fill(cr);
      }
    if (turn)
      text(cr, cx, f.H - f.bottom + 0.4 * f.font, display_label(boxes[i].label), label_font, 1, 0, -turn_angle);
    else
      text(cr, cx, f.H - f.bottom + 0.4 * f.font, display_label(boxes[i].label), f.font, 0.5, 0);
  }
  f.axes(cr);
  c.finish();
  return L;
}

// The single-figure form: the figure alone, committed at once.
FigureLayout plot_boxes(const std::string& path, const std::vector<Box>& boxes, const std::string& xlabel,
                        const std::string& ylabel, const std::string& title, const FigureStyle& style) {
  io::AtomicOutput out(path);
  const FigureLayout L = plot_boxes(out, boxes, xlabel, ylabel, title, style);
  out.commit();
  return L;
}

}  // namespace tec::plot
