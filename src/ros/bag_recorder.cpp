#include "vehicle_track_dynamics/ros/bag_recorder.hpp"

#include <rosbag/exceptions.h>

#include <boost/make_shared.hpp>
#include <cerrno>
#include <cstring>

#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {
namespace {

const char* const kReindexHint =
    "; the samples written before are in the unindexed bag: `rosbag reindex` recovers them";

}  // namespace

BagRecorder::BagRecorder(const Options& options)
    : options_(options),
      wheelsets_topic_(options.topic_namespace + "/" + topics::kWheelsets),
      contacts_topic_(options.topic_namespace + "/" + topics::kContacts),
      vehicle_topic_(options.topic_namespace + "/" + topics::kVehicle),
      solver_topic_(options.topic_namespace + "/" + topics::kSolver) {
  try {
    bag_ = std::make_unique<rosbag::Bag>();
    bag_->open(options_.path, rosbag::bagmode::Write);
    bag_->setCompression(options_.lz4 ? rosbag::compression::LZ4
                                      : rosbag::compression::Uncompressed);
    if (options_.scenario) {
      // Before every sample (they start at t = 1 / rate > 0); rosbag cannot store time zero.
      // A given connection header replaces rosbag's own, so it carries the type fields too.
      using Message = vehicle_track_dynamics::ScenarioDescription;
      auto header = boost::make_shared<ros::M_string>();
      (*header)["type"] = ros::message_traits::datatype<Message>();
      (*header)["md5sum"] = ros::message_traits::md5sum<Message>();
      (*header)["message_definition"] = ros::message_traits::definition<Message>();
      (*header)["latching"] = "1";
      (*header)["callerid"] = "/vehicle_track_dynamics";
      bag_->write(options_.topic_namespace + "/" + topics::kScenario, ros::TIME_MIN,
                  *options_.scenario, header);
    }
  } catch (const rosbag::BagException& e) {
    throw Error("cannot open bag '" + options_.path + "' for writing: " + e.what());
  }
  open_ = true;
}

BagRecorder::~BagRecorder() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; close() has already been tried.
  }
}

void BagRecorder::write(const Simulation& simulation, const SimulationState& state,
                        const Pace& pace) {
  ros_conversions::toMessage(simulation, state, wheelsets_);
  ros_conversions::toMessage(simulation, state, contacts_);
  ros_conversions::toMessage(simulation, state, vehicle_);
  ros_conversions::toMessage(simulation, state, pace.real_time_factor, pace.steps_per_second,
                             solver_);
  write(wheelsets_, contacts_, vehicle_, solver_);
}

void BagRecorder::write(const vehicle_track_dynamics::WheelsetStates& wheelsets,
                        const vehicle_track_dynamics::WheelRailContacts& contacts,
                        const vehicle_track_dynamics::VehicleState& vehicle,
                        const vehicle_track_dynamics::SolverStatus& solver) {
  if (!open_) throw Error("bag '" + options_.path + "' is closed");
  try {
    // rosbag cannot store time zero; the first sample is at t = 1 / rate > 0.
    bag_->write(wheelsets_topic_, wheelsets.header.stamp, wheelsets);
    bag_->write(contacts_topic_, contacts.header.stamp, contacts);
    bag_->write(vehicle_topic_, vehicle.header.stamp, vehicle);
    bag_->write(solver_topic_, solver.header.stamp, solver);
  } catch (const rosbag::BagException& e) {
    const int error = errno;
    abandon();
    throw OutputError("cannot write bag '" + options_.path + "': " + e.what() + " (" +
                      std::strerror(error) + ")" + kReindexHint);
  }
  ++samples_;
}

void BagRecorder::close() {
  if (!open_) return;
  open_ = false;
  try {
    bag_->close();
  } catch (const rosbag::BagException& e) {
    const int error = errno;
    abandon();
    throw OutputError("cannot close bag '" + options_.path + "': " + e.what() + " (" +
                      std::strerror(error) + ")" + kReindexHint);
  }
}

void BagRecorder::abandon() {
  open_ = false;
  // Its destructor would retry the failed write and throw: the Bag and its file descriptor
  // are let go, once, as the run ends.
  static_cast<void>(bag_.release());
}

std::unique_ptr<OutputSink> openBagSink(const std::string& path, bool lz4,
                                        const ScenarioDescription& scenario) {
  BagRecorder::Options options;
  options.path = path;
  options.lz4 = lz4;
  options.scenario = ros_conversions::toMessage(scenario);
  return std::make_unique<BagRecorder>(options);
}

}  // namespace vtd
