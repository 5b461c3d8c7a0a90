#pragma once
/// @file agent_driver.hpp An agent process's main loop body, written once over the transport seam
/// (AgentLink): take what arrived, answer peers' position queries, step the AgentNode on its
/// measured states, send what the step produced. Never blocks: the Fast DDS adapter calls pump()
/// whenever its readers wake it, the in-process runner calls it in a fixed order, so the same
/// logic runs in both and an in-process run is the reference for a distributed one.
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "uavinspect/agent_node/agent_node.hpp"
#include "uavinspect/transport/link.hpp"
#include "uavinspect/transport/sequence.hpp"

namespace uavinspect::agent {

struct DriverCounters {
  std::int64_t queries_sent = 0;
  std::int64_t replies_sent = 0;
  std::int64_t rejoin_requests = 0;  ///< hellos sent after the world declared this agent dead
  /// States skipped after a rejoin request because they were written before the status that had
  /// this agent dead (a backlog from before a stop or hang; the world wants no command for them).
  std::int64_t states_before_death = 0;
  double compute_s = 0.0;  ///< [s] wall in AgentNode::step (from the injected clock)
  double query_s = 0.0;    ///< [s] wall between sending a query and the step it served
  /// What arrived on each link (transport/sequence.hpp): positions and bitsets per peer, and
  /// this UAV's states from the world. Position gaps across which the peer may have been
  /// outside this agent's box count as filtered, not lost.
  runtime::LinkTable positions, bitsets;
  runtime::LinkCounters states;
};

class AgentDriver {
 public:
  /// `clock` returns wall seconds (any origin, non-decreasing). It only times the steps and
  /// tells AgentNode which position boxes have had time to reach the writers; an empty function
  /// means 0 always (the in-process runner, where a box is in force from the step it was set).
  AgentDriver(std::shared_ptr<const Scenario> scenario, int id, runtime::AgentLink& link,
              BoxPolicy policy = {}, std::function<double()> clock = {});

  /// Sets the first position box and sends the announcement (step -1). Call once, first.
  /// `rejoining`: the mission is already running (this agent was restarted with its id): no
  /// announcement; it asks the world to take it back and starts from its first measured state.
  void start(bool rejoining = false);
  /// Takes everything that arrived, answers queries, steps on the pending states (lock-step:
  /// each in order; real time: the newest only) and sends their results. Returns the number of
  /// steps taken; a lock-step state whose position query is unanswered stays pending.
  int pump();
  /// A lock-step position query waits for replies.
  [[nodiscard]] bool waiting_for_replies() const { return node_.pending_query() != nullptr; }
  /// Gives up on the pending query (the adapter's timeout): the next pump() steps on what it has.
  void abandon_query() { node_.abandon_query(); }

  [[nodiscard]] const AgentNode& node() const { return node_; }
  AgentNode& node() { return node_; }
  /// The result of the last step taken (nullptr before the first).
  [[nodiscard]] const StepResult* last() const { return last_ ? &*last_ : nullptr; }
  /// Phase of the newest mission status received (-1: none yet).
  [[nodiscard]] int mission_phase() const { return mission_phase_; }
  /// False while the newest running status has this agent dead (it asks to rejoin).
  [[nodiscard]] bool alive_in_world() const { return alive_in_world_; }
  /// The clock mode of the newest state received (lock-step before the first).
  [[nodiscard]] runtime::ClockMode clock_mode() const { return clock_mode_; }
  /// Peers the world, still waiting, has given up on (never started, or left before the start:
  /// docs/runtime.md, "Start-up with a missing agent"): they are not waited for.
  [[nodiscard]] std::size_t peers_absent() const { return world_absent_.size(); }
  /// Peers that announced themselves or that the world gave up on before the start.
  [[nodiscard]] std::size_t peers_accounted() const;
  [[nodiscard]] const DriverCounters& counters() const { return counters_; }

 private:
  void take(runtime::AgentInbox& in);
  /// Steps on `state`; false when it waits for query replies.
  bool step_on(const runtime::StateMsg& state);
  void publish(const StepResult& r, runtime::ClockMode mode);
  /// Counts one position's sequence number (a gap is filtered when the peer may have been
  /// outside the box certainly in force meanwhile).
  void count_position(const PositionMsg& m);
  void ask_to_rejoin();
  [[nodiscard]] double now() const { return clock_ ? clock_() : 0.0; }

  int id_;
  runtime::AgentLink& link_;
  double travel_per_step_;  ///< [m] v_max dt
  AgentNode node_;
  std::function<double()> clock_;
  runtime::AgentInbox inbox_;
  std::deque<runtime::StateMsg> pending_;
  std::optional<StepResult> last_;
  std::int64_t queried_step_ = -2;  ///< the state step whose query was sent
  double query_sent_at_ = 0.0;
  int mission_phase_ = -1;
  bool alive_in_world_ = true;
  runtime::ClockMode clock_mode_ = runtime::ClockMode::kLockstep;
  std::set<int> world_absent_;  ///< peers dead in the world's newest waiting status
  std::int64_t dead_at_ = -1;   ///< status step at which the world had this agent dead
  /// Status step of the last rejoin request; states up to it are from before the death (the
  /// world sends none to a dead UAV) and are skipped (docs/runtime.md, "Rejoin").
  std::int64_t rejoin_asked_ = -1;
  /// Step of the newest state taken (not skipped). The world writes no state to a dead UAV, so a
  /// status calling this agent dead at an older step is stale: the readmission came after it.
  std::int64_t newest_state_ = -1;
  DriverCounters counters_;
  // Sequence numbers: written (per link) and read.
  std::uint32_t position_seq_ = 0, command_seq_ = 0;
  std::map<int, std::uint32_t> bitset_seq_;
  std::map<int, runtime::SequenceTracker> position_in_, bitset_in_;
  std::map<int, PositionMsg> position_last_;  ///< newest position per peer (gap judgement)
  runtime::SequenceTracker state_in_;
};

}  // namespace uavinspect::agent
