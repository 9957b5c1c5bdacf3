#include "tec/plot/legend.hpp"

#include <algorithm>
#include <cmath>

#include "tec/plot/canvas.hpp"
#include "tec/plot/text.hpp"

namespace tec::plot {

double Legend::width(cairo_t* cr) const {
  double w = 0;
  for (const LegendEntry& e : entries) w = std::max(w, measure(cr, display_label(e.label), font).width);
  return swatch() + 0.5 * font + w + 0.8 * font;
}

void Legend::draw(cairo_t* cr, const Box2& b) const {
  cairo_save(cr);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
  cairo_rectangle(cr, b.x, b.y, b.w, b.h);
  cairo_fill(cr);
  const double column_w = b.w / double(columns);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const std::size_t r = i / std::size_t(columns), c = i % std::size_t(columns);
    const double y = b.y + 0.25 * font + (double(r) + 0.5) * row(), x = b.x + 0.4 * font + double(c) * column_w;
    set_color(cr, e.style.color);
    if (e.line) {
      cairo_set_line_width(cr, font / 7);
      set_dash(cr, e.style.dash, font / 8);
      cairo_move_to(cr, x, y);
      cairo_line_to(cr, x + swatch(), y);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    if (e.dot) marker(cr, e.style.marker, x + swatch() / 2, y, 0.28 * font);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, x + swatch() + 0.5 * font, y, display_label(e.label), font, 0, 0.5);
  }
  cairo_restore(cr);
}

std::size_t hits(const Curves& curves, const Box2& b, double pad) {
  std::size_t n = 0;
  const auto in = [&](const Eigen::Vector2d& p) {
    return p.x() >= b.x - pad && p.x() <= b.x + b.w + pad && p.y() >= b.y - pad && p.y() <= b.y + b.h + pad;
  };
  for (const auto& c : curves)
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (in(c[i])) ++n;
      if (i + 1 < c.size()) {
        const Eigen::Vector2d d = c[i + 1] - c[i];
        const int k = int(std::min(4000.0, std::ceil(d.norm() / 0.5)));
        for (int s = 1; s < k; ++s) n += in(c[i] + d * (double(s) / k));
      }
    }
  return n;
}

FigureLayout place_legend(cairo_t* cr, Frame& f, Legend& legend, const std::function<Curves(const Frame&)>& curves,
                          double pad) {
  FigureLayout L;
  L.width_pt = f.W;
  L.height_pt = f.H;
  f.layout(cr);
  L.plot = f.area();
  if (legend.entries.empty()) return L;
  const double w = legend.width(cr), h = legend.height(), inset = 0.4 * f.font;
  const Box2 a = f.area();
  const std::pair<const char*, Box2> corners[] = {
      {"upper right", {a.x + a.w - w - inset, a.y + inset, w, h}},
      {"upper left", {a.x + inset, a.y + inset, w, h}},
      {"lower right", {a.x + a.w - w - inset, a.y + a.h - h - inset, w, h}},
      {"lower left", {a.x + inset, a.y + a.h - h - inset, w, h}}};
  if (w + 2 * inset < a.w && h + 2 * inset < a.h) {
    const Curves drawn = curves(f);
    for (const auto& [name, b] : corners)
      if (hits(drawn, b, pad) == 0) {
        L.legend = b;
        L.legend_place = name;
        return L;
      }
  }
  if (a.w - (w + 0.6 * f.font) >= 0.55 * f.W) {
    f.layout(cr, w + 0.6 * f.font);
    L.plot = f.area();
    L.legend = {f.W - w - 0.3 * f.font, f.top, w, h};
    L.legend_place = "outside right";
    return L;
  }
  legend.columns = int(std::clamp(std::floor((f.W - f.font) / w), 1.0, double(legend.entries.size())));
  const double hb = legend.height();
  f.below = hb + 0.2 * f.font;
  f.layout(cr);
  L.plot = f.area();
  L.legend = {(f.W - w * legend.columns) / 2, f.H - hb - 0.1 * f.font, w * legend.columns, hb};
  L.legend_place = "below";
  return L;
}

}  // namespace tec::plot
