// Lossless bag recording off the physics thread: a bounded ring of preallocated samples (the
// four messages of one instant) between the physics loop and a writer thread that owns the
// BagRecorder. When the disk falls behind and the ring is full, the physics loop waits for a
// free slot instead of dropping: every sample due is in the bag.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "vehicle_track_dynamics/ros/bag_recorder.hpp"

namespace vtd {

/// The messages of one recorded instant.
struct RecordedSample {
  vehicle_track_dynamics::WheelsetStates wheelsets;
  vehicle_track_dynamics::WheelRailContacts contacts;
  vehicle_track_dynamics::VehicleState vehicle;
  vehicle_track_dynamics::SolverStatus solver;
};

class RecordingQueue {
 public:
  /// Opens the bag (throws vtd::Error naming the path) and sizes every slot's arrays from
  /// `prototype` so that filling a slot later does not allocate.
  RecordingQueue(const BagRecorder::Options& options, std::size_t capacity,
                 const Simulation& simulation, const SimulationState& prototype);
  ~RecordingQueue();
  RecordingQueue(const RecordingQueue&) = delete;
  RecordingQueue& operator=(const RecordingQueue&) = delete;

  /// Physics side: the next free slot, waiting while the ring is full. Throws vtd::Error when
  /// the writer has failed (the bag cannot be written).
  RecordedSample& acquire();
  /// Hands the slot returned by acquire() to the writer.
  void commit();

  /// Writes every committed sample, closes (indexes) the bag and joins the writer; rethrows a
  /// writer error. Idempotent.
  void close();

  const std::string& path() const { return path_; }
  /// Samples written to the bag so far.
  long samplesWritten() const { return written_.load(); }
  /// Times the physics loop had to wait for the writer.
  long waits() const { return waits_; }
  /// Physics side: samples committed and not yet written (head_ only moves on this side).
  std::size_t queued() const { return head_ - static_cast<std::size_t>(written_.load()); }
  std::size_t capacity() const { return slots_.size(); }

 private:
  void writeLoop();

  std::unique_ptr<BagRecorder> bag_;
  std::string path_;
  std::vector<RecordedSample> slots_;
  std::mutex mutex_;
  std::condition_variable slot_free_, sample_ready_;
  std::size_t head_ = 0;  // next slot the physics loop fills (total count)
  std::size_t tail_ = 0;  // next slot the writer writes (total count)
  bool closing_ = false;
  std::exception_ptr writer_error_;
  std::atomic<long> written_{0};
  long waits_ = 0;
  bool closed_ = false;
  std::thread writer_;
};

}  // namespace vtd
