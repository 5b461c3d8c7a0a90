#pragma once
/// @file send_queue.hpp The writes of a process's step loop, taken off that loop. A DDS write can
/// block: Fast DDS 2.9's shared-memory transport waits up to 1 s for the lock of a reader's port,
/// and a process killed while it held that lock leaves it held until its participant's lease
/// ends (docs/runtime.md, "Killed holding a shared-memory lock"). Every send of a participant
/// then waits in turn, because Fast DDS sends under one participant-wide mutex. A loop that
/// writes itself stops with it: the world could neither integrate, nor apply the failsafe, nor
/// read the launcher's exit reports. With this queue the loop only enqueues; one sender thread
/// writes, in order.
///
/// Newest per key: a keyed job (the state of one UAV, the status, the clock) replaces the one
/// with its key that has not been written yet, and goes to the back of the queue, so the jobs
/// still to write are always the latest of each key in the order those were enqueued (a reader
/// never gets a later clock before an earlier state). Unkeyed jobs (samples that carry events
/// and must not be merged) are kept up to a bound; past it the oldest is dropped and counted.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

namespace uavinspect::runtime {

class SendQueue {
 public:
  using Job = std::function<void()>;
  struct Counters {
    std::int64_t run = 0;       ///< jobs the sender thread ran
    std::int64_t replaced = 0;  ///< keyed jobs replaced by a newer one before they ran
    std::int64_t dropped = 0;   ///< unkeyed jobs dropped at the bound
  };
  /// Starts the sender thread; at most `max_unkeyed` unkeyed jobs wait at any time (>= 1).
  explicit SendQueue(std::size_t max_unkeyed = 256);
  /// stop().
  ~SendQueue();
  SendQueue(const SendQueue&) = delete;
  SendQueue& operator=(const SendQueue&) = delete;

  /// Enqueues `job` under `key`, replacing a job with that key that has not started.
  void push(std::uint64_t key, Job job);
  /// Enqueues `job` without a key.
  void push(Job job);
  /// Waits until every job enqueued so far has run, at most `timeout`; true when it has (false
  /// once stopped).
  bool drain(std::chrono::duration<double> timeout);
  /// Lets the job that is running finish, drops the rest (counted as neither run nor dropped)
  /// and joins the thread. Nothing pushed afterwards runs. Idempotent.
  void stop();
  [[nodiscard]] std::size_t pending() const;
  /// Seconds the job now running has run (0 when none runs): how long a write blocks.
  [[nodiscard]] double running_for() const;
  [[nodiscard]] Counters counters() const;

 private:
  struct Entry {
    std::optional<std::uint64_t> key;
    Job job;
  };
  void run();

  const std::size_t max_unkeyed_;
  mutable std::mutex m_;
  std::condition_variable work_, idle_;
  std::list<Entry> queue_;
  std::map<std::uint64_t, std::list<Entry>::iterator> keyed_;
  std::size_t unkeyed_ = 0;
  bool busy_ = false, stopping_ = false;
  std::chrono::steady_clock::time_point busy_since_;
  Counters counters_;
  std::thread thread_;  ///< last: starts once the rest is built
};

}  // namespace uavinspect::runtime
