// The storage exchange of the double-buffered series blocks (src/io/storage_exchange.hpp), on a real
// file thread whose first task is held back by a gate, as the creation of results.h5 holds back the
// blocks of a large network: the first block needs no wait, the second waits until the first is
// written, a failure of the thread while the run waits hands the storages back, and a block that
// cannot be queued leaves its storage with the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <future>
#include <stdexcept>

#include "io/file_thread.hpp"
#include "io/storage_exchange.hpp"

namespace surge {
namespace {

using namespace std::chrono_literals;

// A task that holds the file's thread until open() is called, then throws when asked to.
class Gate {
 public:
  explicit Gate(bool fails = false) : fails_(fails), opened_(promise_.get_future().share()) {}
  std::function<void()> task() {
    return [opened = opened_, fails = fails_] {
      opened.wait();
      if (fails) throw std::runtime_error("the file could not be made");
    };
  }
  void open() {
    if (!open_) promise_.set_value();
    open_ = true;
  }

 private:
  bool fails_, open_ = false;
  std::promise<void> promise_;
  std::shared_future<void> opened_;
};

// Whether `exchanged` has not returned after a while: it waits (a correct exchange can only make
// this check pass too early, never fail).
bool stillWaiting(std::future<std::shared_ptr<SampleStorage>>& exchanged) {
  return exchanged.wait_for(200ms) == std::future_status::timeout;
}

// A file thread whose first task (the "creation") waits for its gate, and two blocks handed to it
// behind that task: the first exchange, which returns at once, and the second, which runs
// alongside (`next`) and must wait.
struct TwoBlocksBehindTheCreation {
  StorageExchange exchange;  // before the thread, whose tasks hand their storages back to it
  FileThread thread{std::size_t{1} << 20};
  Gate creation;
  std::shared_ptr<SampleStorage> first = std::make_shared<SampleStorage>(), second = std::make_shared<SampleStorage>();
  std::atomic<int> written{0};
  std::function<void()> write = [this] { ++written; };
  std::shared_ptr<SampleStorage> givenForTheSecond;  // what the first exchange returned
  std::future<std::shared_ptr<SampleStorage>> next;

  explicit TwoBlocksBehindTheCreation(bool creationFails) : creation(creationFails) {
    thread.submit(creation.task(), 0);
    givenForTheSecond = exchange.exchange(thread, first, write);
    next = std::async(std::launch::async, [this] { return exchange.exchange(thread, second, write); });
  }
  // A test that stopped early (a failed ASSERT) must not leave the thread and the second exchange
  // waiting for ever: the gate opens, and both end.
  ~TwoBlocksBehindTheCreation() {
    creation.open();
    if (next.valid()) next.wait();
  }
  bool isOneOfThem(const std::shared_ptr<SampleStorage>& storage) const { return storage == first || storage == second; }
};

TEST(StorageExchange, TheSecondBlockWaitsUntilTheFirstIsWritten) {
  TwoBlocksBehindTheCreation blocks(/*creationFails=*/false);
  // The thread held only the first: no storage to give back, the caller makes its second.
  EXPECT_EQ(blocks.givenForTheSecond, nullptr);
  // It holds both now, neither written: the caller waits.
  EXPECT_TRUE(stillWaiting(blocks.next)) << "the run was given a storage the file's thread still holds";
  EXPECT_EQ(blocks.written.load(), 0);
  blocks.creation.open();
  // Once the first block is written, its storage (or the second's, if that block was written too
  // by the time the run woke) is the one to fill next.
  const std::shared_ptr<SampleStorage> given = blocks.next.get();
  EXPECT_TRUE(blocks.isOneOfThem(given));
  EXPECT_GE(blocks.written.load(), 1);
  blocks.thread.finish();
  EXPECT_EQ(blocks.written.load(), 2);
  // Both written: the next exchange gives back a written storage (the other one, or this one if
  // its block was written at once), never null (there are two already).
  EXPECT_TRUE(blocks.isOneOfThem(blocks.exchange.exchange(blocks.thread, given, blocks.write)));
  blocks.thread.finish();
  EXPECT_EQ(blocks.written.load(), 3);
}

TEST(StorageExchange, AFailureWhileTheRunWaitsHandsTheStoragesBack) {
  TwoBlocksBehindTheCreation blocks(/*creationFails=*/true);
  EXPECT_EQ(blocks.givenForTheSecond, nullptr);
  ASSERT_TRUE(stillWaiting(blocks.next));
  blocks.creation.open();  // the creation fails: the two blocks queued behind it are dropped, unwritten
  ASSERT_EQ(blocks.next.wait_for(10s), std::future_status::ready) << "the run was left waiting for a storage";
  const std::shared_ptr<SampleStorage> given = blocks.next.get();
  EXPECT_TRUE(blocks.isOneOfThem(given));
  EXPECT_EQ(blocks.written.load(), 0);
  // The failure surfaces at the next block, whose storage stays the caller's alone.
  const long owners = given.use_count();  // here: `given` and `first` or `second`
  EXPECT_THROW(blocks.exchange.exchange(blocks.thread, given, blocks.write), std::runtime_error);
  EXPECT_EQ(given.use_count(), owners) << "a storage whose block was not queued was kept or handed back";
  EXPECT_THROW(blocks.thread.finish(), std::runtime_error);
}

}  // namespace
}  // namespace surge
