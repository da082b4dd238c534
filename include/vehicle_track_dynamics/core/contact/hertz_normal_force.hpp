// Wheel-rail normal force of paper Eq. (22): Hertz's law with Zhai's contact constant.
#pragma once

namespace vtd {

/// Hertz constant G of Eq. (22) for a nominal wheel radius r0: 3.86 r0^-0.115 1e-8 m/N^(2/3).
double hertzConstant(double nominal_wheel_radius_m);

/// Normal force (N) of Eq. (22) for a normal compression (m): (delta / G)^(3/2), zero in
/// lift-off (delta <= 0).
double hertzNormalForce(double compression_m, double hertz_constant);

}  // namespace vtd
