#pragma once
/// @file process.hpp Process plumbing shared by the runtime binaries: signals handled in an
/// ordinary thread (sigwait, never user code in a signal handler), and a wake-up that DDS
/// listeners poke so the main loop sleeps until something arrived.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "uavinspect/dds/participant.hpp"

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

/// A reader listener that only wakes the main loop and queues losses: the publication handles
/// of writers that stopped asserting liveliness or were unmatched. Never throws.
class ReaderEvents : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit ReaderEvents(Wakeup& w) : wake_(w) {}
  void on_data_available(eprosima::fastdds::dds::DataReader*) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus&) override;
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override;
  struct Loss {
    eprosima::fastdds::dds::InstanceHandle_t writer;
    bool unmatched = false;  ///< the writer went away (left, or its participant's lease expired)
  };
  /// Writers lost since the last call.
  std::vector<Loss> take_lost();

 private:
  Wakeup& wake_;
  std::mutex m_;
  std::vector<Loss> lost_;
};

/// Writers' publication-matched events only wake the main loop.
class WriterEvents : public eprosima::fastdds::dds::DataWriterListener {
 public:
  explicit WriterEvents(Wakeup& w) : wake_(w) {}
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus&) override;

 private:
  Wakeup& wake_;
};

/// Endpoints matched now (the publication / subscription matched status's current_count). A
/// participant's own writer and reader of one topic match each other and count here. (Fast DDS
/// 2.9 does not implement get_matched_publications() / get_matched_subscriptions().)
std::size_t matched_count(eprosima::fastdds::dds::DataReader* r);
std::size_t matched_count(eprosima::fastdds::dds::DataWriter* w);

/// Writes `sample` and retries while Fast DDS refuses it, for at most `timeout`. Fast DDS 2.9
/// refused writes here with RETCODE_TIMEOUT within 2 ms (well inside max_blocking_time) on a
/// loaded machine; the cause inside Fast DDS was not traced. A write whose result is ignored
/// then silently loses the sample (seen here: one step's position never reached any reader, and
/// a lock-step run left the in-process one). Each refusal is counted in `refused` and printed
/// to stderr: the first refusal, then the outcome (accepted after n refusals, or giving up).
/// Returns false when every attempt failed.
bool write_sample(eprosima::fastdds::dds::DataWriter* w, void* sample, const char* who,
                  const char* what, std::chrono::duration<double> timeout, std::int64_t& refused);

}  // namespace uavinspect::runtime
