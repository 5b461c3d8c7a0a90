#include "uavinspect/process/signals.hpp"

#include <pthread.h>
#include <signal.h>

namespace uavinspect::runtime {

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

SignalWatcher::SignalWatcher(std::function<void(int)> on_signal)
    : on_signal_(std::move(on_signal)) {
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

const char* ended_by_signal(int signal) {
  if (signal == SIGINT) return "interrupted";
  if (signal == SIGTERM) return "terminated";
  return "signal";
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

}  // namespace uavinspect::runtime
