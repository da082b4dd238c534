#include "vehicle_track_dynamics/core/contact/hertz_ellipse.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
// Intervals of the table in s = sin(theta / 2). Cubic Hermite on 256 intervals stays within
// 1e-7 of the direct solution (test HertzEllipse.TableMatchesDirectSolution); 12 kB.
constexpr int kIntervals = 256;
// Step in s of the central differences that give the node slopes: far below the node spacing
// (2.6e-3), far above the round-off of the fully converged direct solution.
constexpr double kSlopeStep = 1e-5;

std::string formatted(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

// K, E and K - E, the last without cancellation: E = K (1 - sum 2^(n-1) c_n^2) in the AGM
// method, so K - E = K * sum (Abramowitz and Stegun 17.6).
struct EllipticTerms {
  double first_kind;
  double second_kind;
  double difference;
};

EllipticTerms ellipticTerms(double complementary_modulus) {
  double arithmetic = 1.0;
  double geometric = complementary_modulus;
  double weight = 0.5;
  double sum = weight * (1.0 - complementary_modulus) * (1.0 + complementary_modulus);
  for (int iteration = 0; iteration < 64; ++iteration) {
    const double half_gap = 0.5 * (arithmetic - geometric);
    const double next_arithmetic = 0.5 * (arithmetic + geometric);
    geometric = std::sqrt(arithmetic * geometric);
    arithmetic = next_arithmetic;
    weight *= 2.0;
    sum += weight * half_gap * half_gap;
    // The next gap is half_gap^2 / (4 a): below 1e-20 relative, so a has converged.
    if (half_gap <= 1e-10 * arithmetic) break;
  }
  const double first_kind = kPi / (2.0 * arithmetic);
  return {first_kind, first_kind * (1.0 - sum), first_kind * sum};
}

// sin^2(theta/2) = S / (S + L) for the complementary modulus k' = b/a of the ellipse.
double sinHalfThetaSquared(double complementary_modulus) {
  if (complementary_modulus >= 1.0) return 0.5;
  const EllipticTerms terms = ellipticTerms(complementary_modulus);
  const double eccentricity_squared = (1.0 - complementary_modulus) * (1.0 + complementary_modulus);
  return complementary_modulus * complementary_modulus * terms.difference /
         (eccentricity_squared * terms.second_kind);
}

// Direct solution at s = sin(theta/2) in (0, 1/sqrt 2]: bisection for k', which increases
// monotonically with s, to full double precision, then the closed forms of m, n, delta.
HertzEllipseSolver::Coefficients directCoefficients(double sin_half_theta) {
  const double target = sin_half_theta * sin_half_theta;
  double low = 0.0;
  double high = 1.0;
  if (target < 0.5) {
    for (int iteration = 0; iteration < 200; ++iteration) {
      const double middle = 0.5 * (low + high);
      if (middle <= low || middle >= high) break;
      if (sinHalfThetaSquared(middle) < target) {
        low = middle;
      } else {
        high = middle;
      }
    }
  }
  const double complementary_modulus = high;
  const EllipticTerms terms = ellipticTerms(complementary_modulus);
  const double m =
      std::cbrt(2.0 * terms.second_kind / (kPi * complementary_modulus * complementary_modulus));
  return {m, complementary_modulus * m, 2.0 * terms.first_kind / (kPi * m)};
}

double minimumSinHalfTheta() { return std::sqrt(kMinCurvatureRatio / (1.0 + kMinCurvatureRatio)); }

bool validMaterial(const ElasticMaterial& material) {
  return material.youngs_modulus_pa > 0.0 && std::isfinite(material.youngs_modulus_pa) &&
         material.poisson_ratio > -1.0 && material.poisson_ratio <= 0.5;
}

// Cold path of evaluate(): names every invalid input.
[[noreturn]] void throwInvalidInput(double longitudinal_per_m, double lateral_per_m,
                                    double normal_force_n, const ElasticMaterial& wheel,
                                    const ElasticMaterial& rail) {
  std::string message = "Hertz contact:";
  if (!(normal_force_n >= 0.0 && std::isfinite(normal_force_n))) {
    message += " normal force " + formatted(normal_force_n) + " N is not finite and >= 0;";
  }
  if (!(std::isfinite(longitudinal_per_m) && std::isfinite(lateral_per_m) &&
        std::max(longitudinal_per_m, lateral_per_m) > 0.0)) {
    message += " relative curvatures A = " + formatted(longitudinal_per_m) +
               " 1/m, B = " + formatted(lateral_per_m) +
               " 1/m must be finite with at least one > 0;";
  }
  for (const auto& [name, material] : {std::pair{"wheel", &wheel}, std::pair{"rail", &rail}}) {
    if (!validMaterial(*material)) {
      message +=
          std::string(" ") + name + " material E = " + formatted(material->youngs_modulus_pa) +
          " Pa, nu = " + formatted(material->poisson_ratio) + " needs E > 0 and -1 < nu <= 0.5;";
    }
  }
  message.pop_back();
  throw ModelError(message);
}

}  // namespace

