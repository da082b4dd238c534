// Where a run's output samples go (a CSV file, a rosbag, ...). The front ends write every output
// sample to each sink and close each on every exit path; the sinks that need ROS live in the
// ROS layer, so a front end that only holds this interface needs no ROS.
#pragma once

#include "vehicle_track_dynamics/core/coupling/simulation.hpp"

namespace vtd {

class OutputSink {
 public:
  virtual ~OutputSink() = default;

  /// How fast the run goes when a sample is written.
  struct Pace {
    double real_time_factor = 0.0;  ///< simulated over wall-clock time
    double steps_per_second = 0.0;  ///< time steps per wall-clock second
  };
  /// Writes one sample; throws vtd::Error naming the output when it cannot.
  virtual void write(const Simulation& simulation, const SimulationState& state,
                     const Pace& pace) = 0;
  /// Completes the output (flushes, indexes); idempotent. Throws vtd::Error when the data could
  /// not be written.
  virtual void close() = 0;
};

}  // namespace vtd
