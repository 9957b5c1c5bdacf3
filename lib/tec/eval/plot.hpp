#pragma once
// Figures with Cairo: PNG or SVG by the file's extension, written atomically. Each figure has
// two forms: to a path (written and committed at once), and to an io::AtomicOutput the caller
// commits with the run's other outputs (its path names the format).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tec/io/atomic.hpp"
#include "tec/io/cloud.hpp"

namespace tec::eval {

struct LineSet {
  std::string label;
  std::vector<Eigen::VectorXd> runs;  // one line each, thin
  Eigen::VectorXd mean, std;          // the thick line and its ± band
};
// Metric against time (Fig. 9): x = step × dt.
void plot_metric(const std::string& path, const std::vector<LineSet>& sets, double dt, const std::string& ylabel,
                 const std::string& title);
void plot_metric(io::AtomicOutput& out, const std::vector<LineSet>& sets, double dt, const std::string& ylabel,
                 const std::string& title);

struct Box {
  std::string label;
  std::vector<double> values;
};
// Box plots (Figs. 7–8): box q1–q3, median, whiskers to the farthest values within 1.5 IQR,
// the rest as dots.
void plot_boxes(const std::string& path, const std::vector<Box>& boxes, const std::string& xlabel,
                const std::string& ylabel, const std::string& title);
void plot_boxes(io::AtomicOutput& out, const std::vector<Box>& boxes, const std::string& xlabel,
                const std::string& ylabel, const std::string& title);

struct Render {
  Eigen::Vector3d view = Eigen::Vector3d::Zero();  // looking along; zero: the smallest principal axis
  Eigen::Vector3d up = Eigen::Vector3d::Zero();    // zero: the largest principal axis
  int width = 800, height = 600;
  std::string colormap = "coolwarm";  // coolwarm (blue–grey–red) | viridis | grey-red
  std::string title, label;           // the colour bar's label
};
// The cloud from orthographic view, each point a disk coloured by `value` (painter's order),
// a colour bar, the path (points in order) on top with its start (green) and end (black).
// Returns the view used.
Render render_cloud(const std::string& path, const Points& points, const Eigen::VectorXd& value,
                    const std::vector<Eigen::Vector3d>& trajectory, Render r);
Render render_cloud(io::AtomicOutput& out, const Points& points, const Eigen::VectorXd& value,
                    const std::vector<Eigen::Vector3d>& trajectory, Render r);

// Lines through points (a timing against n_P), each with markers; optional log10 axes.
struct XYLine {
  std::string label;
  std::vector<double> x, y;
};
struct XYAxes {
  std::string xlabel, ylabel, title;
  bool log_x = false, log_y = false;
};
void plot_xy(const std::string& path, const std::vector<XYLine>& lines, const XYAxes& axes);
void plot_xy(io::AtomicOutput& out, const std::vector<XYLine>& lines, const XYAxes& axes);

// The colour of t in [0, 1] for a colormap name (Exit::usage for an unknown one).
Eigen::Vector3d colormap(const std::string& name, double t);

}  // namespace tec::eval