CompleteEllipticIntegrals completeEllipticIntegrals(double complementary_modulus) {
  if (!(complementary_modulus > 0.0 && complementary_modulus <= 1.0)) {
    throw ModelError("elliptic integrals: complementary modulus " +
                     formatted(complementary_modulus) + " is outside (0, 1]");
  }
  const EllipticTerms terms = ellipticTerms(complementary_modulus);
  return {terms.first_kind, terms.second_kind};
}

HertzEllipseSolver::Coefficients hertzCoefficientsDirect(double theta_deg) {
  if (!(theta_deg > 0.0 && theta_deg <= 90.0)) {
    throw ModelError("Hertz coefficients: theta " + formatted(theta_deg) +
                     " deg is outside (0, 90]");
  }
  return directCoefficients(std::sin(0.5 * theta_deg / kDegPerRad));
}

double HertzEllipseSolver::thetaMinDeg() {
  return 2.0 * std::asin(minimumSinHalfTheta()) * kDegPerRad;
}

// The table is uniform in s = sin(theta/2) = sqrt(S / (S + L)), so that evaluate() finds its
// interval with one sqrt instead of an acos, and with no cancellation at either end. It holds
// m s^(2/3), n s^(2/3) and delta_coefficient s^(-2/3): they take out the power-law part of the
// growth of m and n as theta -> 0 (interpolation error 7e-8 instead of 1.4e-6) and make the
// length scale cbrt(Q / S).
HertzEllipseSolver::HertzEllipseSolver()
    : s_min_(minimumSinHalfTheta()),
      s_step_((std::sqrt(0.5) - s_min_) / kIntervals),
      inverse_s_step_(1.0 / s_step_),
      nodes_(kIntervals + 1) {
  const auto scaled = [](double s) {
    const Coefficients value = directCoefficients(s);
    const double factor = std::cbrt(s * s);
    return Coefficients{value.m * factor, value.n * factor, value.delta_coefficient / factor};
  };
  for (int i = 0; i <= kIntervals; ++i) {
    const double s = i == kIntervals ? std::sqrt(0.5) : s_min_ + i * s_step_;
    const Coefficients value = scaled(s);
    const double scale = 0.5 / kSlopeStep;
    Coefficients slope;
    if (i < kIntervals) {
      const Coefficients ahead = scaled(s + kSlopeStep);
      const Coefficients behind = scaled(s - kSlopeStep);
      slope = {scale * (ahead.m - behind.m), scale * (ahead.n - behind.n),
               scale * (ahead.delta_coefficient - behind.delta_coefficient)};
    } else {
      // theta = 90 deg ends the domain: second-order one-sided difference.
      const Coefficients behind = scaled(s - kSlopeStep);
      const Coefficients behind2 = scaled(s - 2.0 * kSlopeStep);
      slope = {scale * (3.0 * value.m - 4.0 * behind.m + behind2.m),
               scale * (3.0 * value.n - 4.0 * behind.n + behind2.n),
               scale * (3.0 * value.delta_coefficient - 4.0 * behind.delta_coefficient +
                        behind2.delta_coefficient)};
    }
    nodes_[i] = {value.m, value.n, value.delta_coefficient,
                 slope.m, slope.n, slope.delta_coefficient};
  }
}

