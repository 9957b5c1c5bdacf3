#include "tec/plot/frame.hpp"

#include <algorithm>
#include <cmath>

#include "tec/plot/text.hpp"
#include "tec/plot/ticks.hpp"

namespace tec::plot {

void Frame::layout(cairo_t* cr, double extra_right) {
  double widest = 0;
  for (const std::string& l : y_labels()) widest = std::max(widest, measure(cr, l, font).width);
  left = widest + 0.6 * font + (ylabel.empty() ? 0.4 * font : 1.9 * font);
  bottom = (x_ticks ? 1.6 * font : 0.6 * font) + (xlabel.empty() ? 0.4 * font : 1.5 * font) + below;
  top = title.empty() ? 0.8 * font : 2.0 * font;
  right = 0.9 * font + extra_right;
}

std::vector<std::string> Frame::y_labels() const {
  std::vector<std::string> out;
  if (log_y) {
    for (const LogTick& t : log_ticks(y0, y1))
      if (t.major) out.push_back(log_label(t.at, t.plain));
  } else {
    double step = 1;
    for (double t : ticks(y0, y1, &step)) out.push_back(tick_label(t, step));
  }
  return out;
}

void Frame::axes(cairo_t* cr) const {
  const double tick = 0.35 * font, lw = std::max(0.4, font / 16);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_set_line_width(cr, lw);
  cairo_rectangle(cr, left, top, W - left - right, H - top - bottom);
  cairo_stroke(cr);
  const auto ytick = [&](double at, bool major, const std::string& label) {
    cairo_move_to(cr, left - (major ? tick : 0.6 * tick), py(at));
    cairo_line_to(cr, left, py(at));
    cairo_stroke(cr);
    if (!label.empty()) text(cr, left - tick - 0.25 * font, py(at), label, font, 1, 0.5);
  };
  const auto xtick = [&](double at, bool major, const std::string& label) {
    cairo_move_to(cr, px(at), H - bottom);
    cairo_line_to(cr, px(at), H - bottom + (major ? tick : 0.6 * tick));
    cairo_stroke(cr);
    if (!label.empty()) text(cr, px(at), H - bottom + tick + 0.15 * font, label, font, 0.5, 0);
  };
  if (log_y) {
    for (const LogTick& t : log_ticks(y0, y1)) ytick(t.at, t.major, t.major ? log_label(t.at, t.plain) : "");
  } else {
    double step = 1;
    for (double t : ticks(y0, y1, &step)) ytick(t, true, tick_label(t, step));
  }
  if (x_ticks) {
    if (log_x) {
      for (const LogTick& t : log_ticks(x0, x1)) xtick(t.at, t.major, t.major ? log_label(t.at, t.plain) : "");
    } else {
      // As many as fit: labels at least 1.5 font apart on a narrow plot.
      double step = 1;
      std::vector<double> at;
      for (int target = 5; target >= 2; --target) {
        at = ticks(x0, x1, &step, target);
        double widths = 0;
        for (double t : at) widths += measure(cr, tick_label(t, step), font).width + 1.5 * font;
        if (widths <= W - left - right) break;
      }
      for (double t : at) xtick(t, true, tick_label(t, step));
    }
  }
  const double aw = W - left - right, ah = H - top - bottom;
  if (!xlabel.empty()) text(cr, (left + W - right) / 2, H - below - 0.25 * font, display_label(xlabel), fit(cr, display_label(xlabel), font, aw), 0.5, 1);
  if (!ylabel.empty())
    text(cr, 0.3 * font, (top + H - bottom) / 2, display_label(ylabel), fit(cr, display_label(ylabel), font, ah), 0.5, 0, -M_PI / 2);
  if (!title.empty()) text(cr, W / 2, 0.35 * font, display_label(title), fit(cr, display_label(title), 1.1 * font, W - font), 0.5, 0);
}

}  // namespace tec::plot
