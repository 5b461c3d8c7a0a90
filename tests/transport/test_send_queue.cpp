// The sender queue of the DDS processes (transport/send_queue.hpp): order, newest per key, the
// bound on unkeyed jobs, drain and stop. A gate job holds the sender thread so that what is
// enqueued behind it can be checked before anything of it runs.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <string>
#include <vector>

#include "uavinspect/transport/send_queue.hpp"

namespace uavinspect::runtime {
namespace {

using namespace std::chrono_literals;

struct Log {
  std::mutex m;
  std::vector<std::string> ran;
  SendQueue::Job job(std::string name) {
    return [this, name] {
      std::lock_guard<std::mutex> lock(m);
      ran.push_back(name);
    };
  }
};

// Holds the sender thread inside a job until open() is called.
struct Gate {
  std::promise<void> entered, opened;
  std::shared_future<void> open_future = opened.get_future().share();
  SendQueue::Job job() {
    return [this] {
      entered.set_value();
      open_future.wait();
    };
  }
  void open() { opened.set_value(); }
};

TEST(SendQueue, RunsJobsInTheOrderTheyWereEnqueued) {
  Log log;
  SendQueue q;
  for (int i = 0; i < 5; ++i) q.push(log.job("u" + std::to_string(i)));
  q.push(7, log.job("k7"));
  q.push(log.job("u5"));
  ASSERT_TRUE(q.drain(5s));
  EXPECT_EQ(log.ran, (std::vector<std::string>{"u0", "u1", "u2", "u3", "u4", "k7", "u5"}));
  EXPECT_EQ(q.counters().run, 7);
  EXPECT_EQ(q.pending(), 0u);
}

TEST(SendQueue, AKeyedJobReplacesThePendingOneAndMovesToTheBack) {
  Log log;
  Gate gate;
  SendQueue q;
  q.push(gate.job());
  gate.entered.get_future().wait();  // the sender thread is held: nothing below runs yet
  q.push(1, log.job("state1@k"));
  q.push(9, log.job("clock@k"));
  q.push(2, log.job("state2@k"));
  q.push(1, log.job("state1@k+1"));  // replaces state1@k, now after clock@k
  q.push(9, log.job("clock@k+1"));   // replaces clock@k, now after state1@k+1
  EXPECT_EQ(q.pending(), 3u);
  EXPECT_EQ(q.counters().replaced, 2);
  gate.open();
  ASSERT_TRUE(q.drain(5s));
  // The latest of each key, in the order the latest ones were enqueued: no reader can get the
  // clock of k+1 before the state of k+1.
  EXPECT_EQ(log.ran, (std::vector<std::string>{"state2@k", "state1@k+1", "clock@k+1"}));
}

TEST(SendQueue, UnkeyedJobsAreBoundedByDroppingTheOldest) {
  Log log;
  Gate gate;
  SendQueue q(3);
  q.push(gate.job());
  gate.entered.get_future().wait();
  q.push(5, log.job("k5"));
  for (int i = 0; i < 5; ++i) q.push(log.job("t" + std::to_string(i)));
  EXPECT_EQ(q.pending(), 4u);  // k5 and the newest three unkeyed
  EXPECT_EQ(q.counters().dropped, 2);
  gate.open();
  ASSERT_TRUE(q.drain(5s));
  EXPECT_EQ(log.ran, (std::vector<std::string>{"k5", "t2", "t3", "t4"}));
}

TEST(SendQueue, DrainIsBoundedWhileAJobBlocks) {
  Gate gate;
  SendQueue q;
  q.push(gate.job());
  gate.entered.get_future().wait();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(q.drain(50ms));
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(waited, 0.05);
  EXPECT_GE(q.running_for(), waited);  // the job has run at least as long as drain waited
  gate.open();
  EXPECT_TRUE(q.drain(5s));
  EXPECT_EQ(q.running_for(), 0.0);
}

TEST(SendQueue, StopLetsTheRunningJobFinishAndDropsTheRest) {
  Log log;
  Gate gate;
  SendQueue q;
  q.push(gate.job());
  gate.entered.get_future().wait();
  q.push(log.job("never"));
  std::atomic<bool> stopped{false};
  std::thread stopper([&] {
    q.stop();
    stopped = true;
  });
  std::this_thread::sleep_for(20ms);
  EXPECT_FALSE(stopped.load());  // waits for the running job
  gate.open();
  stopper.join();
  q.push(log.job("after stop"));
  EXPECT_FALSE(q.drain(10ms));
  EXPECT_TRUE(log.ran.empty());
  EXPECT_EQ(q.counters().run, 1);
  q.stop();  // idempotent
}

}  // namespace
}  // namespace uavinspect::runtime
