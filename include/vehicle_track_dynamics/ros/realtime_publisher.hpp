// A publisher that a real-time loop can feed without blocking or allocating, after the pattern
// of realtime_tools' RealtimePublisher (not packaged for Debian 12): the loop try-locks a
// preallocated message, fills it in place and hands it to a thread that publishes it. A sample
// due while the previous one is still being published is skipped: live topics may drop, the
// bag (RecordingQueue) never does.
#pragma once

#include <ros/ros.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace vtd {

template <class Message>
class RealtimePublisher {
 public:
  RealtimePublisher(ros::NodeHandle& node, const std::string& topic, std::uint32_t queue_size)
      : publisher_(node.advertise<Message>(topic, queue_size)),
        thread_(&RealtimePublisher::publishLoop, this) {}

  ~RealtimePublisher() { stop(); }
  RealtimePublisher(const RealtimePublisher&) = delete;
  RealtimePublisher& operator=(const RealtimePublisher&) = delete;

  /// Real-time side: true when the message may be filled (the caller then owns it until
  /// unlockAndPublish()); false when the publisher thread is busy with the previous one.
  bool trylock() {
    if (mutex_.try_lock()) {
      if (!pending_) return true;
      mutex_.unlock();
    }
    skipped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  /// Samples skipped so far because the publisher thread was busy.
  long skipped() const { return skipped_.load(std::memory_order_relaxed); }
  /// The preallocated message; fill it only between a successful trylock() and
  /// unlockAndPublish(), or before the loop starts (to size its arrays once).
  Message& message() { return message_; }
  void unlockAndPublish() {
    pending_ = true;
    mutex_.unlock();
    wake_.notify_one();
  }

  /// Publishes what is pending and joins the thread; idempotent.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_one();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void publishLoop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return pending_ || stopping_; });
      if (pending_) {
        // Published under the lock: the loop's trylock fails meanwhile and skips a sample,
        // which costs less than copying (allocating) every message.
        publisher_.publish(message_);
        pending_ = false;
      }
      if (stopping_) return;
    }
  }

  ros::Publisher publisher_;
  Message message_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool pending_ = false;
  bool stopping_ = false;
  std::atomic<long> skipped_{0};
  std::thread thread_;  // last: starts after the members it uses exist
};

}  // namespace vtd
