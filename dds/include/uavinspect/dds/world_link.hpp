#pragma once
/// @file world_link.hpp The Fast DDS implementation of the world's end of the transport seam
/// (transport/link.hpp): states (filtered per UAV at the writer), mission status and clock out;
/// commands and agent status in. The link decides which writer speaks for an id: the first one
/// whose agent said it was ready (a refused duplicate never gets there), and it reports an
/// accepted agent lost when its writers' liveliness is lost or they leave. Every write goes
/// through one sender thread (transport/send_queue.hpp): send*() only enqueue, newest per
/// state, status and clock; a write that blocks holds up that thread, never the caller.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "uavinspect/dds/participant.hpp"
#include "uavinspect/dds/process.hpp"
#include "uavinspect/transport/link.hpp"
#include "uavinspect/transport/send_queue.hpp"
#include "uavinspect/transport/sequence.hpp"

namespace uavinspect::runtime {

class DdsWorldLink : public WorldLink {
 public:
  /// Creates the world's entities for `agents` UAVs on `p`; `retry` bounds every write retry.
  DdsWorldLink(Participant& p, int agents, Wakeup& wake, std::chrono::duration<double> retry);
  ~DdsWorldLink() override;
  DdsWorldLink(const DdsWorldLink&) = delete;
  DdsWorldLink& operator=(const DdsWorldLink&) = delete;

  void send(const StateMsg& m) override;
  void send(const StatusMsg& m) override;
  /// Commands of accepted agents, the accepted agents' hellos, and agents lost (after start()).
  void receive(WorldInbox& inbox) override;

  /// The clock topic (docs/topics.md): step, t, dt, mode, rate, wall time.
  void send_clock(std::int64_t step, double t, double dt, ClockMode mode, double rate,
                  double wall_elapsed, std::int64_t stamp_ns);
  /// The ground-truth topic for observers (docs/topics.md): written once, never retried or
  /// waited for; a refused write, or one dropped while 256 wait, is only counted.
  void send_truth(const TruthMsg& m);
  [[nodiscard]] std::int64_t truth_refusals() const;
  /// Stops the sender thread (what is still queued is dropped); before the participant's
  /// writers are deleted. The destructor calls it too.
  void close();
  /// From now on a lost agent is reported; before, it is forgotten (it may start again). The
  /// heartbeat links count from here: they measure the mission's loss.
  void start() {
    started_ = true;
    heartbeat_links_.clear();
  }
  /// The world declared `id` dead: its writers no longer speak for it, and the next hello that
  /// says ready or running for it, from any writer, is taken (a stopped agent that continues,
  /// or one restarted with this id: docs/runtime.md, "Rejoin").
  void forget(int id);
  /// Agents that said they were ready (or running).
  [[nodiscard]] std::size_t ready_agents() const { return hello_.size(); }
  [[nodiscard]] bool ready(int id) const { return hello_.count(id) != 0; }
  /// Before start(): agent `id` said hello in any phase from a writer that has not left or
  /// stopped since (an agent that is still starting, not one that never came or crashed).
  [[nodiscard]] bool present(int id) const;
  /// Every agent's state reader and command writer are matched.
  [[nodiscard]] bool all_matched(std::size_t agents) const;
  [[nodiscard]] std::string matched_summary() const;
  /// Per accepted agent, the wall seconds since its last heartbeat (or, before the first one,
  /// since its acceptance): worldsim::silent_agents() judges them.
  [[nodiscard]] std::map<int, double> heartbeat_ages() const;
  /// Heartbeats of one agent from start() on (a best-effort sample is one datagram, so
  /// 1 - received / expected is the datagram loss from that agent to the world). The counters
  /// add up over every writer that had the id; the numbers are tracked per writer (a restarted
  /// or reconnected agent numbers from 1 again).
  struct HeartbeatLink {
    LinkCounters counters;
    SequenceTracker seq;  ///< of `writer`
    eprosima::fastdds::dds::InstanceHandle_t writer;
    /// Distinct heartbeats received, and those plus the ones never received.
    [[nodiscard]] std::int64_t received() const { return counters.received - counters.duplicates; }
    [[nodiscard]] std::int64_t expected() const { return received() + counters.gaps; }
  };
  [[nodiscard]] const std::map<int, HeartbeatLink>& heartbeat_links() const {
    return heartbeat_links_;
  }
  /// Waits (bounded, `timeout` in all) until the queued writes are written and the status has
  /// reached its readers.
  void flush_status(std::chrono::duration<double> timeout);
  /// Seconds the write now being written has taken (0 when none is): a write that blocks for
  /// long is a stuck shared-memory port (docs/runtime.md, "Silence with a shared cause").
  [[nodiscard]] double write_blocked_for() const { return sender_.running_for(); }
  [[nodiscard]] std::int64_t write_refusals() const { return write_refusals_; }
  [[nodiscard]] std::int64_t lost_writes() const { return lost_writes_; }

 private:
  struct Entities;
  /// Enqueues the write of `sample` (retried up to `retry`) under `key`.
  template <class Wire>
  void put(std::uint64_t key, eprosima::fastdds::dds::DataWriter* w, Wire sample, const char* what);
  /// The agents' hellos: present_, and the ready or running ones accepted (hello_).
  void take_hellos(WorldInbox& in);

  Participant& p_;
  int agents_;
  std::chrono::duration<double> retry_;
  std::unique_ptr<Entities> e_;
  std::map<eprosima::fastdds::dds::InstanceHandle_t, int> writer_uav_;  ///< accepted writers
  std::map<int, AgentHello> hello_;                                     ///< accepted agents
  std::map<int, eprosima::fastdds::dds::InstanceHandle_t> hello_writer_;
  std::map<eprosima::fastdds::dds::InstanceHandle_t, int> present_;  ///< before start: any hello
  std::map<int, std::chrono::steady_clock::time_point> heard_;       ///< last heartbeat per agent
  std::map<int, HeartbeatLink> heartbeat_links_;  ///< kept across deaths and rejoins
  bool started_ = false;
  std::atomic<std::int64_t> write_refusals_{0}, lost_writes_{0}, truth_refusals_{0};
  SendQueue sender_;  ///< last: its thread stops before the rest goes
};

}  // namespace uavinspect::runtime
