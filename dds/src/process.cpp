#include "uavinspect/dds/process.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>

namespace uavinspect::runtime {

namespace dds = eprosima::fastdds::dds;

TeardownWatchdog::TeardownWatchdog(std::chrono::duration<double> timeout, int code, std::string who)
    : t_([this, timeout, code, who = std::move(who)] {
        std::unique_lock<std::mutex> lock(m_);
        if (cv_.wait_for(lock, timeout, [this] { return done_; })) return;
        spdlog::error(
            "{}: the DDS teardown did not finish within {:.0f} s (a Fast DDS deadlock); "
            "exiting with code {}",
            who, timeout.count(), code);
        spdlog::default_logger()->flush();
        std::fflush(nullptr);
        std::_Exit(code);
      }) {}

TeardownWatchdog::~TeardownWatchdog() {
  {
    std::lock_guard<std::mutex> lock(m_);
    done_ = true;
  }
  cv_.notify_all();
  t_.join();
}

void ReaderEvents::on_data_available(dds::DataReader*) { wake_.notify(); }

void ReaderEvents::on_subscription_matched(dds::DataReader*,
                                           const dds::SubscriptionMatchedStatus& s) {
  if (s.current_count_change < 0) {  // a writer went away (its participant left or was lost)
    try {
      std::lock_guard<std::mutex> lock(m_);
      lost_.push_back({s.last_publication_handle, true});
    } catch (...) {
      // Never throw out of a listener.
    }
  }
  wake_.notify();
}

void ReaderEvents::on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) {
  if (s.not_alive_count_change > 0) {
    try {
      std::lock_guard<std::mutex> lock(m_);
      lost_.push_back({s.last_publication_handle, false});
    } catch (...) {
      // Never throw out of a listener; a lost event only delays the drop to the world's mask.
    }
  }
  wake_.notify();
}

std::vector<ReaderEvents::Loss> ReaderEvents::take_lost() {
  std::lock_guard<std::mutex> lock(m_);
  std::vector<Loss> out;
  out.swap(lost_);
  return out;
}

void WriterEvents::on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus&) {
  wake_.notify();
}

eprosima::fastrtps::Duration_t dds_duration(double s) {
  const auto sec = static_cast<std::int32_t>(s);
  return {sec, static_cast<std::uint32_t>((s - sec) * 1e9)};
}

std::size_t matched_count(dds::DataReader* r) {
  dds::SubscriptionMatchedStatus st;
  r->get_subscription_matched_status(st);
  return static_cast<std::size_t>(std::max(0, st.current_count));
}

std::size_t matched_count(dds::DataWriter* w) {
  dds::PublicationMatchedStatus st;
  w->get_publication_matched_status(st);
  return static_cast<std::size_t>(std::max(0, st.current_count));
}

bool write_sample(dds::DataWriter* w, void* sample, const char* what,
                  std::chrono::duration<double> timeout, std::int64_t& refused,
                  const std::function<void()>& between) {
  using eprosima::fastrtps::types::ReturnCode_t;
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t here = 0;
  for (;;) {
    const ReturnCode_t rc = w->write(sample, dds::HANDLE_NIL);
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rc == ReturnCode_t::RETCODE_OK) {
      if (here > 0) {
        spdlog::info("write of {} accepted after {} refusals in {:.3f} s", what, here, waited);
      }
      return true;
    }
    ++refused;
    ++here;
    if (here == 1 || waited >= timeout.count()) {
      spdlog::warn("write of {} refused (return code {} after {:.3f} s), {}", what,
                   static_cast<int>(rc()), waited,
                   waited < timeout.count() ? "retrying" : "giving up");
    }
    if (waited >= timeout.count()) return false;
    if (between) between();
    std::this_thread::sleep_for(std::chrono::milliseconds(here < 10 ? 1 : 10));
  }
}

}  // namespace uavinspect::runtime
