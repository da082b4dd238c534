// Kalker's creep coefficients and simplified-theory flexibilities.
//
// Table data: Kalker's Table E.3 of J.J. Kalker, "Three-dimensional elastic bodies in rolling
// contact", Kluwer, 1990, as typed in CONTACT by E.A.H. Vollebregt (Vtech CMCC,
// github.com/eve70a/CONTACT, src/m_hertz.f90 subroutine linrol; Copyright 1979-2023 Vtech CMCC,
// Licensed under the Apache License, Version 2.0), taken from the copy in
// Kalker_creep_coefficients_C11_C22_C23.csv of the project's reference data. a is the semi-axis
// in the rolling direction, b the lateral one.
//
// Flexibilities: Kalker, "A fast algorithm for the simplified theory of rolling contact",
// Vehicle System Dynamics 11 (1982) 1-13; the same formulas, L3 written pi a sqrt(a/b) /
// (4 C23 G), are in CONTACT's simpflex (src/m_hertz.f90). Check: in full adhesion the
// simplified theory gives on the strip at y, with leading edge a(y) =
// a sqrt(1 - y^2/b^2), px = -xi (a(y) - x) / L1 and py = -eta (a(y) - x) / L2
// - phi (a(y)^2 - x^2) / (2 L3). Integrated over the ellipse, Fx = -8 a^2 b xi / (3 L1),
// Fy = -8 a^2 b eta / (3 L2) - pi a^3 b phi / (4 L3); equating these to Kalker's linear theory
// -G a b C11 xi, -G a b C22 eta and -G (a b)^(3/2) C23 phi gives the formulas below.
#include "vehicle_track_dynamics/core/contact/kalker_coefficients.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {
namespace {

// One row of Table E.3: each coefficient at nu = 0, 0.25, 0.5.
struct TableRow {
  std::array<double, 3> c11, c22, c23;
};

constexpr int kRows = 10;
constexpr double kRatioStep = 0.1;  // rows at g = min(a/b, b/a) = 0.1, 0.2, ..., 1.0

// a <= b, row k at a/b = 0.1 (k + 1).
constexpr std::array<TableRow, kRows> kRowsAShorter = {{
    {{2.51, 3.31, 4.85}, {2.51, 2.52, 2.53}, {0.334, 0.473, 0.731}},
    {{2.59, 3.37, 4.81}, {2.59, 2.63, 2.66}, {0.483, 0.603, 0.809}},
    {{2.68, 3.44, 4.80}, {2.68, 2.75, 2.81}, {0.607, 0.715, 0.889}},
    {{2.78, 3.53, 4.82}, {2.78, 2.88, 2.98}, {0.720, 0.823, 0.977}},
    {{2.88, 3.62, 4.83}, {2.88, 3.01, 3.14}, {0.827, 0.929, 1.07}},
    {{2.98, 3.72, 4.91}, {2.98, 3.14, 3.31}, {0.930, 1.03, 1.18}},
    {{3.09, 3.81, 4.97}, {3.09, 3.28, 3.48}, {1.03, 1.14, 1.29}},
    {{3.19, 3.91, 5.05}, {3.19, 3.41, 3.65}, {1.13, 1.25, 1.40}},
    {{3.29, 4.01, 5.12}, {3.29, 3.54, 3.82}, {1.23, 1.36, 1.51}},
    {{3.40, 4.12, 5.20}, {3.40, 3.67, 3.98}, {1.33, 1.47, 1.63}},
}};

// a >= b, row k at b/a = 0.1 (k + 1).
constexpr std::array<TableRow, kRows> kRowsALonger = {{
    {{10.7, 11.7, 12.9}, {10.7, 12.8, 16.0}, {12.2, 14.6, 18.0}},
    {{6.96, 7.78, 8.82}, {6.96, 8.14, 9.79}, {5.72, 6.63, 7.89}},
    {{5.57, 6.34, 7.34}, {5.57, 6.40, 7.51}, {3.79, 4.32, 5.01}},
    {{4.84, 5.57, 6.57}, {4.84, 5.48, 6.31}, {2.88, 3.24, 3.70}},
    {{4.37, 5.10, 6.11}, {4.37, 4.90, 5.56}, {2.35, 2.62, 2.96}},
    {{4.06, 4.78, 5.80}, {4.06, 4.50, 5.04}, {2.01, 2.23, 2.50}},
    {{3.82, 4.54, 5.58}, {3.82, 4.21, 4.67}, {1.76, 1.95, 2.18}},
    {{3.65, 4.36, 5.42}, {3.65, 3.99, 4.39}, {1.58, 1.75, 1.94}},
    {{3.51, 4.22, 5.30}, {3.51, 3.81, 4.16}, {1.44, 1.59, 1.77}},
    {{3.40, 4.12, 5.20}, {3.40, 3.67, 3.98}, {1.33, 1.47, 1.63}},
}};

// A value a rounding away from a range end (a/b formed from two semi-axes) is not an
// extrapolation; it is clamped instead of rejected.
constexpr double kRangeSlack = 1e-9;

double checkedInRange(double value, double low, double high, const char* what) {
  if (value >= low * (1 - kRangeSlack) && value <= high * (1 + kRangeSlack)) {
    return std::min(std::max(value, low), high);
  }
  std::ostringstream message;
  message << "Kalker creep coefficients: " << what << " = " << value
          << " is outside the range of Kalker's Table E.3 [" << low << ", " << high << "]";
  throw ModelError(message.str());
}

// Quadratic through 1/C at nu = 0, 0.25, 0.5 (CONTACT's rule): 1/C is nearly linear in nu
// (C11 ~ 1/(1 - nu) for slender ellipses), so this is closer than interpolating C itself.
double interpolateInPoissonRatio(const std::array<double, 3>& c, double nu) {
  const double w0 = 8 * (nu - 0.25) * (nu - 0.5);
  const double w1 = -16 * nu * (nu - 0.5);
  const double w2 = 8 * nu * (nu - 0.25);
  return 1 / (w0 / c[0] + w1 / c[1] + w2 / c[2]);
}

std::array<double, 3> lerp(const std::array<double, 3>& low, const std::array<double, 3>& high,
                           double weight) {
  return {low[0] + weight * (high[0] - low[0]), low[1] + weight * (high[1] - low[1]),
          low[2] + weight * (high[2] - low[2])};
}

}  // namespace

