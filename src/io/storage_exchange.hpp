// The recorder's blocks of series written on the file's thread from their own storage while the run
// fills another (double buffering, RecordingSink::takeSamples): which storage the run fills next,
// and the wait when the thread still holds both.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "io/file_thread.hpp"
#include "surge/recording_sink.hpp"

namespace surge {

class StorageExchange {
 public:
  StorageExchange();
  // Queues `write` on `thread`, which holds `storage` until its task is done with it: run (written,
  // or failed: the failure surfaces at the next submit or finish of the thread) or dropped unrun
  // after an earlier failure. Returns the storage to fill next: one the thread is done with; null
  // when the thread holds no other (the caller makes its second); else it waits for the thread to
  // be done with the other one. So at most two storages exist. When the task cannot be queued (the
  // thread failed before, or no memory), throws, and `storage` stays the caller's alone.
  std::shared_ptr<SampleStorage> exchange(FileThread& thread, std::shared_ptr<SampleStorage> storage,
                                          std::function<void()> write);
  // How long exchange() has waited, in s.
  double waitedSeconds() const { return waitedSeconds_; }
  // Drops the storages handed back (the run is over).
  void release();

 private:
  class Held;
  std::mutex mutex_;
  std::condition_variable handedBack_;
  std::vector<std::shared_ptr<SampleStorage>> handedBackStorages_;  // guarded by mutex_
  std::size_t heldStorages_ = 0;  // handed back or not; only the exchanging thread counts them
  double waitedSeconds_ = 0.0;    // written by the exchanging thread only
};

}  // namespace surge
