#include "tec/commands/units.hpp"

#include "tec/core/strings.hpp"

namespace tec::commands {
namespace {

std::string short_number(double v) { return format_significant(v, 3); }

}  // namespace

double extent(const Points& points) {
  if (points.rows() < 2) return 0.0;
  return (points.colwise().maxCoeff() - points.colwise().minCoeff()).norm();
}

std::string scale_warning(const std::string& option, double value, double extent, double share) {
  if (!(extent > 0) || !(value > share * extent)) return "";
  const std::string part = share >= 1 ? "the whole cloud" : share == 0.5 ? "half the cloud" : share == 0.1 ? "a tenth of the cloud"
                                                                                            : short_number(share) + " of the cloud";
  std::string w = option + " " + short_number(value) + " m is more than " + part + " (" + short_number(extent) +
                  " m across); lengths are in metres";
  // Larger than the whole cloud: most likely millimetres.
  if (value > extent) w += ": " + short_number(value) + " mm is " + option + " " + short_number(value / 1000);
  return w;
}

}  // namespace tec::commands
