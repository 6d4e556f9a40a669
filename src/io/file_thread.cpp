// The file's own thread: a queue of tasks run in order, bounded by the bytes they hold.
#include "io/file_thread.hpp"

#include <utility>

#include "util/stopwatch.hpp"

namespace surge {

FileThread::FileThread(std::size_t queuedBytesLimit) : limit_(queuedBytesLimit) {
  thread_ = std::thread([this] { loop(); });  // std::system_error when no thread can be had
}

FileThread::~FileThread() {
  abandon();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  taskQueued_.notify_one();
  thread_.join();
}

void FileThread::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    taskQueued_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, and nothing left to run
    Task task = std::move(queue_.front());
    queue_.pop_front();
    running_ = true;
    lock.unlock();
    std::exception_ptr failure;
    try {
      task.work();
    } catch (...) {
      failure = std::current_exception();
    }
    task.work = nullptr;  // whatever it held goes before the bytes are counted free
    lock.lock();
    running_ = false;
    queuedBytes_ -= task.bytes;
    if (failure && !failure_) {
      failure_ = failure;
      for (const Task& dropped : queue_) queuedBytes_ -= dropped.bytes;
      queue_.clear();  // a file that failed once is not written further
    }
    taskDone_.notify_all();
  }
}

void FileThread::rethrowFailure() {
  if (failure_) std::rethrow_exception(failure_);
}

void FileThread::submit(std::function<void()> task, std::size_t bytes) {
  std::unique_lock<std::mutex> lock(mutex_);
  rethrowFailure();
  auto hasRoom = [&] { return failure_ || queuedBytes_ == 0 || queuedBytes_ + bytes <= limit_; };
  if (!hasRoom()) {
    Stopwatch waiting;
    taskDone_.wait(lock, hasRoom);
    waitedSeconds_ += waiting.seconds();
    rethrowFailure();
  }
  queue_.push_back({std::move(task), bytes});
  queuedBytes_ += bytes;
  lock.unlock();
  taskQueued_.notify_one();
}

void FileThread::finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto idle = [&] { return queue_.empty() && !running_; };
  if (!idle()) {
    Stopwatch waiting;
    taskDone_.wait(lock, idle);
    waitedSeconds_ += waiting.seconds();
  }
  rethrowFailure();
}

void FileThread::abandon() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (const Task& dropped : queue_) queuedBytes_ -= dropped.bytes;
  queue_.clear();
  taskDone_.wait(lock, [&] { return !running_; });
  failure_ = nullptr;
}

}  // namespace surge
