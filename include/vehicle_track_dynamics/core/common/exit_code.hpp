// The exit codes of every front end (simulate, the simulator and visualizer nodes, the contact
// tool), and the one place that maps an exception to its code, so that the same error ends every
// front end the same way.
#pragma once

#include <exception>

namespace vtd {

enum ExitCode : int {
  kExitOk = 0,
  kExitBadInput = 2,      ///< the input is invalid, or no model or output can be built from it
  kExitFailed = 3,        ///< diverged, not converged or physically unsound
  kExitOutputFailed = 4,  ///< an output could not be written (a full disk); what was written is
                          ///< readable, or recoverable as the message says
  kExitInterrupted = 130,
};

/// Whether an exception came while building the run from its input or while running it.
enum class RunPhase { kSetUp, kRunning };

/// ConfigError: bad input. A RunFailure (DivergenceError, ConvergenceError): failed, whenever
/// it comes. An OutputError: output failed while running. Any other exception (a ModelError, an
/// output that cannot be opened): bad input while setting up, failed while running.
ExitCode exitCodeOf(const std::exception& error, RunPhase phase);

}  // namespace vtd
