// Front end of `simulate`, kept out of main() so that tests can drive it.
#pragma once

#include <ostream>

#include "vehicle_track_dynamics/core/common/exit_code.hpp"

namespace vtd::tools {

/// simulate --scenario FILE [--set key=value]... [--bag FILE] [--lz4] [--csv FILE]
///          [--summary FILE] [--quiet]
/// Runs the scenario; writes the outputs asked for; prints the summary JSON to `out` when no
/// --summary file is given and a progress line to `err` unless --quiet. Outputs written so far
/// are flushed and closed on every exit path. Returns an ExitCode (core/common/exit_code.hpp).
int runSimulateTool(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace vtd::tools
