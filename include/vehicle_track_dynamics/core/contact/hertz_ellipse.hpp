// Hertz elliptic contact between wheel and rail: semi-axes, peak pressure, normal approach and
// linearised normal stiffness from the principal curvatures, the normal force and the materials.
// It supplies the contact ellipse that the creep-force model (FASTSIM) needs; the paper's Eq. (22)
// instead lumps the normal law into Zhai's constant G (hertzConstant() in
// hertz_normal_force.hpp), which this module does not replace.
//
// Definitions (Johnson, Contact Mechanics, Sec. 4.2). Relative gap h = A x^2 + B y^2 with
// A = (wheel_longitudinal + rail_longitudinal) / 2 and B = (wheel_lateral + rail_lateral) / 2;
// with S = min(A, B), L = max(A, B): cos(theta) = (L - S) / (L + S). Writing
// Q = 3 pi N (k_wheel + k_rail) / 4 and k_i = (1 - nu_i^2) / (pi E_i):
//   semi-axis along the direction of S (the larger one) = m Q^(1/3) (A + B)^(-1/3)
//   semi-axis along the direction of L                  = n Q^(1/3) (A + B)^(-1/3)
//   approach delta = delta_coefficient Q^(2/3) (A + B)^(1/3),  p0 = 3 N / (2 pi a b).
// With e the eccentricity and k' = sqrt(1 - e^2) = n / m, the complete elliptic integrals K(e),
// E(e) give m^3 = 2 E / (pi k'^2), delta_coefficient = 2 K / (pi m), and
// S / (S + L) = sin^2(theta / 2) = k'^2 (K - E) / (e^2 E).
#pragma once

#include <vector>

namespace vtd {

/// Principal curvatures (1/m) of the two bodies at the contact, positive where the surface is
/// convex (curving away from the other body). x is the rolling direction, y lateral in the
/// contact plane. wheel_longitudinal_per_m is the wheel's curvature in the rolling direction as
/// the caller defines it; wheel_lateral_per_m is the wheel profile curvature (negative where the
/// profile is concave, e.g. at the flange root); rail_longitudinal_per_m is 0 on straight
/// track; rail_lateral_per_m is the rail head profile curvature.
struct ContactCurvatures {
  double wheel_longitudinal_per_m = 0.0;
  double wheel_lateral_per_m = 0.0;
  double rail_longitudinal_per_m = 0.0;
  double rail_lateral_per_m = 0.0;
};

/// Isotropic elastic body; the default is wheel and rail steel.
struct ElasticMaterial {
  double youngs_modulus_pa = 2.1e11;
  double poisson_ratio = 0.3;
};

/// Hertz solution at one contact. All zero for N = 0 (curvature_clamped still reports the
/// geometry).
struct HertzContact {
  double a_m = 0.0;                ///< semi-axis along the rolling direction x
  double b_m = 0.0;                ///< semi-axis along the lateral direction y
  double peak_pressure_pa = 0.0;   ///< p0 = 3 N / (2 pi a b)
  double approach_m = 0.0;         ///< normal approach (compression) delta
  double stiffness_n_per_m = 0.0;  ///< dN/d(delta) = 1.5 N / delta at this load
  /// The smaller relative curvature was raised to kMinCurvatureRatio times the larger one
  /// (conformal or concave-convex contact, outside Hertz theory).
  bool curvature_clamped = false;
};

/// Smallest ratio min(A, B) / max(A, B) evaluated. Below it the contact is treated as
/// conformal and the smaller relative curvature is clamped up to this fraction of the larger.
/// 1e-3 (theta = 3.62 deg, semi-axis ratio 68) leaves real flange contacts unclamped: with a
/// contact angle of 70 deg and a 10 mm flange radius on a 13 mm gauge corner the ratio is about
/// 4e-3.
constexpr double kMinCurvatureRatio = 1e-3;

/// Complete elliptic integrals of the first and second kind, K(e) and E(e).
struct CompleteEllipticIntegrals {
  double first_kind;   ///< K(e)
  double second_kind;  ///< E(e)
};

/// K and E by the arithmetic-geometric mean, for the complementary modulus k' = sqrt(1 - e^2)
/// in (0, 1]. Taking k' (= b/a of the contact ellipse) avoids cancellation as e -> 1.
CompleteEllipticIntegrals completeEllipticIntegrals(double complementary_modulus);

/// Hertz contact by table interpolation: evaluate() allocates nothing and does not iterate.
class HertzEllipseSolver {
 public:
  /// Hertz coefficients at one theta (definitions in the file comment; the reference CSV
  /// Hertz_m_n_vs_theta.csv uses the same ones).
  struct Coefficients {
    double m;
    double n;
    double delta_coefficient;
  };

  /// Tabulates m, n and delta_coefficient with their derivatives, from the elliptic integrals,
  /// for theta from thetaMinDeg() to 90 deg. About 2 ms: build one and share it.
  HertzEllipseSolver();

  /// Hertz solution for the normal force normal_force_n >= 0. Throws ModelError when the force
  /// is negative or not finite, when no relative curvature is positive (no Hertz contact) or
  /// when a material is invalid (E <= 0, nu outside (-1, 0.5]).
  HertzContact evaluate(const ContactCurvatures& curvatures, double normal_force_n,
                        const ElasticMaterial& wheel, const ElasticMaterial& rail) const;

  /// Interpolated coefficients for theta in degrees within [thetaMinDeg(), 90]; throws
  /// ModelError outside it.
  Coefficients coefficients(double theta_deg) const;

  /// Smallest tabulated theta, that of kMinCurvatureRatio (3.62 deg).
  static double thetaMinDeg();

 private:
  // m s^(2/3), n s^(2/3), delta_coefficient s^(-2/3) and their derivatives with respect to
  // s = sin(theta / 2) at one node.
  struct Node {
    double m_scaled, n_scaled, delta_scaled;
    double dm_scaled_ds, dn_scaled_ds, ddelta_scaled_ds;
  };

  // The scaled coefficients of Node by cubic Hermite interpolation.
  Coefficients interpolateScaled(double sin_half_theta) const;

  double s_min_;
  double s_step_;
  double inverse_s_step_;
  std::vector<Node> nodes_;
};

/// The same coefficients solved directly (bisection on the eccentricity, about 60 elliptic
/// integral evaluations): the table's reference, for tests. theta in (0, 90] deg.
HertzEllipseSolver::Coefficients hertzCoefficientsDirect(double theta_deg);

}  // namespace vtd
