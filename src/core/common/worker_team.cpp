#include "vehicle_track_dynamics/core/common/worker_team.hpp"

#include <sched.h>

#include <algorithm>
#include <chrono>

namespace vtd {
namespace {

// How long a member spins for the next job before it sleeps: several steps' worth.
constexpr std::chrono::microseconds kSpinTime{200};

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

int availableCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return 1;
  return std::max(1, CPU_COUNT(&set));
}

WorkerTeam::WorkerTeam(int size) : size_(std::clamp(size, 1, availableCpus())) {
  threads_.reserve(size_ - 1);
  for (int member = 1; member < size_; ++member)
    threads_.emplace_back([this, member] { work(member); });
}

WorkerTeam::~WorkerTeam() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_.store(true);
    generation_.fetch_add(1);
  }
  wake_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

void WorkerTeam::run(Job job, void* context) {
  if (size_ == 1) {
    job(context, 0);
    return;
  }
  job_ = job;
  context_ = context;
  pending_.store(size_ - 1, std::memory_order_relaxed);
  // Sequentially consistent: either a member about to sleep sees the new generation, or this
  // thread sees it counted among the sleepers and wakes it (it holds the mutex from its count to
  // its wait).
  generation_.fetch_add(1);
  if (sleepers_.load() > 0) {
    { std::lock_guard<std::mutex> lock(mutex_); }
    wake_.notify_all();
  }
  job(context, 0);
  // Yielding now and then lets a member that shares this core (fewer cores than members, or a
  // busy machine) run and finish.
  for (int spins = 1; pending_.load(std::memory_order_acquire) != 0; ++spins) {
    relax();
    if (spins % 256 == 0) std::this_thread::yield();
  }
}

void WorkerTeam::work(int member) {
  std::uint64_t seen = 0;
  for (;;) {
    const auto spin_until = std::chrono::steady_clock::now() + kSpinTime;
    int spins = 0;
    while (generation_.load(std::memory_order_acquire) == seen) {
      relax();
      if (++spins % 1024 != 0) continue;
      std::this_thread::yield();
      if (std::chrono::steady_clock::now() > spin_until) {
        std::unique_lock<std::mutex> lock(mutex_);
        sleepers_.fetch_add(1);
        wake_.wait(lock, [&] { return generation_.load() != seen; });
        sleepers_.fetch_sub(1);
        break;
      }
    }
    seen = generation_.load(std::memory_order_acquire);
    if (stopping_.load()) return;
    job_(context_, member);
    pending_.fetch_sub(1, std::memory_order_release);
  }
}

}  // namespace vtd
