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

namespace {

// The footprint the run was made with (its /cover attributes), for recomputing what it covered.
coverage::Options footprint_of(const Run& r) {
  coverage::Options co;
  const std::string fp = r.attrs.value("footprint", std::string("cga"));
  co.footprint = fp == "disk" ? coverage::Footprint::disk : fp == "gaussian" ? coverage::Footprint::gaussian
                 : fp == "rbf"  ? coverage::Footprint::rbf : coverage::Footprint::cga;
  co.falloff = r.attrs.value("falloff", 1.0);
  co.min_neighbors = int(r.attrs.value("min_neighbors", 20.0));
  return co;
}

// A stored run replayed step by step: its coverage rebuilt from the trajectory (as the loop
// made it), the judge's disk coverage beside it, the dirt model, the spectral metric, and the
// motion figures; each step's values go into the series.
class Replay {
 public:
  Replay(const Run& r, const MetricOptions& o)
      : r_(r), o_(o), n_(r.points.rows()), co_(footprint_of(r)), radius_(r.radius()), tree_(r.points), none_(n_, 0),
        ones_(Eigen::VectorXd::Ones(n_)), p_(r.p), dirt_(r.p), field_(none_, ones_, p_, true), judge_(none_, ones_, r.p, true),
        touched_(static_cast<std::size_t>(n_), 0) {
    if (!(radius_ > 0)) fail(Exit::data, r.path, "no agent_radius attribute in /cover");
    judge_r_ = o.judge_radius > 0 ? o.judge_radius : radius_;
    removal_ = r.attrs.value("dirt_removal", 0.0);
    pause_ = long(r.attrs.value("pause", 0.0));
    target_points_ = (r.p.array() > 0).count();
    // The spectral metric: c_k = Σ m_i φ_ik c̃_i / Z, kept as Σ m φ c̃.
    spectral_ = o.spectral && r.phi.cols() > 0;
    if (spectral_) {
      weights_ = (1.0 + r.lambda.array()).pow(-o.sobolev_s).matrix();
      mc_ = Eigen::VectorXd::Zero(r.phi.cols());
      pk_ = r.phi.transpose() * r.M.cwiseProduct(r.p);
    }
    judge_norm_ = r.p.norm() / r.p.sum();  // ‖q‖/Σq for q = p (judge: ε relative to ‖p‖)
  }

  Metrics run() {
    const long T = r_.steps;
    Metrics m;
    for (const std::string& name : series_names()) m.series.values[name] = Eigen::VectorXd::Zero(T);
    for (long t = 0; t < T; ++t) {
      for (std::size_t a = 0; a < r_.agents; ++a) {
        cover(r_.x[std::size_t(t) * r_.agents + a]);
        move(t, a);
      }
      close_step(t, m.series);
    }
    m.max_stored_difference = (m.series.values["epsilon"] - r_.epsilon).cwiseAbs().maxCoeff();
    if (!spectral_) m.series.values.erase("spectral");
    if (removal_ <= 0) m.series.values.erase("dirt");
    scalars(m);
    return m;
  }

 private:
  // An agent at x covers its footprint (as the loop did) and the judge's disk around it.
  void cover(const Eigen::Vector3d& x) {
    const coverage::Touch touch = coverage::touch_at(r_.points, tree_, x, co_, radius_);
    for (std::size_t j = 0; j < touch.idx.size(); ++j) {
      const std::uint32_t i = touch.idx[j];
      const double w = touch.weight[j];
      field_.add(i, w);
      if (spectral_ && w > 0) mc_.noalias() += (r_.M[i] * w) * r_.phi.row(i).transpose();
      if (removal_ > 0) dirt_[i] *= 1 - removal_ * w;
      if (w > 0 && !touched_[i]) {
        touched_[i] = 1;
        untouched_mass_ -= r_.p[i];
        if (r_.p[i] > 0) ++covered_points_;
      }
    }
    tree_.radius(x, judge_r_, near_);
    for (const auto& q : near_) judge_.add(q.first, 1.0);
  }

  // Path, speed, time on target, from the projected points: a speed is a step's length over
  // its time (the stored velocities' units have varied between versions; the path has not).
  void move(long t, std::size_t a) {
    const std::size_t A = r_.agents;
    const Eigen::Vector3d& P = r_.projected[std::size_t(t) * A + a];
    if (t > 0) {
      const double step = (P - r_.projected[std::size_t(t - 1) * A + a]).norm();
      path_ += step;
      peak_ = std::max(peak_, step / r_.dt());
    }
    tree_.knn(P, 1, idx_, d2_);
    if (r_.p[idx_[0]] > 0) on_target_steps_ += 1;
  }

