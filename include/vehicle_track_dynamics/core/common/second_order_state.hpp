// The plain-data state of a second-order subsystem, shared by the subsystems (vehicle, track)
// that own it and the integrators that advance it, so that neither depends on the other.
#pragma once

namespace vtd {

/// State of a second-order subsystem M a + C v + K x = F. Storage is any Eigen dense type.
template <class Storage>
struct SecondOrderState {
  Storage x;       ///< displacements at t_n
  Storage v;       ///< velocities at t_n
  Storage a;       ///< accelerations at t_n
  Storage a_prev;  ///< accelerations at t_{n-1} (Zhai's two-step history)
  long step = 0;   ///< n
  double time_s = 0.0;
};

}  // namespace vtd