HertzEllipseSolver::Coefficients HertzEllipseSolver::interpolateScaled(
    double sin_half_theta) const {
  // Rounding can put s a few ulp outside the table; the end intervals extrapolate that far.
  const double position = (sin_half_theta - s_min_) * inverse_s_step_;
  const int interval = std::clamp(static_cast<int>(position), 0, kIntervals - 1);
  const double u = position - interval;
  const double u2 = u * u;
  const double one_minus_u2 = (1.0 - u) * (1.0 - u);
  const double w_start = (1.0 + 2.0 * u) * one_minus_u2;
  const double w_start_slope = s_step_ * u * one_minus_u2;
  const double w_end = u2 * (3.0 - 2.0 * u);
  const double w_end_slope = s_step_ * u2 * (u - 1.0);
  const Node& start = nodes_[interval];
  const Node& end = nodes_[interval + 1];
  return {w_start * start.m_scaled + w_start_slope * start.dm_scaled_ds + w_end * end.m_scaled +
              w_end_slope * end.dm_scaled_ds,
          w_start * start.n_scaled + w_start_slope * start.dn_scaled_ds + w_end * end.n_scaled +
              w_end_slope * end.dn_scaled_ds,
          w_start * start.delta_scaled + w_start_slope * start.ddelta_scaled_ds +
              w_end * end.delta_scaled + w_end_slope * end.ddelta_scaled_ds};
}

HertzEllipseSolver::Coefficients HertzEllipseSolver::coefficients(double theta_deg) const {
  if (!(theta_deg >= thetaMinDeg() && theta_deg <= 90.0)) {
    throw ModelError("Hertz coefficients: theta " + formatted(theta_deg) +
                     " deg is outside the table [" + formatted(thetaMinDeg()) + ", 90]");
  }
  const double s = std::sin(0.5 * theta_deg / kDegPerRad);
  const Coefficients scaled = interpolateScaled(s);
  const double factor = std::cbrt(s * s);
  return {scaled.m / factor, scaled.n / factor, scaled.delta_coefficient * factor};
}

HertzContact HertzEllipseSolver::evaluate(const ContactCurvatures& curvatures,
                                          double normal_force_n, const ElasticMaterial& wheel,
                                          const ElasticMaterial& rail) const {
  const double longitudinal =
      0.5 * (curvatures.wheel_longitudinal_per_m + curvatures.rail_longitudinal_per_m);
  const double lateral = 0.5 * (curvatures.wheel_lateral_per_m + curvatures.rail_lateral_per_m);
  const double larger = std::max(longitudinal, lateral);
  if (!(normal_force_n >= 0.0 && std::isfinite(normal_force_n) && std::isfinite(longitudinal) &&
        std::isfinite(lateral) && larger > 0.0 && validMaterial(wheel) && validMaterial(rail))) {
    throwInvalidInput(longitudinal, lateral, normal_force_n, wheel, rail);
  }
  HertzContact contact;
  double smaller = std::min(longitudinal, lateral);
  if (smaller < kMinCurvatureRatio * larger) {
    smaller = kMinCurvatureRatio * larger;
    contact.curvature_clamped = true;
  }
  if (normal_force_n == 0.0) return contact;

  const Coefficients scaled = interpolateScaled(std::sqrt(smaller / (smaller + larger)));
  const double compliance_per_pa =
      (1.0 - wheel.poisson_ratio * wheel.poisson_ratio) / (kPi * wheel.youngs_modulus_pa) +
      (1.0 - rail.poisson_ratio * rail.poisson_ratio) / (kPi * rail.youngs_modulus_pa);
  // m Q^(1/3) (A+B)^(-1/3) = (m s^(2/3)) cbrt(Q / S), since s^2 = S / (A+B).
  const double length_scale_m =
      std::cbrt(0.75 * kPi * normal_force_n * compliance_per_pa / smaller);
  // The larger semi-axis lies along the direction of the smaller relative curvature.
  const double major_m = scaled.m * length_scale_m;
  const double minor_m = scaled.n * length_scale_m;
  const bool longitudinal_is_smaller = longitudinal <= lateral;
  contact.a_m = longitudinal_is_smaller ? major_m : minor_m;
  contact.b_m = longitudinal_is_smaller ? minor_m : major_m;
  contact.peak_pressure_pa = 1.5 * normal_force_n / (kPi * major_m * minor_m);
  // delta_coefficient Q^(2/3) (A+B)^(1/3) = (delta_coefficient s^(-2/3)) cbrt(Q / S)^2 S.
  contact.approach_m = scaled.delta_coefficient * length_scale_m * length_scale_m * smaller;
  contact.stiffness_n_per_m = 1.5 * normal_force_n / contact.approach_m;
  return contact;
}

}  // namespace vtd
