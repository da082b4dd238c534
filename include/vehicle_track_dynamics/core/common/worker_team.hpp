// A fixed team of threads that runs one job in parallel with its caller: the 8 wheels' contact
// of a step spread over solver.threads. The caller's thread is member 0. A job is a function
// pointer with a context, so running one allocates nothing; the threads are made once, in the
// constructor. Between jobs a member spins briefly (a step's other work takes microseconds),
// then sleeps on a condition variable, so an idle or paced simulation does not hold a core.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace vtd {

/// CPUs this process may run on (its affinity mask), at least 1.
int availableCpus();

class WorkerTeam {
 public:
  using Job = void (*)(void* context, int member);

  /// A team of `size` members, the caller included, but no more than the CPUs this process may
  /// run on (availableCpus()): a member without a core of its own only delays the others.
  explicit WorkerTeam(int size);
  ~WorkerTeam();
  WorkerTeam(const WorkerTeam&) = delete;
  WorkerTeam& operator=(const WorkerTeam&) = delete;

  int size() const { return size_; }

  /// Runs job(context, m) for every member m, m = 0 on the calling thread, and returns when all
  /// have returned. Not reentrant: one caller at a time. A job must not throw.
  void run(Job job, void* context);

 private:
  void work(int member);

  int size_;
  std::vector<std::thread> threads_;
  Job job_ = nullptr;
  void* context_ = nullptr;
  std::atomic<std::uint64_t> generation_{0};  ///< incremented once per job
  std::atomic<int> pending_{0};               ///< members other than the caller still running
  std::atomic<int> sleepers_{0};
  std::atomic<bool> stopping_{false};
  std::mutex mutex_;
  std::condition_variable wake_;
};

}  // namespace vtd
