// A persistent pool of worker threads for the stages of a step (docs/performance.md §Threads): one
// task runs on every worker at once (fork-join) and may separate its stages with barrier(). Threads
// are created once, with the pool; running a task allocates nothing and creates no thread.
#pragma once

#include <atomic>
#include <thread>
#include <vector>

namespace surge {

// Barrier for a fixed number of participants, reusable round after round. A waiter spins a short
// while (the stages of a step last microseconds, so the others are usually about to arrive), then
// sleeps on the round counter (C++20 atomic wait), so that a worker idle through the serial part of
// a step, or on an oversubscribed machine, does not burn a core.
class StageBarrier {
 public:
  explicit StageBarrier(int participants) : participants_(participants) {}
  void arriveAndWait();

 private:
  const int participants_;
  // On their own cache lines: every arrival writes `arrived_`, every waiter polls `round_`.
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<unsigned> round_{0};
};

class ThreadPool {
 public:
  // A task receives its context and the worker index in [0, workers()). It must not throw: a worker
  // leaving a task early would leave the others waiting at its barriers.
  using Task = void (*)(void* context, int worker) noexcept;

  // `workers` ≥ 1; the calling thread is worker 0, so workers − 1 threads are started.
  explicit ThreadPool(int workers);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int workers() const { return static_cast<int>(threads_.size()) + 1; }
  // Runs task(context, w) on every worker w and returns when all of them have finished.
  void run(Task task, void* context);
  // Inside a task: returns once every worker has reached it (a stage boundary).
  void barrier() { barrier_.arriveAndWait(); }

 private:
  void serve(int worker);

  StageBarrier barrier_;
  // Written by worker 0 before the starting barrier, read by the others after it (the barrier orders them).
  Task task_ = nullptr;
  void* context_ = nullptr;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace surge