KalkerCoefficients kalkerCoefficients(double a_over_b, double poisson_ratio) {
  a_over_b = checkedInRange(a_over_b, kKalkerMinAOverB, kKalkerMaxAOverB, "a/b");
  const double nu =
      checkedInRange(poisson_ratio, kKalkerMinPoissonRatio, kKalkerMaxPoissonRatio, "nu");
  const bool a_shorter = a_over_b <= 1;
  const auto& rows = a_shorter ? kRowsAShorter : kRowsALonger;
  const double ratio = a_shorter ? a_over_b : 1 / a_over_b;
  const double position = ratio / kRatioStep - 1;  // 0 at g = 0.1, 9 at g = 1
  const int row = std::min(static_cast<int>(position), kRows - 2);
  const double weight = position - row;
  const TableRow& low = rows[row];
  const TableRow& high = rows[row + 1];
  return {interpolateInPoissonRatio(lerp(low.c11, high.c11, weight), nu),
          interpolateInPoissonRatio(lerp(low.c22, high.c22, weight), nu),
          interpolateInPoissonRatio(lerp(low.c23, high.c23, weight), nu)};
}

Flexibilities kalkerFlexibilities(const ContactEllipse& ellipse, double shear_modulus_pa,
                                  double poisson_ratio) {
  if (!(ellipse.a_m > 0) || !(ellipse.b_m > 0) || !std::isfinite(ellipse.a_m) ||
      !std::isfinite(ellipse.b_m)) {
    std::ostringstream message;
    message << "Kalker flexibilities: contact semi-axes a = " << ellipse.a_m
            << " m, b = " << ellipse.b_m << " m must be positive and finite";
    throw ModelError(message.str());
  }
  if (!(shear_modulus_pa > 0) || !std::isfinite(shear_modulus_pa)) {
    std::ostringstream message;
    message << "Kalker flexibilities: shear modulus G = " << shear_modulus_pa
            << " Pa must be positive and finite";
    throw ModelError(message.str());
  }
  const double a = ellipse.a_m;
  const double b = ellipse.b_m;
  const KalkerCoefficients c = kalkerCoefficients(a / b, poisson_ratio);
  return {8 * a / (3 * c.c11 * shear_modulus_pa), 8 * a / (3 * c.c22 * shear_modulus_pa),
          M_PI * a * a / (4 * shear_modulus_pa * std::sqrt(a * b) * c.c23)};
}

Flexibilities kalkerFlexibilitiesClamped(const ContactEllipse& ellipse, double shear_modulus_pa,
                                         double poisson_ratio, bool* clamped) {
  const double ratio = ellipse.a_m / ellipse.b_m;
  const double limited = std::clamp(ratio, 0.1, 10.0);
  if (clamped != nullptr) *clamped = limited != ratio;
  if (limited == ratio) return kalkerFlexibilities(ellipse, shear_modulus_pa, poisson_ratio);
  // The formulas of kalkerFlexibilities with the coefficients of the table's end.
  const double a = ellipse.a_m;
  const double b = ellipse.b_m;
  const KalkerCoefficients c = kalkerCoefficients(limited, poisson_ratio);
  return {8 * a / (3 * c.c11 * shear_modulus_pa), 8 * a / (3 * c.c22 * shear_modulus_pa),
          M_PI * a * a / (4 * shear_modulus_pa * std::sqrt(a * b) * c.c23)};
}

}  // namespace vtd
