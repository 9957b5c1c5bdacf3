#include "tec/coverage/cover_h5.hpp"

#include <nlohmann/json.hpp>

#include "tec/core/error.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/laplace/laplace.hpp"
#include "tec/laplace/laplace_h5.hpp"
#include "tec/spectral/eigs_h5.hpp"
#include "tec/target/target_h5.hpp"
#include "tec/core/limits.hpp"

namespace tec::coverage {

std::unique_ptr<Loaded> load_problem(const h5::File& f, const h5::File* target) {
  auto L = std::make_unique<Loaded>();
  const Cloud c = io::read_cloud_h5(f);
  L->points = c.points;
  L->normals = c.normals;
  const Eigen::Index n = c.size();
  const laplace::Stored lap = laplace::read_laplacian(f);
  if (lap.M.size() != n) fail(Exit::data, f.name(), "/laplacian/M has " + std::to_string(lap.M.size()) + " values for " + std::to_string(n) + " points");
  spectral::StoredEigs e = spectral::read_eigs(f);
  if (e.vectors.rows() != n) fail(Exit::data, f.name(), "/eigs/vectors has " + std::to_string(e.vectors.rows()) + " rows for " + std::to_string(n) + " points");
  L->phi = e.vectors;
  L->C = lap.C;  // also what the parts an agent slides within come from
  const h5::File& tf = target ? *target : f;
  Eigen::VectorXd p = target::read_target(tf, target ? "make it with tec-target" : "make it with tec-target, or give --target FILE").p;
  if (p.size() != n) fail(Exit::data, tf.name(), "/target/p has " + std::to_string(p.size()) + " values for " + std::to_string(n) + " points");
  if ((p.array() < 0).any() || !(p.sum() > 0)) fail(Exit::data, tf.name(), "/target/p must be non-negative with a positive sum");
  Eigen::VectorXd raw = target::read_target(tf).raw;
  if (tf.has_attr("/target", "reach_left_out") && tf.has_attr("/target", "epsilon_achievable")) {
    L->reach_left_out = tf.attr("/target", "reach_left_out").get<double>();
    L->epsilon_achievable = tf.attr("/target", "epsilon_achievable").get<double>();
  }
  Problem& pr = L->problem;
  pr.points = &L->points;
  pr.normals = &L->normals;
  pr.phi = &L->phi;
  pr.lambda = e.values;
  pr.M = lap.M;
  pr.C = &L->C;
  pr.p = p / p.sum();
  pr.dirt = raw.size() == n && (raw.array() >= 0).all() ? raw : pr.p;
  pr.h = lap.h > 0 ? lap.h : laplace::neighbor_spacing(L->points);  // tec-laplace's h when a file lacks it
  return L;
}

CoverWriter::CoverWriter(h5::File& f, std::size_t agents, std::size_t points, bool snapshots, bool levels, double dt)
    : f_(f),
      agents_(agents),
      dt_(dt),
      t_(f, "/cover/t", {}),
      x_(f, "/cover/x", {agents, 3}),
      v_(f, "/cover/v", {agents, 3}),
      projected_(f, "/cover/projected", {agents, 3}),
      normal_(f, "/cover/normal", {agents, 3}),
      radius_(f, "/cover/fit_radius", {agents}),
      edge_(f, "/cover/edge", {agents}, h5::Store::f4),
      transit_(f, "/cover/transit", {agents}, h5::Store::f4),
      eps_(f, "/cover/epsilon", {}),
      eps_norm_(f, "/cover/epsilon_normalized", {}) {
  if (snapshots) {
    snap_t_ = std::make_unique<h5::Series>(f, "/cover/snapshots/t", std::vector<std::uint64_t>{}, h5::Store::f8, 16);
    snap_c_ = std::make_unique<h5::Series>(f, "/cover/snapshots/c", std::vector<std::uint64_t>{points}, h5::Store::f8, 1);
    snap_u_ = std::make_unique<h5::Series>(f, "/cover/snapshots/u", std::vector<std::uint64_t>{points}, h5::Store::f8, 1);
  }
  if (levels) {
    level_ = std::make_unique<h5::Series>(f, "/cover/scale", std::vector<std::uint64_t>{agents}, h5::Store::f4);
    goal_ = std::make_unique<h5::Series>(f, "/cover/goal", std::vector<std::uint64_t>{agents}, h5::Store::f4);
  }
  row_.resize(agents * 3);
}

void CoverWriter::step(const StepRecord& r, double epsilon0) {
  const double t = double(r.t) * dt_;  // seconds
  t_.append(&t);
  const auto put = [&](h5::Series& s, auto get) {
    for (std::size_t a = 0; a < agents_; ++a) {
      const Eigen::Vector3d v = get((*r.agents)[a]);
      row_[3 * a] = v[0], row_[3 * a + 1] = v[1], row_[3 * a + 2] = v[2];
    }
    s.append(row_.data());
  };
  put(x_, [](const AgentState& a) { return a.x; });
  put(v_, [](const AgentState& a) { return a.v; });
  put(projected_, [](const AgentState& a) { return a.projected; });
  put(normal_, [](const AgentState& a) { return a.normal; });
  for (std::size_t a = 0; a < agents_; ++a) row_[a] = (*r.agents)[a].fit_radius;
  radius_.append(row_.data());
  for (std::size_t a = 0; a < agents_; ++a) row_[a] = double((*r.agents)[a].edge);
  edge_.append(row_.data());
  for (std::size_t a = 0; a < agents_; ++a) row_[a] = (*r.agents)[a].transit ? 1.0 : 0.0;
  transit_.append(row_.data());
  if (level_) {
    for (std::size_t a = 0; a < agents_; ++a) row_[a] = double((*r.agents)[a].level);
    level_->append(row_.data());
    for (std::size_t a = 0; a < agents_; ++a) row_[a] = double((*r.agents)[a].goal);
    goal_->append(row_.data());
  }
  eps_.append(&r.epsilon);
  const double en = epsilon0 > 0 ? r.epsilon / epsilon0 : 0.0;
  eps_norm_.append(&en);
}

void CoverWriter::snapshot(long t, const Eigen::VectorXd& c, const Eigen::VectorXd& u) {
  const double tt = double(t) * dt_;  // seconds
  snap_t_->append(&tt);
  snap_c_->append(c.data());
  snap_u_->append(u.data());
}

void CoverWriter::finish(const Result& r, const nlohmann::json& attrs) {
  for (h5::Series* s : {&t_, &x_, &v_, &projected_, &normal_, &radius_, &edge_, &transit_, &eps_, &eps_norm_}) s->flush();
  for (auto* s : {snap_t_.get(), snap_c_.get(), snap_u_.get(), level_.get(), goal_.get()})
    if (s) s->flush();
  f_.write_vector("/cover/c", r.c);
  f_.write_vector("/cover/u", r.u);
  f_.write_vector("/cover/s", r.s);
  f_.write_vector("/cover/remaining", r.remaining);
  const auto labels = [](const std::vector<std::int32_t>& of) {
    Eigen::VectorXd v(Eigen::Index(of.size()));
    for (std::size_t i = 0; i < of.size(); ++i) v[Eigen::Index(i)] = of[i];
    return v;
  };
  if (!r.part.empty()) f_.write_vector("/cover/part", labels(r.part));
  if (!r.piece.empty()) f_.write_vector("/cover/piece", labels(r.piece));
  for (const auto& [key, value] : attrs.items()) {
    if (value.is_string()) f_.set_attr("/cover", key, value.get<std::string>());
    else if (value.is_number_integer()) f_.set_attr("/cover", key, value.get<std::int64_t>());
    else if (value.is_number()) f_.set_attr("/cover", key, value.get<double>());
    else f_.set_attr("/cover", key, limits::json_text(value));
  }
}

}  // namespace tec::coverage
