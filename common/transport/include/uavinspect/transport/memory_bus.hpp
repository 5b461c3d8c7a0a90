#pragma once
/// @file memory_bus.hpp The in-memory implementation of the transport seam (link.hpp), used by the
/// in-process runner and the tests. Deterministic: time is the simulated step the runner sets,
/// and every fault is drawn from one seeded generator in the order samples are sent, so the same
/// seed gives the same run bit for bit.
///
/// Timing: a sample sent during step s is received at the first receive() at step >= due, where
/// due = s + 1 + delay for positions and bitsets (the one-step delay between agents of
/// docs/architecture.md), and due = s + delay for everything else (states, commands, queries and
/// replies belong to the step they are sent in). delay = 0 on an ideal bus.
/// Positions: a sample sent at step s reaches a reader when it lies inside the reader's region set
/// at the latest step <= s - box_lag_steps (its first one when none is that old), judged at
/// delivery. With box_lag_steps = 0 that is the box the reader set during step s itself: the
/// exchange of run_mission before the seam, where every agent sees exactly what passes its
/// newest request.
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "uavinspect/transport/link.hpp"

namespace uavinspect::runtime {

/// Agents in `group` cannot exchange anything with the others for steps [from_step, to_step).
struct Partition {
  std::int64_t from_step = 0;
  std::int64_t to_step = 0;
  std::vector<int> group;
};

/// An agent process that fails: crashed (its process gone; restarted with the same id at
/// `to_step` when that is >= 0) or hung (its control loop stops from `from_step` to `to_step`
/// while its transport lives). The bus does not apply these; the in-process runner does
/// (mission.hpp).
struct ProcessFault {
  enum class Kind { kCrash, kHang };
  Kind kind = Kind::kCrash;
  int uav = 0;
  std::int64_t from_step = 0;
  std::int64_t to_step = -1;  ///< crash: restart here (-1: never); hang: resume here
};

/// A seeded model of a faulty network, applied to agent-to-agent samples (and, with
/// world_links, to states and commands too).
struct FaultModel {
  std::uint64_t seed = 1;
  double drop = 0.0;       ///< probability that a sample is lost on one link
  int delay_steps = 0;     ///< fixed extra delay [steps]
  int jitter_steps = 0;    ///< plus a uniform integer in [0, jitter_steps]: samples overtake
  double duplicate = 0.0;  ///< probability that a sample arrives twice (each copy delayed)
  std::vector<Partition> partitions;
  bool world_links = false;  ///< also drop / delay the world's states and the agents' commands
  int box_lag_steps = 0;     ///< how late a new position box reaches the writers [steps]
  std::vector<ProcessFault> processes;  ///< agents that crash or hang (the runner's business)
  /// True when nothing is lost, late, duplicated or cut (box_lag_steps aside).
  [[nodiscard]] bool ideal() const;
};

/// Parses a fault model from "key=value,key=value,...": drop=P, delay=STEPS, jitter=STEPS,
/// duplicate=P, seed=N, box_lag=STEPS, world (also the states and commands),
/// partition=FROM:TO:ID+ID+... (steps [FROM, TO), the listed agents against the rest; may
/// repeat), crash=ID@STEP or crash=ID@STEP:RESTART (restarted with the same id), and
/// hang=ID@FROM:TO (may repeat). `what` names the option in messages; throws
/// InputError("what: value 'text': expected ...") for anything else.
FaultModel parse_fault_model(const std::string& text, const std::string& what);
/// The same form, for messages and results files.
std::string to_string(const FaultModel& f);

/// What the bus did, per kind of sample, for the figures of a run.
struct BusCounters {
  std::int64_t sent = 0;         ///< samples handed to the bus (one per link for broadcasts)
  std::int64_t delivered = 0;    ///< samples received (duplicates included)
  std::int64_t dropped = 0;      ///< lost by the drop probability
  std::int64_t partitioned = 0;  ///< lost because a partition cut the link
  std::int64_t duplicated = 0;   ///< extra copies made
  std::int64_t filtered = 0;     ///< positions outside the reader's box (not a loss)
};

class MemoryBus {
 public:
  /// `agents` endpoints with ids 0..agents-1, and the world's. Throws std::invalid_argument for
  /// probabilities outside [0, 1] or negative delays.
  explicit MemoryBus(int agents, FaultModel faults = {});
  ~MemoryBus();
  MemoryBus(const MemoryBus&) = delete;
  MemoryBus& operator=(const MemoryBus&) = delete;

  AgentLink& agent(int id);
  WorldLink& world();
  /// The bus clock: samples sent from now on are stamped with step `k` (start: -1, the
  /// announcements before step 0).
  void set_step(std::int64_t k) { step_ = k; }
  [[nodiscard]] std::int64_t step() const { return step_; }
  /// The agent's process is gone: what it sends is discarded, and every peer and the world are
  /// told (peers_lost / agents_lost) at their next receive.
  void disconnect(int id);
  /// A process with this id is back (restarted): its link carries samples again.
  void reconnect(int id);
  [[nodiscard]] const BusCounters& counters() const { return counters_; }

 private:
  class AgentEnd;
  class WorldEnd;
  using Payload = std::variant<PositionMsg, BitsetMsg, PositionQueryMsg, PositionReplyMsg, StateMsg,
                               StatusMsg, CommandMsg, AgentHello, int>;
  struct Envelope {
    std::int64_t due = 0;
    std::int64_t seq = 0;
    std::int64_t sent_at = 0;  ///< step the sample was sent in (the box lookup of positions)
    Payload payload;
  };
  struct Region_at {
    std::int64_t step = 0;
    PositionRegion region;
  };
  static constexpr int kWorld = -1;

  /// Queues `p` from `from` to `to` (kWorld for the world), applying the fault model when the
  /// link is subject to it; `base` is the delay before faults (1 for positions and bitsets).
  void post(int from, int to, Payload p, int base);
  [[nodiscard]] bool faulty_link(int from, int to) const;
  [[nodiscard]] bool cut(int from, int to) const;
  [[nodiscard]] int draw_delay();
  [[nodiscard]] double uniform();
  /// Moves the samples due by now for `to` out of its queue, in (due, send) order.
  std::vector<Envelope> take_due(int to);
  [[nodiscard]] bool inside_box(int reader, const Envelope& e) const;
  void set_region(int reader, const PositionRegion& region);

  int agents_;
  FaultModel faults_;
  std::mt19937_64 rng_;
  std::int64_t step_ = -1;
  std::int64_t seq_ = 0;
  std::vector<std::vector<Envelope>> queues_;  ///< per receiver; the world's is the last
  std::vector<std::vector<Region_at>> boxes_;  ///< per agent, the regions it set, oldest first
  std::vector<char> gone_;
  std::vector<std::unique_ptr<AgentEnd>> ends_;
  std::unique_ptr<WorldEnd> world_end_;
  BusCounters counters_;
};

}  // namespace uavinspect::runtime
