#pragma once
/// @file signals.hpp Signals handled in an ordinary thread (sigwait, never user code in a signal
/// handler), and a wake-up that transport listeners poke so a main loop sleeps until something
/// arrived. No DDS here: every binary uses them.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

namespace uavinspect::runtime {

/// Blocks SIGINT and SIGTERM (and SIGUSR1, used to stop the watcher) in the calling thread and
/// starts a thread that waits for them with sigwait(). Construct it first in main(), before any
/// DDS thread exists, so every thread inherits the mask. On a signal the flag is set and
/// `on_signal` runs in the watcher thread.
class SignalWatcher {
 public:
  explicit SignalWatcher(std::function<void(int)> on_signal);
  ~SignalWatcher();
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;
  /// The signal received, 0 when none.
  [[nodiscard]] int received() const { return received_.load(); }

 private:
  std::function<void(int)> on_signal_;
  std::atomic<int> received_{0};
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

/// How a run stopped by `signal` ended, as summary.json's "ended" says it: "interrupted"
/// (SIGINT), "terminated" (SIGTERM), "signal" otherwise.
const char* ended_by_signal(int signal);

/// A counter with a condition variable: DDS listeners notify(), the main loop waits.
class Wakeup {
 public:
  void notify();
  /// Waits until the counter differs from `seen` or `timeout` passes; updates `seen`.
  void wait(std::uint64_t& seen, std::chrono::microseconds timeout);

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::uint64_t count_ = 0;
};

}  // namespace uavinspect::runtime