  // The step's values of every series; the closed loop's re-measurement at its pauses.
  void close_step(long t, Series& s) {
    field_.settle();
    judge_.settle();
    s.values["epsilon"][t] = std::sqrt(field_.source_sum()) / field_.target_sum();
    s.values["epsilon_p"][t] = std::sqrt(field_.source_sum()) / field_.target().norm();
    s.values["untouched"][t] = std::max(0.0, untouched_mass_);
    s.values["judge"][t] = std::sqrt(judge_.source_sum()) / judge_.target_sum() / judge_norm_;
    s.values["covered"][t] = target_points_ > 0 ? double(covered_points_) / double(target_points_) : 0.0;
    if (spectral_) s.values["spectral"][t] = (weights_.array() * (mc_ / field_.total() - pk_).array().square()).sum();
    s.values["dirt"][t] = dirt_.sum();
    if (pause_ > 0 && (t + 1) % pause_ == 0 && t + 1 < r_.steps && dirt_.sum() > 0) {
      p_ = dirt_ / dirt_.sum();  // the loop's re-measurement
      field_.reset(p_);
      if (spectral_) {
        mc_.setZero();
        pk_ = r_.phi.transpose() * r_.M.cwiseProduct(p_);
      }
    }
  }

  void scalars(Metrics& m) const {
    const long T = r_.steps;
    const double agent_steps = double(T * long(r_.agents));
    if (o_.goal > 0) {  // the step's time on the plots' axis: t dt
      const auto it = m.series.values.find(o_.goal_metric);
      if (it == m.series.values.end()) fail(Exit::data, r_.path, "has no '" + o_.goal_metric + "' series for the goal");
      const Eigen::VectorXd& g = it->second;
      const bool up = rises(o_.goal_metric);
      double when = -1;
      for (long t = 0; t < T && when < 0; ++t)
        if (up ? g[t] >= o_.goal : g[t] <= o_.goal) when = double(t) * r_.dt();
      m.scalars["time_to_goal_s"] = when;
    }
    m.scalars["path_length_m"] = path_;
    m.scalars["time_on_target_s"] = on_target_steps_ * r_.dt();
    m.scalars["on_target_share"] = on_target_steps_ / agent_steps;
    m.scalars["peak_speed_m_s"] = peak_;
    // path / time: each agent's path over the run's T − 1 steps of dt, on average.
    m.scalars["mean_speed_m_s"] = T > 1 ? path_ / (double(r_.agents) * double(T - 1) * r_.dt()) : 0.0;
    m.scalars["steps"] = double(T);
    // Held in place by an open edge (tec-cover's /cover/edge = 2), as a share of agent-steps;
    // files without the series: the count tec-cover stored, if any.
    if (!r_.edge.empty()) {
      m.scalars["edge_stop_share"] = double(std::count(r_.edge.begin(), r_.edge.end(), 2.0)) / agent_steps;
    } else if (r_.attrs.contains("edge_stops") && r_.attrs["edge_stops"].is_number()) {
      m.scalars["edge_stop_share"] = r_.attrs["edge_stops"].get<double>() / agent_steps;
    }
    for (const auto& [name, v] : m.series.values) m.scalars[name + "_final"] = v[T - 1];
  }

  const Run& r_;
  const MetricOptions& o_;
  const Eigen::Index n_;
  const coverage::Options co_;
  const double radius_;
  double judge_r_ = 0, removal_ = 0, judge_norm_ = 1;
  long pause_ = 0;
  const KdTree tree_;
  // ε needs no basis: the fields project onto zero modes (they keep references: these live on).
  const coverage::RowMatrixXd none_;
  const Eigen::VectorXd ones_;
  Eigen::VectorXd p_, dirt_;
  coverage::CoverageField field_, judge_;
  std::vector<std::uint8_t> touched_;
  double untouched_mass_ = 1.0;
  Eigen::Index target_points_ = 0, covered_points_ = 0;
  bool spectral_ = false;
  Eigen::VectorXd weights_, mc_, pk_;
  double on_target_steps_ = 0, peak_ = 0, path_ = 0;
  std::vector<std::pair<std::uint32_t, double>> near_;
  std::vector<std::uint32_t> idx_;
  std::vector<double> d2_;
};

}  // namespace

Metrics evaluate(const Run& r, const MetricOptions& o) {
  if (r.steps == 0) fail(Exit::data, r.path, "the run has no steps");
  return Replay(r, o).run();
}

}  // namespace tec::eval
