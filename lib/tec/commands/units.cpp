#include "tec/commands/units.hpp"

namespace tec::commands {

double extent(const Points& points) {
  if (points.rows() < 2) return 0.0;
  return (points.colwise().maxCoeff() - points.colwise().minCoeff()).norm();
}

}  // namespace tec::commands
