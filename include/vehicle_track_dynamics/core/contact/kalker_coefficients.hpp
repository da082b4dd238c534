// Kalker's creep coefficients C11, C22, C23 of the linear theory of rolling contact for an
// elliptic contact (Kalker 1990, Table E.3) and the flexibilities of his simplified theory
// (Kalker 1982) that make FASTSIM reproduce them at vanishing creepage.
#pragma once

namespace vtd {

/// Semi-axes of the elliptic contact patch: a along the rolling (longitudinal, x_c) direction,
/// b lateral (y_c).
struct ContactEllipse {
  double a_m = 0;
  double b_m = 0;
};

/// Dimensionless Kalker coefficients. Linear theory, with c^2 = a b and the creepages and forces
/// of fastsim.hpp: Fx = -G c^2 C11 xi, Fy = -G c^2 (C22 eta + c C23 phi).
struct KalkerCoefficients {
  double c11;  ///< longitudinal
  double c22;  ///< lateral
  double c23;  ///< lateral force from spin (and spin moment from lateral creepage)
};

/// Range of Kalker's Table E.3.
constexpr double kKalkerMinAOverB = 0.1;
constexpr double kKalkerMaxAOverB = 10.0;
constexpr double kKalkerMinPoissonRatio = 0.0;
constexpr double kKalkerMaxPoissonRatio = 0.5;

/// C11, C22, C23 of Kalker's Table E.3 (Kalker 1990), interpolated in a/b and Poisson's ratio:
/// linearly in min(a/b, b/a), the variable the table is tabulated in, and quadratically in nu
/// through the three tabulated columns (0, 0.25, 0.5) on 1/C, the rule of CONTACT's linrol.
/// Throws vtd::ModelError with the value and valid range when out of the table's range
/// (a/b in [0.1, 10], nu in [0, 0.5]).
KalkerCoefficients kalkerCoefficients(double a_over_b, double poisson_ratio);

/// Flexibilities of the simplified theory, m/Pa (m^3/N): surface displacement = L times the
/// traction, one L per creepage (Kalker 1982).
struct Flexibilities {
  double l1;  ///< longitudinal creepage
  double l2;  ///< lateral creepage
  double l3;  ///< spin
};

/// Kalker's flexibilities L1 = 8a/(3 C11 G), L2 = 8a/(3 C22 G),
/// L3 = pi a^2 / (4 G sqrt(a b) C23): with them, the simplified theory in full adhesion gives
/// exactly Kalker's linear Fx, Fy (derivation in kalker_coefficients.cpp). Throws ModelError for
/// a non-positive semi-axis or shear modulus and where kalkerCoefficients() throws.
Flexibilities kalkerFlexibilities(const ContactEllipse& ellipse, double shear_modulus_pa,
                                  double poisson_ratio);

/// Same, but an ellipse more elongated than Kalker's table (a/b outside [0.1, 10], e.g. a
/// flange contact) takes the coefficients of the table's end; the semi-axes stay as they are.
/// Sets *clamped when it did. Used by the dynamic contact model, which must not stop there.
Flexibilities kalkerFlexibilitiesClamped(const ContactEllipse& ellipse, double shear_modulus_pa,
                                         double poisson_ratio, bool* clamped);

}  // namespace vtd
