// The worker threads and the spin-then-sleep barrier of the stages of a step.
#include "simulation/thread_pool.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace surge {
namespace {

// A few µs to a few tens of µs of polling, depending on the core's pause latency: about the
// imbalance between the blocks of a stage. Longer spinning measured worse on the shared 2-core
// machine (docs/performance.md §Threads): a spinning worker takes the core from the one it waits for
// whenever other processes oversubscribe the cores.
constexpr int kSpinsBeforeSleeping = 1000;

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

}  // namespace

void StageBarrier::arriveAndWait() {
  // The round cannot advance before this arrival, so this is the current round.
  const unsigned round = round_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == participants_) {
    // Last to arrive: every other participant's writes are visible here (release sequence on
    // `arrived_`); publish them, and the reset, with the new round.
    arrived_.store(0, std::memory_order_relaxed);
    round_.fetch_add(1, std::memory_order_acq_rel);
    round_.notify_all();
    return;
  }
  for (int spin = 0; spin < kSpinsBeforeSleeping; ++spin) {
    if (round_.load(std::memory_order_acquire) != round) return;
    relax();
  }
  while (round_.load(std::memory_order_acquire) == round) round_.wait(round, std::memory_order_acquire);
}

ThreadPool::ThreadPool(int workers) : barrier_(workers) {
  threads_.reserve(static_cast<std::size_t>(workers - 1));
  for (int worker = 1; worker < workers; ++worker) threads_.emplace_back(&ThreadPool::serve, this, worker);
}

ThreadPool::~ThreadPool() {
  stopping_ = true;
  barrier_.arriveAndWait();  // releases the workers from their starting barrier; they see stopping_
  for (std::thread& thread : threads_) thread.join();
}

void ThreadPool::run(Task task, void* context) {
  task_ = task;
  context_ = context;
  barrier_.arriveAndWait();  // start
  task(context, 0);
  barrier_.arriveAndWait();  // finish: every worker's writes are visible to the caller
}

void ThreadPool::serve(int worker) {
  for (;;) {
    barrier_.arriveAndWait();
    if (stopping_) return;
    task_(context_, worker);
    barrier_.arriveAndWait();
  }
}

}  // namespace surge
