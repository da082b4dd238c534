#include "vehicle_track_dynamics/ros/recording_queue.hpp"

#include <algorithm>

#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {

RecordingQueue::RecordingQueue(const BagRecorder::Options& options, std::size_t capacity,
                               const Simulation& simulation, const SimulationState& prototype)
    : bag_(std::make_unique<BagRecorder>(options)),
      path_(options.path),
      slots_(std::max<std::size_t>(capacity, 2)) {
  for (RecordedSample& slot : slots_) {
    ros_conversions::toMessage(simulation, prototype, slot.wheelsets);
    ros_conversions::toMessage(simulation, prototype, slot.contacts);
    ros_conversions::toMessage(simulation, prototype, slot.vehicle);
    ros_conversions::toMessage(simulation, prototype, 0.0, 0.0, slot.solver);
  }
  writer_ = std::thread(&RecordingQueue::writeLoop, this);
}

RecordingQueue::~RecordingQueue() {
  try {
    close();
  } catch (...) {
    // Reported by the explicit close() on the normal paths; a destructor must not throw.
  }
}

RecordedSample& RecordingQueue::acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (head_ - tail_ >= slots_.size() && !writer_error_) {
    ++waits_;
    slot_free_.wait(lock, [this] { return head_ - tail_ < slots_.size() || writer_error_; });
  }
  if (writer_error_) std::rethrow_exception(writer_error_);
  return slots_[head_ % slots_.size()];
}

void RecordingQueue::commit() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++head_;
  }
  sample_ready_.notify_one();
}

void RecordingQueue::writeLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    sample_ready_.wait(lock, [this] { return tail_ != head_ || closing_; });
    if (tail_ == head_) return;  // closing and drained
    RecordedSample& sample = slots_[tail_ % slots_.size()];
    lock.unlock();  // the slot is the writer's until tail_ moves on
    try {
      bag_->write(sample.wheelsets, sample.contacts, sample.vehicle, sample.solver);
    } catch (...) {
      lock.lock();
      writer_error_ = std::current_exception();
      slot_free_.notify_all();
      return;
    }
    ++written_;
    lock.lock();
    ++tail_;
    slot_free_.notify_one();
  }
}

void RecordingQueue::close() {
  if (closed_) return;
  closed_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  sample_ready_.notify_one();
  if (writer_.joinable()) writer_.join();
  bag_->close();
  if (writer_error_) std::rethrow_exception(writer_error_);
}

}  // namespace vtd
