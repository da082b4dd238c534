// The tabulated contact geometry against the online search over the wheelset poses of a dynamic
// run; shared by the test and the validation report.
#pragma once

#include "vehicle_track_dynamics/core/contact/contact_table.hpp"

namespace vtd::validation {

struct TableAgreement {
  double worst_position_m = 0.0;  ///< contact points on wheel and rail, any axis
  double worst_gap_m = 0.0;
  double worst_relative_angle = 0.0;  ///< |d angle| / max(|angle|, 0.01 rad)
  double worst_relative_radius = 0.0;
  double table_share = 0.0;  ///< lookups answered without the online fallback
  int lookups = 0;
};

/// Rigid contact from -12 to +12 mm, roll perturbed by -2 to +1.7 mrad, yaw 0 and 2 mrad,
/// wheelset 40 um into the rails, rails displaced (0.2 mm, -0.6 mm) and rolled (-1 mrad).
TableAgreement compareTableWithOnlineSearch(const ContactTable& table);

}  // namespace vtd::validation
