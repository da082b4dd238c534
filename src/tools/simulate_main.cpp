// simulate: runs a scenario offline (no ROS master) and writes CSV, summary JSON and a bag.
#include <iostream>

#include "vehicle_track_dynamics/ros/bag_recorder.hpp"
#include "vehicle_track_dynamics/tools/simulate_tool.hpp"

int main(int argc, char** argv) {
  return vtd::tools::runSimulateTool(argc, argv, std::cout, std::cerr, {vtd::openBagSink});
}
