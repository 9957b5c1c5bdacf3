#pragma once
// Geodesic distance by the heat method (Crane, Weischedel, Wardetzky 2013) on the robust
// Laplacian's intrinsic triangulation (Sharp & Crane 2020 do the same on point clouds): heat
// from the sources for a short time t, its gradient normalized per face, and the distance the
// function whose Laplacian is that field's divergence. Two factorizations (M + tC and C), made
// once and reused for every set of sources.
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "tec/geometry/pieces.hpp"
#include "tec/laplace/laplace.hpp"

namespace tec::spectral {
class CholmodFactor;
}

namespace tec::geodesic {

struct Options {
  // t = time_factor × (mean edge length)², Crane et al.'s m; 3 chosen on clouds of a cylinder
  // and a plane (1: 1.4–1.6 % mean relative error at 10k points, 3: 0.7–0.9 %).
  double time_factor = 3;
};

class HeatMethod {
 public:
  // `lap` must have been built with laplace::Options::keep_faces (Exit::internal otherwise).
  HeatMethod(const Points& points, const laplace::Result& lap, const Options& o = {});
  ~HeatMethod();
  HeatMethod(const HeatMethod&) = delete;

  // The distance (m) from the nearest source point, 0 at the sources; +inf on the components
  // of the surface that hold no source, and at points in no triangle.
  Eigen::VectorXd distance(const std::vector<std::uint32_t>& sources) const;
  double t() const { return t_; }
  double factorize_seconds() const { return factorize_s_; }

 private:
  const Points& points_;
  const laplace::Result& lap_;
  double t_ = 0, factorize_s_ = 0;
  Pieces components_;
  std::unique_ptr<spectral::CholmodFactor> heat_, poisson_;
};

}  // namespace tec::geodesic
