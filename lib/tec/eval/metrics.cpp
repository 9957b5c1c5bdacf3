#include "tec/eval/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "tec/core/error.hpp"
#include "tec/coverage/field.hpp"
#include "tec/geometry/kdtree.hpp"

namespace tec::eval {

const std::vector<std::string>& series_names() {
  static const std::vector<std::string> names = {"epsilon", "epsilon_p", "untouched", "judge", "covered", "spectral", "dirt"};
  return names;
}

bool rises(const std::string& series) { return series == "covered"; }

Metrics evaluate(const Run& r, const MetricOptions& o) {
  const Eigen::Index n = r.points.rows();
  const long T = r.steps;
  const std::size_t A = r.agents;
  if (T == 0) fail(Exit::data, r.path, "the run has no steps");
  coverage::Options co;
  const std::string fp = r.attrs.value("footprint", std::string("cga"));
  co.footprint = fp == "disk" ? coverage::Footprint::disk : fp == "gaussian" ? coverage::Footprint::gaussian
                 : fp == "rbf"  ? coverage::Footprint::rbf : coverage::Footprint::cga;
  co.falloff = r.attrs.value("falloff", 1.0);
  co.min_neighbors = int(r.attrs.value("min_neighbors", 20.0));
  const double radius = r.radius();
  if (!(radius > 0)) fail(Exit::data, r.path, "no agent_radius attribute in /cover");
  const double judge_r = o.judge_radius > 0 ? o.judge_radius : radius;
  const double removal = r.attrs.value("dirt_removal", 0.0);
  const long pause = long(r.attrs.value("pause", 0.0));
  const KdTree tree(r.points);
  // ε needs no basis: the fields project onto zero modes. (They keep references: these live on.)
  const coverage::RowMatrixXd none(n, 0);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  Eigen::VectorXd p = r.p, dirt = r.p;
  coverage::CoverageField field(none, ones, p, true);
  coverage::CoverageField judge(none, ones, r.p, true);
  std::vector<std::uint8_t> touched(static_cast<std::size_t>(n), 0);
  double untouched_mass = 1.0;
  Eigen::Index target_points = (r.p.array() > 0).count(), covered_points = 0;
  // The spectral metric: c_k = Σ m_i φ_ik c̃_i / Z, kept as Σ m φ c̃.
  const bool spectral = o.spectral && r.phi.cols() > 0;
  Eigen::VectorXd weights, mc, pk;
  if (spectral) {
    weights = (1.0 + r.lambda.array()).pow(-o.sobolev_s).matrix();
    mc = Eigen::VectorXd::Zero(r.phi.cols());
    pk = r.phi.transpose() * r.M.cwiseProduct(r.p);
  }
  Metrics m;
  for (const std::string& name : series_names()) m.series.values[name] = Eigen::VectorXd::Zero(T);
  auto& eps = m.series.values["epsilon"];
  auto& eps_p = m.series.values["epsilon_p"];
  auto& untouched = m.series.values["untouched"];
  auto& judged = m.series.values["judge"];
  auto& covered = m.series.values["covered"];
  auto& spec = m.series.values["spectral"];
  auto& dirt_s = m.series.values["dirt"];
  double judge_norm = r.p.norm() / r.p.sum();  // ‖q‖/Σq for q = p (judge: ε relative to ‖p‖)
  std::vector<std::pair<std::uint32_t, double>> near;
  double on_target_steps = 0, peak = 0, speed_sum = 0, path = 0;
  for (long t = 0; t < T; ++t) {
    for (std::size_t a = 0; a < A; ++a) {
      const Eigen::Vector3d& x = r.x[std::size_t(t) * A + a];
      const coverage::Touch touch = coverage::touch_at(r.points, tree, x, co, radius);
      for (std::size_t j = 0; j < touch.idx.size(); ++j) {
        const std::uint32_t i = touch.idx[j];
        const double w = touch.weight[j];
        field.add(i, w);
        if (spectral && w > 0) mc.noalias() += (r.M[i] * w) * r.phi.row(i).transpose();
        if (removal > 0) dirt[i] *= 1 - removal * w;
        if (w > 0 && !touched[i]) {
          touched[i] = 1;
          untouched_mass -= r.p[i];
          if (r.p[i] > 0) ++covered_points;
        }
      }
      tree.radius(x, judge_r, near);
      for (const auto& q : near) judge.add(q.first, 1.0);
      // Path, speed, time on target, from the projected points and velocities.
      const Eigen::Vector3d& P = r.projected[std::size_t(t) * A + a];
      if (t > 0) path += (P - r.projected[std::size_t(t - 1) * A + a]).norm();
      const double speed = r.v[std::size_t(t) * A + a].norm() / r.dt();
      peak = std::max(peak, speed);
      speed_sum += speed;
      std::vector<std::uint32_t> idx;
      std::vector<double> d2;
      tree.knn(P, 1, idx, d2);
      if (r.p[idx[0]] > 0) on_target_steps += 1;
    }
    field.settle();
    judge.settle();
    eps[t] = std::sqrt(field.source_sum()) / field.target_sum();
    eps_p[t] = std::sqrt(field.source_sum()) / field.target().norm();
    untouched[t] = std::max(0.0, untouched_mass);
    judged[t] = std::sqrt(judge.source_sum()) / judge.target_sum() / judge_norm;
    covered[t] = target_points > 0 ? double(covered_points) / double(target_points) : 0.0;
    if (spectral) spec[t] = (weights.array() * (mc / field.total() - pk).array().square()).sum();
    dirt_s[t] = dirt.sum();
    if (pause > 0 && (t + 1) % pause == 0 && t + 1 < T && dirt.sum() > 0) {
      p = dirt / dirt.sum();  // the loop's re-measurement
      field.reset(p);
      if (spectral) {
        mc.setZero();
        pk = r.phi.transpose() * r.M.cwiseProduct(p);
      }
    }
  }
  m.max_stored_difference = (eps - r.epsilon).cwiseAbs().maxCoeff();
  if (!spectral) m.series.values.erase("spectral");
  if (removal <= 0) m.series.values.erase("dirt");
  if (o.goal > 0) {  // the step's time on the plots' axis: t dt
    const auto it = m.series.values.find(o.goal_metric);
    if (it == m.series.values.end()) fail(Exit::data, r.path, "has no '" + o.goal_metric + "' series for the goal");
    const Eigen::VectorXd& g = it->second;
    const bool up = rises(o.goal_metric);
    double when = -1;
    for (long t = 0; t < T && when < 0; ++t)
      if (up ? g[t] >= o.goal : g[t] <= o.goal) when = double(t) * r.dt();
    m.scalars["time_to_goal_s"] = when;
  }
  m.scalars["path_length_m"] = path;
  m.scalars["time_on_target_s"] = on_target_steps * r.dt();
  m.scalars["on_target_share"] = on_target_steps / double(T * long(A));
  m.scalars["peak_speed_m_s"] = peak;
  m.scalars["mean_speed_m_s"] = speed_sum / double(T * long(A));
  m.scalars["steps"] = double(T);
  // Held in place by an open edge (tec-cover's /cover/edge = 2), as a share of agent-steps;
  // files without the series: the count tec-cover stored, if any.
  if (!r.edge.empty()) {
    m.scalars["edge_stop_share"] = double(std::count(r.edge.begin(), r.edge.end(), 2.0)) / double(T * long(A));
  } else if (r.attrs.contains("edge_stops") && r.attrs["edge_stops"].is_number()) {
    m.scalars["edge_stop_share"] = r.attrs["edge_stops"].get<double>() / double(T * long(A));
  }
  for (const auto& [name, v] : m.series.values) m.scalars[name + "_final"] = v[T - 1];
  return m;
}

}  // namespace tec::eval
