#include "vehicle_track_dynamics/core/integration/zhai_integrator.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>

namespace vtd {
namespace {

// Amplification matrix of the scheme for x'' = -Omega^2 x - Gamma x' with h = 1, acting on
// (x_{n-1}, v_{n-1}, a_{n-1}, a_{n-2}).
double amplificationRadius(double omega, double gamma) {
  const double psi = ZhaiIntegrator::kPsi;
  const double phi = ZhaiIntegrator::kPhi;
  const double w2 = omega * omega;
  Eigen::Matrix4d amplification;
  // x_n row
  amplification.row(0) << 1.0, 1.0, 0.5 + psi, -psi;
  // v_n row
  amplification.row(1) << 0.0, 1.0, 1.0 + phi, -phi;
  // a_n = -w2 x_n - gamma v_n
  amplification.row(2) = -w2 * amplification.row(0) - gamma * amplification.row(1);
  // a_{n-1}
  amplification.row(3) << 0.0, 0.0, 1.0, 0.0;
  return amplification.eigenvalues().cwiseAbs().maxCoeff();
}

constexpr double kRadiusTolerance = 1e-12;

/// The boundary between `stable` and `unstable` (stable(stable) holds, stable(unstable) does
/// not), by bisection to a relative width of 1e-12; returns the stable end.
template <class IsStable>
double stabilityBoundary(double stable, double unstable, const IsStable& is_stable) {
  for (int i = 0; i < 200 && unstable - stable > 1e-12 * unstable; ++i) {
    const double mid = 0.5 * (stable + unstable);
    (is_stable(mid) ? stable : unstable) = mid;
  }
  return stable;
}

}  // namespace

double ZhaiIntegrator::stabilityLimitOmega() {
  static const double limit = stabilityBoundary(1e-3, 4.0, [](double omega) {
    return amplificationRadius(omega, 0.0) <= 1.0 + kRadiusTolerance;
  });
  return limit;
}

double ZhaiIntegrator::spectralRadius(double omega_dt, double gamma_dt) {
  return amplificationRadius(omega_dt, gamma_dt);
}

double ZhaiIntegrator::stableTimeStep(double omega_rad_per_s, double gamma_per_s) {
  // Bisection on dt between a stable step (omega dt and gamma dt far inside the region) and one
  // beyond the undamped or the pure-damping limit, whichever is smaller.
  const double rate = std::max(omega_rad_per_s, gamma_per_s);
  if (!(rate > 0.0)) return std::numeric_limits<double>::infinity();
  return stabilityBoundary(1e-6 / rate, 4.0 / rate, [&](double dt) {
    return amplificationRadius(omega_rad_per_s * dt, gamma_per_s * dt) <= 1.0 + kRadiusTolerance;
  });
}

double ZhaiIntegrator::stableDampingRate(double omega_rad_per_s, double dt_s) {
  const double omega_dt = omega_rad_per_s * dt_s;
  if (amplificationRadius(omega_dt, 0.0) > 1.0 + kRadiusTolerance) return 0.0;
  // From no damping up to 4, beyond the pure-damping limit gamma dt = 1.
  return stabilityBoundary(0.0, 4.0,
                           [&](double gamma_dt) {
                             return amplificationRadius(omega_dt, gamma_dt) <=
                                    1.0 + kRadiusTolerance;
                           }) /
         dt_s;
}

}  // namespace vtd
