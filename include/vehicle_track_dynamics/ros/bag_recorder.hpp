// Writes the package's messages to a rosbag with the rosbag C++ API, stamped with simulation
// time. The bag is closed (and so indexed) by close() or the destructor, on every exit path, so
// a run that stops on an error still leaves a bag that `rosbag info` reads.
#pragma once

#include <rosbag/bag.h>

#include <memory>
#include <optional>
#include <string>

#include "vehicle_track_dynamics/core/coupling/output_sink.hpp"
#include "vehicle_track_dynamics/ros/message_conversions.hpp"

namespace vtd {

/// Topic names, shared by the bag writer, the node and the analysis tools.
namespace topics {
constexpr const char* kWheelsets = "wheelsets";
constexpr const char* kContacts = "contacts";
constexpr const char* kVehicle = "vehicle";
constexpr const char* kSolver = "solver";
constexpr const char* kScenario = "scenario";
constexpr const char* kDefaultNamespace = "/vehicle_track";
}  // namespace topics

class BagRecorder final : public OutputSink {
 public:
  struct Options {
    std::string path;
    bool lz4 = false;  ///< LZ4 chunk compression
    std::string topic_namespace = topics::kDefaultNamespace;
    /// Written first, on <namespace>/scenario, marked latched so that `rosbag play` latches it
    /// too; none: the bag holds the four sample topics only.
    std::optional<vehicle_track_dynamics::ScenarioDescription> scenario;
  };

  /// Opens the bag for writing and writes the scenario message; throws vtd::Error naming the
  /// path if it cannot.
  explicit BagRecorder(const Options& options);
  ~BagRecorder() override;
  BagRecorder(const BagRecorder&) = delete;
  BagRecorder& operator=(const BagRecorder&) = delete;

  /// One sample: the four messages at the state's simulation time.
  void write(const Simulation& simulation, const SimulationState& state, const Pace& pace) override;
  /// Writes already converted messages (the node's recording thread).
  void write(const vehicle_track_dynamics::WheelsetStates& wheelsets,
             const vehicle_track_dynamics::WheelRailContacts& contacts,
             const vehicle_track_dynamics::VehicleState& vehicle,
             const vehicle_track_dynamics::SolverStatus& solver);

  /// Closes and indexes the bag; idempotent. Throws OutputError when the bag cannot be
  /// completed: its samples are then recovered by `rosbag reindex`, as the message says.
  void close() override;
  long samples() const { return samples_; }
  const std::string& path() const { return options_.path; }

 private:
  /// Gives the bag up after a failed write or close (see bag_).
  void abandon();

  Options options_;
  // Held by pointer: a Bag whose close failed (a full disk) throws again from its destructor,
  // which would abort the process, so such a Bag is let go instead (close()).
  std::unique_ptr<rosbag::Bag> bag_;
  bool open_ = false;
  long samples_ = 0;
  std::string wheelsets_topic_, contacts_topic_, vehicle_topic_, solver_topic_;
  vehicle_track_dynamics::WheelsetStates wheelsets_;
  vehicle_track_dynamics::WheelRailContacts contacts_;
  vehicle_track_dynamics::VehicleState vehicle_;
  vehicle_track_dynamics::SolverStatus solver_;
};

/// A BagRecorder at `path` as an output sink (LZ4 chunks if `lz4`) that begins with `scenario`,
/// for the front ends that hold sinks only.
std::unique_ptr<OutputSink> openBagSink(const std::string& path, bool lz4,
                                        const ScenarioDescription& scenario);

}  // namespace vtd
