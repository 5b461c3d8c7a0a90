#pragma once
/// @file process.hpp The Fast DDS side of the runtime binaries' plumbing: listeners that only
/// wake the main loop (process/signals.hpp's Wakeup) and queue losses, matched counts, and the
/// checked, retried write.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "uavinspect/dds/participant.hpp"
#include "uavinspect/process/signals.hpp"

namespace uavinspect::runtime {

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

/// Ends the process with `code` (std::_Exit) unless it is destroyed within `timeout`: guards the
/// deletion of a participant, which Fast DDS 2.9 can deadlock (seen in the world at the end of a
/// run with a restarted participant: the main thread in delete_contained_entities() waiting for
/// the timer thread, which waited for a mutex the main thread held). Results and stats are
/// written before, so the process only loses its clean teardown.
class TeardownWatchdog {
 public:
  TeardownWatchdog(std::chrono::duration<double> timeout, int code, std::string who);
  ~TeardownWatchdog();
  TeardownWatchdog(const TeardownWatchdog&) = delete;
  TeardownWatchdog& operator=(const TeardownWatchdog&) = delete;

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread t_;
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

/// `s` seconds (>= 0) as a Fast DDS duration.
eprosima::fastrtps::Duration_t dds_duration(double s);

/// Endpoints matched now (the publication / subscription matched status's current_count). A
/// participant's own writer and reader of one topic match each other and count here. (Fast DDS
/// 2.9 does not implement get_matched_publications() / get_matched_subscriptions().)
std::size_t matched_count(eprosima::fastdds::dds::DataReader* r);
std::size_t matched_count(eprosima::fastdds::dds::DataWriter* w);

/// Writes `sample` and retries while Fast DDS refuses it, for at most `timeout`. Fast DDS 2.9
/// refused writes here with RETCODE_TIMEOUT within 2 ms (well inside max_blocking_time) on a
/// loaded machine; the cause inside Fast DDS was not traced. A write whose result is ignored
/// then silently loses the sample (seen here: one step's position never reached any reader, and
/// a lock-step run left the in-process one). Each refusal is counted in `refused` and logged:
/// the first refusal, then the outcome (accepted after n refusals, or giving up). `what` names
/// the sample in the log. `between` runs between attempts (the agent asserts its liveliness).
/// Returns false when every attempt failed.
bool write_sample(eprosima::fastdds::dds::DataWriter* w, void* sample, const char* what,
                  std::chrono::duration<double> timeout, std::int64_t& refused,
                  const std::function<void()>& between = {});

}  // namespace uavinspect::runtime
