#pragma once
/// @file agent_link.hpp The Fast DDS implementation of one agent's end of the transport seam
/// (transport/link.hpp): the data-path readers and writers of docs/topics.md, content filters at
/// the writers (positions by box, bitsets and replies by recipient, states by UAV), every write
/// checked and retried (write_sample), and the lock-step flush as acknowledgement waits.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "uavinspect/dds/participant.hpp"
#include "uavinspect/dds/process.hpp"
#include "uavinspect/transport/link.hpp"

namespace uavinspect::runtime {

/// How a lock-step step's samples are known to be in their readers' caches before the command
/// lets the world write the next state (docs/runtime.md, "Lock-step").
enum class LockstepDelivery {
  /// Each step's position and bitset writes wait for every reader's acknowledgement (one more
  /// round trip per step): holds on any transport. The default.
  kAcknowledged,
  /// No wait, trusting that over shared memory a participant's samples arrive through one port
  /// in the order they were written (a sample is written before the command that lets the world
  /// write the state that follows it). Measured to hold at 5 and 16 agents and to fail at 50
  /// (docs/runtime.md): a sample that comes late is counted (NodeCounters::late_samples).
  kOrdered,
};

/// "acknowledged" or "ordered" (the --lockstep-delivery values); InputError naming the option
/// otherwise.
LockstepDelivery parse_delivery(const std::string& value);
const char* to_string(LockstepDelivery d);

/// What the link counted, for the agent's end-of-run figures.
struct DdsLinkCounters {
  std::int64_t write_refusals = 0;  ///< writes Fast DDS refused and that were retried
  std::int64_t lost_writes = 0;     ///< writes still refused after the retry time: sample lost
  std::int64_t ack_timeouts = 0;    ///< lock-step flushes that ran out of time
  double ack_s = 0.0;               ///< [s] wall in flush()
  std::int64_t sent_samples = 0, sent_bytes = 0;  ///< CDR payload bytes
};

class DdsAgentLink : public AgentLink {
 public:
  /// Creates the data-path entities of agent `id` of `agents` on `p`; the position reader starts
  /// with `box`; bitsets carry `target_count` bits. `retry` bounds every write retry and every
  /// flush. Listeners notify `wake`.
  DdsAgentLink(Participant& p, int id, int agents, std::size_t target_count,
               const PositionRegion& region, Wakeup& wake, std::chrono::duration<double> retry);
  ~DdsAgentLink() override;
  DdsAgentLink(const DdsAgentLink&) = delete;
  DdsAgentLink& operator=(const DdsAgentLink&) = delete;

  void send(const PositionMsg& m) override;
  void send(const BitsetMsg& m) override;
  void send(const PositionQueryMsg& m) override;
  void send(const PositionReplyMsg& m) override;
  void send(const CommandMsg& m) override;
  /// Through the sender set_hello_sender() gave (the application owns the agent-status writer).
  void send(const AgentHello& m) override;
  void set_hello_sender(std::function<void(const AgentHello&)> f) { hello_ = std::move(f); }
  /// Creates every entity again on `p`, a new participant of the same domain, once the old one
  /// (and with it every entity of this link) was deleted: what an agent does when the world does
  /// not readmit it (docs/runtime.md, "Rejoin"). Counters, sequence numbers and the position
  /// box in force are kept.
  void reconnect(Participant& p);
  void set_position_region(const PositionRegion& region) override;
  /// Lock-step: waits for the acknowledgements under kAcknowledged, nothing under kOrdered.
  void flush() override;
  void receive(AgentInbox& inbox) override;
  void set_delivery(LockstepDelivery d) { delivery_ = d; }
  [[nodiscard]] LockstepDelivery delivery() const { return delivery_; }

  /// Writes a heartbeat (topic uavinspect/heartbeat, with the newest step published) when the
  /// last one is 50 ms old. The agent's control loop calls it whenever it waits, so the world
  /// sees it alive exactly while that loop runs.
  void keepalive();
  /// The longest time between two heartbeats since the last call (and resets it): longer than
  /// the participant lease means this process was stopped or its loop hung long enough for the
  /// others to remove its participant.
  [[nodiscard]] std::chrono::duration<double> take_longest_silence() {
    return std::exchange(longest_silence_, std::chrono::duration<double>::zero());
  }
  /// The world's state reader and command writer are matched.
  [[nodiscard]] bool world_matched() const;
  /// Peers matched on every data-path topic (own writer and reader of a topic match each other,
  /// so this is the smallest matched count less one).
  [[nodiscard]] std::size_t peers_matched() const;
  /// The state reader still sees the world.
  [[nodiscard]] bool world_present() const;
  /// Any of the world's endpoints (state, command, mission status) is matched: the world exists,
  /// though its data path may not be matched yet.
  [[nodiscard]] bool world_heard() const;
  /// Matched counts, for the start-up diagnostics.
  [[nodiscard]] std::string matched_summary() const;
  [[nodiscard]] const DdsLinkCounters& counters() const { return counters_; }
  /// Test only (UAVINSPECT_TEST_FORGE, docs/runtime.md): the command answering `step` is sent
  /// as u = (accel, 0, 0) whatever the law computed, as a faulty or compromised agent would.
  void forge_command(std::int64_t step, double accel) {
    forge_step_ = step;
    forge_accel_ = accel;
  }

 private:
  struct Entities;
  void create(Participant& p);
  void put(eprosima::fastdds::dds::DataWriter* w, void* sample, const char* what,
           std::uint32_t bytes);
  /// Waits (bounded by the retry time) until `w`'s samples are acknowledged; false on timeout.
  bool acknowledged(eprosima::fastdds::dds::DataWriter* w);

  Participant* p_ = nullptr;  ///< the participant in use (a new one after reconnect())
  int id_;
  int agents_;
  std::size_t target_count_ = 0;
  std::chrono::duration<double> retry_;
  Wakeup& wake_;
  std::unique_ptr<Entities> e_;
  bool bits_unflushed_ = false;
  LockstepDelivery delivery_ = LockstepDelivery::kAcknowledged;
  std::vector<std::string> box_params_;  ///< the position filter's parameters in force
  std::function<void(const AgentHello&)> hello_;
  std::chrono::steady_clock::time_point asserted_{};
  std::chrono::duration<double> longest_silence_{0.0};
  std::int64_t step_ = -1;  ///< newest step published (the heartbeat's step)
  std::uint32_t heartbeat_seq_ = 0;
  std::int64_t forge_step_ = -1;
  double forge_accel_ = 0.0;
  DdsLinkCounters counters_;
};

}  // namespace uavinspect::runtime
