#include "tec/plot/series.hpp"

#include <cmath>

namespace tec::plot {
namespace {

const Eigen::Vector3d kPalette[] = {{0.0, 0.447, 0.698}, {0.835, 0.369, 0.0},   {0.0, 0.620, 0.451},
                                    {0.800, 0.475, 0.655}, {0.902, 0.624, 0.0}, {0.337, 0.706, 0.914},
                                    {0.0, 0.0, 0.0},       {0.941, 0.894, 0.259}};
const std::vector<double> kDashes[] = {{}, {4, 2}, {1, 1.6}, {5, 1.6, 1, 1.6}, {8, 2.5}, {2.5, 2.5}};

}  // namespace

Series series(std::size_t g) { return {kPalette[g % 8], kDashes[g % 6], Marker(g % 6)}; }

void marker(cairo_t* cr, Marker m, double x, double y, double r) {
  switch (m) {
    case Marker::circle: cairo_new_sub_path(cr); cairo_arc(cr, x, y, r, 0, 2 * M_PI); cairo_fill(cr); break;
    case Marker::square: cairo_rectangle(cr, x - 0.85 * r, y - 0.85 * r, 1.7 * r, 1.7 * r); cairo_fill(cr); break;
    case Marker::triangle:
      cairo_move_to(cr, x, y - 1.15 * r);
      cairo_line_to(cr, x + r, y + 0.7 * r);
      cairo_line_to(cr, x - r, y + 0.7 * r);
      cairo_close_path(cr);
      cairo_fill(cr);
      break;
    case Marker::diamond:
      cairo_move_to(cr, x, y - 1.2 * r);
      cairo_line_to(cr, x + r, y);
      cairo_line_to(cr, x, y + 1.2 * r);
      cairo_line_to(cr, x - r, y);
      cairo_close_path(cr);
      cairo_fill(cr);
      break;
    case Marker::cross:
    case Marker::plus: {
      const double a = m == Marker::cross ? M_PI / 4 : 0;
      cairo_save(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      for (double k : {0.0, M_PI / 2}) {
        cairo_move_to(cr, x + 1.2 * r * std::cos(a + k), y + 1.2 * r * std::sin(a + k));
        cairo_line_to(cr, x - 1.2 * r * std::cos(a + k), y - 1.2 * r * std::sin(a + k));
      }
      cairo_set_line_width(cr, 0.45 * r);
      cairo_stroke(cr);
      cairo_restore(cr);
      break;
    }
  }
}

}  // namespace tec::plot
