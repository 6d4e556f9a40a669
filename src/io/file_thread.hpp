// A thread of its own for the work on one output file (results_writer.cpp): tasks run one at a time,
// in the order they were submitted, while the run's thread goes on stepping, so that creating
// results.h5 and writing its blocks (system calls and the kernel's page-cache work: 10 % of the
// reference rig sampled at every step) leave the stepping.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace surge {

class FileThread {
 public:
  // `queuedBytesLimit`: the data the queued tasks may hold (copies of blocks) before submit() waits.
  explicit FileThread(std::size_t queuedBytesLimit);
  // Abandons the tasks not yet started and waits for the one running.
  ~FileThread();
  FileThread(const FileThread&) = delete;
  FileThread& operator=(const FileThread&) = delete;

  // Queues `task`, which holds `bytes` of data until it has run. Waits first while the queue holds
  // more than the limit with it (a task larger than the limit waits for an empty queue). Rethrows
  // the exception of a task that failed; once one failed, the tasks after it are not run.
  void submit(std::function<void()> task, std::size_t bytes);
  // Waits until every submitted task has run; rethrows the exception of the first that failed.
  void finish();
  // Drops the tasks not yet started and waits for the running one; failures are forgotten.
  void abandon();
  // How long submit() and finish() have waited, in s (the run's time lost to the file).
  double waitedSeconds() const { return waitedSeconds_; }

 private:
  struct Task {
    std::function<void()> work;
    std::size_t bytes = 0;
  };
  void loop();
  void rethrowFailure();  // with mutex_ held

  const std::size_t limit_;
  std::mutex mutex_;
  std::condition_variable taskQueued_, taskDone_;
  std::deque<Task> queue_;
  std::size_t queuedBytes_ = 0;  // of the tasks queued and the one running
  bool running_ = false, stopping_ = false;
  std::exception_ptr failure_;
  double waitedSeconds_ = 0.0;  // written by the submitting thread only
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace surge
