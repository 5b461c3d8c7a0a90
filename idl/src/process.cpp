#include "uavinspect/runtime/process.hpp"

#include <pthread.h>
#include <signal.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

namespace uavinspect::runtime {

namespace dds = eprosima::fastdds::dds;

namespace {
sigset_t watched_set() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGTERM);
  sigaddset(&s, SIGUSR1);
  return s;
}
}  // namespace

SignalWatcher::SignalWatcher(std::function<void(int)> on_signal) : on_signal_(std::move(on_signal)) {
  const sigset_t s = watched_set();
  pthread_sigmask(SIG_BLOCK, &s, nullptr);
  thread_ = std::thread([this] {
    const sigset_t set = watched_set();
    for (;;) {
      int sig = 0;
      if (sigwait(&set, &sig) != 0) continue;
      if (stopping_.load()) return;
      if (sig == SIGUSR1) continue;
      received_.store(sig);
      if (on_signal_) on_signal_(sig);
    }
  });
}

SignalWatcher::~SignalWatcher() {
  stopping_.store(true);
  pthread_kill(thread_.native_handle(), SIGUSR1);
  thread_.join();
}

void Wakeup::notify() {
  {
    std::lock_guard<std::mutex> lock(m_);
    ++count_;
  }
  cv_.notify_all();
}

void Wakeup::wait(std::uint64_t& seen, std::chrono::microseconds timeout) {
  std::unique_lock<std::mutex> lock(m_);
  cv_.wait_for(lock, timeout, [&] { return count_ != seen; });
  seen = count_;
}

void ReaderEvents::on_data_available(dds::DataReader*) { wake_.notify(); }

void ReaderEvents::on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus&) {
  wake_.notify();
}

void ReaderEvents::on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) {
  if (s.not_alive_count_change > 0) {
    try {
      std::lock_guard<std::mutex> lock(m_);
      lost_.push_back(s.last_publication_handle);
    } catch (...) {
      // Never throw out of a listener; a lost event only delays the drop to the world's mask.
    }
  }
  wake_.notify();
}

std::vector<dds::InstanceHandle_t> ReaderEvents::take_lost() {
  std::lock_guard<std::mutex> lock(m_);
  std::vector<dds::InstanceHandle_t> out;
  out.swap(lost_);
  return out;
}

void WriterEvents::on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus&) {
  wake_.notify();
}

namespace {
std::size_t count_remote(const std::vector<dds::InstanceHandle_t>& handles,
                         const eprosima::fastrtps::rtps::GuidPrefix_t& own) {
  std::size_t n = 0;
  for (const auto& h : handles) {
    if (eprosima::fastrtps::rtps::iHandle2GUID(h).guidPrefix != own) ++n;
  }
  return n;
}
}  // namespace

std::size_t remote_matched(dds::DataReader* r) {
  std::vector<dds::InstanceHandle_t> h;
  r->get_matched_publications(h);
  return count_remote(h, r->get_subscriber()->get_participant()->guid().guidPrefix);
}

std::size_t remote_matched(dds::DataWriter* w) {
  std::vector<dds::InstanceHandle_t> h;
  w->get_matched_subscriptions(h);
  return count_remote(h, w->get_publisher()->get_participant()->guid().guidPrefix);
}

}  // namespace uavinspect::runtime
