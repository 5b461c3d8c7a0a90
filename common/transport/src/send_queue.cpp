#include "uavinspect/transport/send_queue.hpp"

#include <algorithm>
#include <utility>

namespace uavinspect::runtime {

SendQueue::SendQueue(std::size_t max_unkeyed)
    : max_unkeyed_(std::max<std::size_t>(1, max_unkeyed)), thread_([this] { run(); }) {}

SendQueue::~SendQueue() { stop(); }

void SendQueue::push(std::uint64_t key, Job job) {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (stopping_) return;
    const auto it = keyed_.find(key);
    if (it != keyed_.end()) {
      queue_.erase(it->second);
      ++counters_.replaced;
    }
    keyed_[key] = queue_.insert(queue_.end(), Entry{key, std::move(job)});
  }
  work_.notify_one();
}

void SendQueue::push(Job job) {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (stopping_) return;
    if (unkeyed_ == max_unkeyed_) {
      const auto oldest =
          std::find_if(queue_.begin(), queue_.end(), [](const Entry& e) { return !e.key; });
      queue_.erase(oldest);
      --unkeyed_;
      ++counters_.dropped;
    }
    queue_.push_back(Entry{std::nullopt, std::move(job)});
    ++unkeyed_;
  }
  work_.notify_one();
}

void SendQueue::run() {
  std::unique_lock<std::mutex> lock(m_);
  for (;;) {
    work_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (stopping_) break;
    Entry e = std::move(queue_.front());
    queue_.pop_front();
    if (e.key) {
      keyed_.erase(*e.key);
    } else {
      --unkeyed_;
    }
    busy_ = true;
    busy_since_ = std::chrono::steady_clock::now();
    lock.unlock();
    e.job();
    e.job = nullptr;  // what the job holds goes before the next one runs
    lock.lock();
    busy_ = false;
    ++counters_.run;
    if (queue_.empty()) idle_.notify_all();
  }
  busy_ = false;
  idle_.notify_all();
}

bool SendQueue::drain(std::chrono::duration<double> timeout) {
  std::unique_lock<std::mutex> lock(m_);
  idle_.wait_for(lock, timeout, [this] { return stopping_ || (queue_.empty() && !busy_); });
  return !stopping_ && queue_.empty() && !busy_;
}

void SendQueue::stop() {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (stopping_ && !thread_.joinable()) return;
    stopping_ = true;
    queue_.clear();
    keyed_.clear();
    unkeyed_ = 0;
  }
  work_.notify_all();
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
}

std::size_t SendQueue::pending() const {
  std::lock_guard<std::mutex> lock(m_);
  return queue_.size();
}

double SendQueue::running_for() const {
  std::lock_guard<std::mutex> lock(m_);
  if (!busy_) return 0.0;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - busy_since_).count();
}

SendQueue::Counters SendQueue::counters() const {
  std::lock_guard<std::mutex> lock(m_);
  return counters_;
}

}  // namespace uavinspect::runtime
