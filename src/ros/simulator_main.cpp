// rosrun vehicle_track_dynamics simulator _scenario:=FILE [_real_time_factor:=K] ...
// (parameters: docs/ROS.md). Exit codes: 0 scenario ended, 2 bad input, 3 diverged or not
// converged, 4 an output could not be written, 130 stopped by SIGINT/SIGTERM.
#include <csignal>

#include "vehicle_track_dynamics/ros/simulator_node.hpp"

namespace {
std::atomic<bool> g_stop_requested{false};
extern "C" void requestStop(int) { g_stop_requested = true; }
}  // namespace

int main(int argc, char** argv) {
  // Our own handler: roscpp's would shut down ROS before the bag is closed.
  ros::init(argc, argv, "simulator", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, requestStop);
  std::signal(SIGTERM, requestStop);
  const int exit_code = vtd::runSimulatorNode(g_stop_requested);
  ros::shutdown();
  return exit_code;
}
