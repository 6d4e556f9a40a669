// The storage exchange of the double-buffered series blocks (storage_exchange.hpp).
#include "io/storage_exchange.hpp"

#include <utility>

#include "util/stopwatch.hpp"

namespace surge {

// A storage the file's thread holds until its task is done with it, then hands back, so that a run
// waiting for it never waits for ever. The task's copies share one.
class StorageExchange::Held {
 public:
  Held(StorageExchange& exchange, std::shared_ptr<SampleStorage> storage) : exchange_(exchange), storage_(std::move(storage)) {}
  ~Held() {
    if (!storage_) return;
    std::lock_guard<std::mutex> lock(exchange_.mutex_);
    exchange_.handedBackStorages_.push_back(std::move(storage_));  // room for both reserved: does not throw
    exchange_.handedBack_.notify_one();
  }
  // The task was never queued: the storage stays the caller's, not handed back.
  void keep() { storage_.reset(); }
  Held(const Held&) = delete;
  Held& operator=(const Held&) = delete;

 private:
  StorageExchange& exchange_;
  std::shared_ptr<SampleStorage> storage_;
};

StorageExchange::StorageExchange() { handedBackStorages_.reserve(2); }

std::shared_ptr<SampleStorage> StorageExchange::exchange(FileThread& thread, std::shared_ptr<SampleStorage> storage,
                                                         std::function<void()> write) {
  auto held = std::make_shared<Held>(*this, std::move(storage));
  try {
    // No bytes counted against the thread's limit for copies: the storage is the caller's, not a
    // copy, and there are at most two.
    thread.submit([held, write = std::move(write)] { write(); }, 0);
  } catch (...) {
    held->keep();
    throw;
  }
  held.reset();  // the task's copies hold it now
  std::unique_lock<std::mutex> lock(mutex_);
  ++heldStorages_;
  if (handedBackStorages_.empty() && heldStorages_ == 1) return nullptr;
  if (handedBackStorages_.empty()) {
    Stopwatch waiting;
    handedBack_.wait(lock, [this] { return !handedBackStorages_.empty(); });
    waitedSeconds_ += waiting.seconds();
  }
  std::shared_ptr<SampleStorage> next = std::move(handedBackStorages_.back());
  handedBackStorages_.pop_back();
  --heldStorages_;
  return next;
}

void StorageExchange::release() {
  std::lock_guard<std::mutex> lock(mutex_);
  handedBackStorages_.clear();
}

}  // namespace surge
