#pragma once
// Figures with Cairo: PNG, PDF or SVG by the file's extension, written atomically. Each figure
// has two forms: to a path (written and committed at once), and to an io::AtomicOutput the
// caller commits with the run's other outputs (its path names the format). Each figure is one
// file beside the toolkit it draws with (canvas, text, ticks, series, frame, legend).
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tec/io/atomic.hpp"
#include "tec/io/cloud.hpp"
#include "tec/plot/style.hpp"

namespace tec::plot {

struct LineSet {
  std::string label;
  std::vector<Eigen::VectorXd> runs;  // one line each, thin
  Eigen::VectorXd mean, std;          // the thick line and its ± band
};
// Metric against time (Fig. 9): x = step × dt.
FigureLayout plot_metric(const std::string& path, const std::vector<LineSet>& sets, double dt, const std::string& ylabel,
                         const std::string& title, const FigureStyle& style = {});
FigureLayout plot_metric(io::AtomicOutput& out, const std::vector<LineSet>& sets, double dt, const std::string& ylabel,
                         const std::string& title, const FigureStyle& style = {});

struct Box {
  std::string label;
  std::vector<double> values;
};
// Box plots (Figs. 7–8): box q1–q3, median, whiskers to the farthest values within 1.5 IQR,
// the rest as dots.
FigureLayout plot_boxes(const std::string& path, const std::vector<Box>& boxes, const std::string& xlabel,
                        const std::string& ylabel, const std::string& title, const FigureStyle& style = {});
FigureLayout plot_boxes(io::AtomicOutput& out, const std::vector<Box>& boxes, const std::string& xlabel,
                        const std::string& ylabel, const std::string& title, const FigureStyle& style = {});

struct Render {
  Eigen::Vector3d view = Eigen::Vector3d::Zero();  // looking along; zero: the smallest principal axis
  Eigen::Vector3d up = Eigen::Vector3d::Zero();    // zero: the largest principal axis
  FigureStyle style{252, 216, 8, 300, true};  // 3.5 × 3 in
  double splat = 1.2;  // disk radius / distance to the 3rd neighbour (bench/render_study.py, docs/benchmarks.md)
  std::string colormap = "coolwarm";  // coolwarm (blue–grey–red) | viridis | grey-red
  std::string title, label;           // the colour bar's label
  double path_width = 1;              // × the default line (font/7 points)
  double path_alpha = 1;              // opacity of the path where it is in front
  bool scale_bar = true;              // a bar of a round length (1, 2 or 5 × 10^k m) at the bottom right
  // The colour bar's range; NaN: the values' own (a constant map spans value to value + 1).
  double value_min = NAN, value_max = NAN;
  // The automatic view (view zero) looks along the direction, of 42 spread over the sphere and the
  // principal axes, from which most of `focus` (the target, say; empty: all points alike) and
  // of the path is in front; up is +z where the view is not vertical, else the most spread axis
  // (bench/render_view_study.py: the rule's choice on development and held-out shapes).
  Eigen::VectorXd focus;
  double visible_focus = 0, visible_path = 0;  // what the view used shows (returned)
};
// --view: "X,Y,Z" (the direction looked along) or "AZ,EL" (degrees: the viewer at azimuth AZ
// about +z from +x and elevation EL above the xy plane, looking at the centre, +z up).
void set_view(Render& r, const std::string& spec);

// The cloud from orthographic view, each point a disk coloured by `value` (painter's order),
// a colour bar, the path (points in order) on top with its start (green) and end (black).
// Returns the view used.
// Several paths (the agents of one run): the first dark, the others in the series' colours.
Render render_cloud(const std::string& path, const Points& points, const Eigen::VectorXd& value,
                    const std::vector<Eigen::Vector3d>& trajectory, Render r);
Render render_cloud(io::AtomicOutput& out, const Points& points, const Eigen::VectorXd& value,
                    const std::vector<std::vector<Eigen::Vector3d>>& paths, Render r);

// Lines through points (a timing against n_P), each with markers; optional log10 axes.
struct XYLine {
  std::string label;
  std::vector<double> x, y;
};
struct XYAxes {
  std::string xlabel, ylabel, title;
  bool log_x = false, log_y = false;
};
FigureLayout plot_xy(const std::string& path, const std::vector<XYLine>& lines, const XYAxes& axes,
                     const FigureStyle& style = {});
FigureLayout plot_xy(io::AtomicOutput& out, const std::vector<XYLine>& lines, const XYAxes& axes,
                     const FigureStyle& style = {});

// The colour of t in [0, 1] for a colormap name (Exit::usage for an unknown one).
Eigen::Vector3d colormap(const std::string& name, double t);

}  // namespace tec::plot
