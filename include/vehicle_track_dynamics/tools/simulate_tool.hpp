// Front end of `simulate`, kept out of main() so that tests can drive it.
#pragma once

#include <functional>
#include <memory>
#include <ostream>
#include <string>

#include "vehicle_track_dynamics/core/common/exit_code.hpp"
#include "vehicle_track_dynamics/core/coupling/output_sink.hpp"
#include "vehicle_track_dynamics/core/coupling/scenario_description.hpp"

namespace vtd::tools {

/// The outputs simulate writes through sinks that a front end provides: the bag's needs the ROS
/// layer, which this library does not link (simulate_main.cpp passes openBagSink).
struct SimulateSinks {
  /// Opens the bag at `path` (LZ4 chunks if `lz4`) and writes the run's description at its
  /// start; empty: this build writes no bags.
  std::function<std::unique_ptr<OutputSink>(const std::string& path, bool lz4,
                                            const ScenarioDescription& scenario)>
      open_bag;
};

/// simulate --scenario FILE [--set key=value]... [--bag FILE] [--lz4] [--csv FILE]
///          [--summary FILE] [--quiet]
/// Runs the scenario; writes the outputs asked for; prints the summary JSON to `out` when no
/// --summary file is given and a progress line to `err` unless --quiet. Outputs written so far
/// are flushed and closed on every exit path. Returns an ExitCode (core/common/exit_code.hpp).
int runSimulateTool(int argc, char** argv, std::ostream& out, std::ostream& err,
                    const SimulateSinks& sinks = {});

}  // namespace vtd::tools
