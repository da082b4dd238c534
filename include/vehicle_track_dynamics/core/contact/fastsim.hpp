// Tangential creep forces and spin moment of one wheel-rail contact by FASTSIM, Kalker's
// algorithm for his simplified theory of rolling contact (Kalker, Vehicle System Dynamics 11
// (1982) 1-13), the creep force model of the paper (Sec. 2.3, ref. [21]).
//
// Simplified theory: the surface displacement is L times the traction, one flexibility per
// creepage, so in adhesion the traction grows linearly from the leading edge,
// dp/dx = (xi/L1 - phi y/L3, eta/L2 + phi x/L3); it is bounded by mu times the normal
// pressure, and where the bound is reached it opposes the local slip. The patch
// is cut into lateral_strips strips of equal width; each strip, from its leading edge
// x = a(y) to its trailing edge -a(y), into longitudinal_cells cells of equal length. The
// traction is marched cell centre to cell centre and the forces are the midpoint sums:
//  - adhesion: p += step dp/dx, exact (the rigid slip is linear in x); with strips of the
//    root-mean-square length the linear Fx and Fy are exact on any grid;
//  - onset of slip: the trial traction is scaled onto the bound (Kalker's projection);
//  - continued slip: the direction is turned by the exact solution of its equation over the
//    step (a Moebius map, fastsim.cpp), second order in the cell length where Kalker's
//    projection is first order (SlipUpdate); the converged values agree with a first-order
//    extrapolation of CONTACT's 44- and 220-cell FASTSIM results to 0.1 % (see the study).
// Bounds: parabolic (Kalker's choice, pressure 2N/(pi a b)(1 - x^2/a^2 - y^2/b^2)) or elliptic
// (Hertz, 3N/(2 pi a b) sqrt(...)), scaled by a factor near 1 so that the cells carry exactly
// N: full slip then gives |F| = mu N on any grid (exactly where the tractions are parallel,
// slightly less where spin turns them).
//
// With Kalker's flexibilities the linear regime reproduces Kalker's Fx and Fy exactly
// (kalker_coefficients.hpp); Mz and the nonlinear range are those of the simplified theory,
// not of the exact theory (gap quantified in validation/fastsim_study.hpp). With different L1,
// L2 the traction at full slip points along (xi/L1, eta/L2) rather than along (xi, eta), the
// known limit of the three-flexibility version (CONTACT blends towards one L at large
// creepage; pass such flexibilities to evaluate() if wanted).
#pragma once

#include <vector>

#include "vehicle_track_dynamics/core/contact/kalker_coefficients.hpp"

namespace vtd {

/// Creepages: slip velocity of the WHEEL relative to the RAIL at the contact, divided by the
/// rolling speed V, in the contact frame (x_c rolling direction, y_c lateral in the contact
/// plane, z_c the contact normal, right-handed, pointing from the rail into the wheel).
/// spin = relative angular velocity about z_c / V, in 1/m.
struct Creepages {
  double longitudinal = 0;
  double lateral = 0;
  double spin_per_m = 0;
};

/// Tangential forces (N) and spin moment about z_c (N m) acting ON THE WHEEL from the rail,
/// contact frame. In the linear regime they oppose the creepage: Fx = -G c^2 C11 xi
/// (c^2 = a b), Fy = -G c^2 (C22 eta + c C23 phi), Mz = G c^3 C23 eta - G c^4 C33 phi (Kalker's
/// linear theory; FASTSIM reproduces Fx and Fy, Mz only approximately).
struct CreepForces {
  double longitudinal_n = 0;
  double lateral_n = 0;
  double spin_moment_nm = 0;
};

/// Shape of the traction bound mu p(x, y).
enum class TractionBound {
  kParabolic,  ///< Kalker's FASTSIM: p = 2N/(pi a b) (1 - x^2/a^2 - y^2/b^2)
  kElliptic,   ///< Hertz pressure: p = 3N/(2 pi a b) sqrt(1 - x^2/a^2 - y^2/b^2)
};

/// Update of the traction direction in cells that continue slip.
enum class SlipUpdate {
  kProjection,  ///< Kalker's original: the trial traction scaled onto the bound (first order)
  kMoebius,     ///< exact turn of the direction over the step (second order; fastsim.cpp)
};

/// Grid limits accepted by Fastsim.
constexpr int kFastsimMinCells = 2;
constexpr int kFastsimMaxCells = 400;

/// Discretisation. The defaults are the cheapest grid of the convergence study
/// (validation/fastsim_study.hpp) whose error against a 200 x 200 grid stays within 0.5 % of
/// mu N (forces) and mu N sqrt(a b) (moment) without spin and 1.5 % with spin, for normalised
/// creepages 0.03 to 3 and a/b from 0.5 to 3 (10 x 8: 0.31 % and 1.44 %). The elliptic bound
/// needs 14 x 8 for the same. Cost is linear in the number of cells
/// (benchmark/fastsim_benchmark.cpp).
struct FastsimSettings {
  int longitudinal_cells = 10;  ///< cells per strip, along x_c
  int lateral_strips = 8;       ///< strips across the patch, along y_c
  TractionBound bound = TractionBound::kParabolic;
  SlipUpdate slip_update = SlipUpdate::kMoebius;
};

class Fastsim {
 public:
  /// Validates the grid (kFastsimMinCells to kFastsimMaxCells in each direction; ModelError
  /// otherwise) and precomputes its geometry in coordinates normalised by a and b.
  explicit Fastsim(const FastsimSettings& settings = {});

  /// Creep forces for one contact. normal_force_n >= 0 (0 gives zero forces). No heap
  /// allocation; cost linear in the number of cells. Throws ModelError for a negative or
  /// non-finite normal force or friction coefficient, or a non-positive or non-finite
  /// semi-axis or flexibility.
  CreepForces evaluate(const ContactEllipse& ellipse, double normal_force_n,
                       const Creepages& creepages, double friction_coefficient,
                       const Flexibilities& flexibilities) const;

  /// Same, with Kalker's flexibilities computed from G and nu (kalkerFlexibilities()).
  CreepForces evaluate(const ContactEllipse& ellipse, double normal_force_n,
                       const Creepages& creepages, double friction_coefficient,
                       double shear_modulus_pa, double poisson_ratio) const;

  const FastsimSettings& settings() const { return settings_; }

 private:
  /// Both bounds factor into a strip factor and a function of the position along the strip,
  /// X = x / a(y) in [-1, 1]: g = mu N / (a b) K strip_bound(y) column_bound(X). The marching
  /// constants below therefore are the same for every strip.
  struct Column {
    double bound;                 ///< column_bound at the cell centre
    double inverse_bound;         ///< 1 / bound
    double inverse_previous;      ///< 1 / bound of the previous cell (0 for the first)
    double inverse_mean_quarter;  ///< (1 / previous bound + 1 / bound) / 4 (0 for the first)
    double x;                     ///< X at the cell centre
    double x_mid;                 ///< X in the middle of the step that ends at the centre
  };
  struct Strip {
    double y;            ///< y / b at the strip centre
    double half_length;  ///< a(y) / a, root mean square over the strip
    double bound;        ///< K strip_bound(y), K making the cells carry exactly N
  };
  /// Marches kLanes strips side by side and adds their forces to sum.
  template <int kLanes, bool kMoebius>
  void marchStrips(const Strip* strips, double a, double b, double rate_x_base, double rate_y_base,
                   double spin_rate, double traction_unit, CreepForces& sum) const;

  FastsimSettings settings_;
  std::vector<Column> columns_;
  std::vector<Strip> strips_;
};

}  // namespace vtd
