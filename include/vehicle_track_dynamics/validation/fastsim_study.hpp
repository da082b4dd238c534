// Grid convergence study of FASTSIM that justifies the default grid and traction bound, and
// the comparison with CONTACT's FASTSIM test vector and exact-theory result, for the
// validation report; the computation takes a fraction of a second.
#pragma once

#include <string>

#include "vehicle_track_dynamics/core/contact/fastsim.hpp"

namespace vtd::validation {

/// Largest error of one grid against the 200 x 200 reference (same bound, Moebius update) over
/// the study cases: four ellipses (a/b = 0.5, 1.27, 2, 3.03), normalised creepage levels
/// u = 0.03, 0.1, 0.3, 1, 3 (u = 1 is the creepage at which Kalker's linear force reaches
/// mu N), three creepage mixes without spin and three with spin. Forces as fractions of mu N
/// (vector difference), moments of mu N sqrt(a b).
struct FastsimGridError {
  double force_without_spin = 0;
  double moment_without_spin = 0;
  double force_with_spin = 0;
  double moment_with_spin = 0;
};

FastsimGridError fastsimGridError(const FastsimSettings& settings);

/// Markdown section (### heading, text, tables): the convergence study, the CONTACT test
/// vector comparison and the gap to the exact theory.
std::string fastsimConvergenceMarkdown();

}  // namespace vtd::validation
