#include "vehicle_track_dynamics/core/contact/hertz_normal_force.hpp"

#include <cmath>

namespace vtd {

double hertzConstant(double nominal_wheel_radius_m) {
  return 3.86e-8 * std::pow(nominal_wheel_radius_m, -0.115);
}

double hertzNormalForce(double compression_m, double hertz_constant) {
  if (compression_m <= 0.0) return 0.0;
  const double ratio = compression_m / hertz_constant;
  return ratio * std::sqrt(ratio);
}

}  // namespace vtd
