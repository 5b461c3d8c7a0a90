#pragma once
/// @file agent_node.hpp The agent process's logic without DDS: it buffers what the transport
/// delivers, picks for each measured state exactly the inputs AgentCore::step must see, keeps the
/// transport's position box ahead of the core's request, and turns the core's output into the
/// messages to publish. The DDS adapter (dds_agent.hpp) only moves samples in and out.
///
/// Inputs for step k (docs/runtime.md, "timing"):
///  - lock-step: the positions with step == k-1 (the announcements, step -1, at k = 0) and the
///    bitsets with step == k-1 addressed to this agent; with these the run is identical to
///    run_mission() (the world publishes state k only after every step k-1 command, and every
///    agent had its step k-1 samples acknowledged before it sent that command).
///  - real-time: the newest position of each sender and every bitset not given before.
/// The transport's box: in lock-step the first one (all of Q grown by a margin) for the whole run,
/// so no filter change can race a write; in real time it follows the core's request.
/// In both, the positions are then cut to the box the core asked for at the previous step
/// (AgentCore::filter()), exactly as run_mission() delivers them; the transport's box is a
/// superset with a margin, so a change of the core's request needs no filter change on most
/// steps (filter changes reach the writers asynchronously).
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <vector>

#include "uavinspect/agent_core.hpp"
#include "uavinspect/box.hpp"
#include "uavinspect/runtime/messages.hpp"

namespace uavinspect::agent {

enum class Mode { kLockstep, kRealtime };

/// The transport box policy: the box in force B is replaced by R grown by `grow` when R (the
/// core's request) comes closer than `keep` to B's boundary, or when B is more than
/// `shrink_ratio` times R's volume (hysteresis: B stays put while the request moves inside it).
struct BoxPolicy {
  double grow_min = 20.0;       ///< [m] smallest growth margin
  double grow_fraction = 0.5;   ///< growth margin as a fraction of R's half-width
  double keep_fraction = 0.75;  ///< keep = this * growth margin
  double shrink_ratio = 8.0;
  /// The request is first clipped to Q grown by this fraction of Q's diameter: no UAV is
  /// farther out (a run that far out has diverged), so the box never needs to reach beyond.
  double region_margin_fraction = 0.5;
};

struct NodeCounters {
  std::int64_t steps = 0;
  std::int64_t box_changes = 0;        ///< set_expression_parameters calls asked for
  std::int64_t box_uncovered = 0;      ///< steps whose core request was not inside the box set
                                       ///< at least one step before the positions were written
  std::int64_t radius_misses = 0;      ///< steps whose filter did not cover the adaptive radius
  std::int64_t positions_received = 0, bitsets_received = 0;
  std::int64_t positions_used = 0, bitsets_used = 0, bitset_words_used = 0;
  std::int64_t stale_states = 0;       ///< states older than the last one stepped (ignored)
};

struct StepResult {
  AgentOutput out;
  runtime::CommandMsg command;
  std::optional<Box> new_box;  ///< set the position reader's filter parameters to this box
};

class AgentNode {
 public:
  /// Precondition: 0 <= id < world->config.uav_count (AgentCore throws otherwise).
  AgentNode(std::shared_ptr<const World> world, int id, BoxPolicy policy = {});

  /// The announcement (step -1) at the start position; call once before anything else.
  PositionMsg announce();
  /// The box the position reader filters with now.
  [[nodiscard]] const Box& box() const { return box_; }

  /// A position sample taken from the reader (own samples are ignored).
  void on_position(const PositionMsg& m);
  /// A bitset sample taken from the reader (every one addressed to this agent).
  void on_bitset(const BitsetMsg& m, int recipient);
  /// Liveliness of `sender`'s writers was lost. Real-time mode drops it at once; lock-step mode
  /// waits for the world's alive mask, so every agent drops it at the same step. The mode is the
  /// one of the last state stepped (lock-step before the first).
  void on_peer_lost(int sender);

  /// One step on the measured state `state` (its clock mode selects the inputs). Returns nothing
  /// for a state older than (or equal to) the last one stepped.
  std::optional<StepResult> step(const runtime::StateMsg& state);

  [[nodiscard]] int id() const { return id_; }
  [[nodiscard]] const NodeCounters& counters() const { return counters_; }
  [[nodiscard]] const std::set<int>& dropped() const { return dropped_; }
  [[nodiscard]] std::int64_t last_step() const { return last_step_; }
  /// Debug log (CSV lines, docs/runtime.md): "cell,k,volume,n1;n2;..,gx,gy,gz" per step and
  /// "bitset,k,sender,sent_step,recipient" per received bitset. nullptr disables.
  void set_debug_log(std::ostream* os) { debug_ = os; }

 private:
  void drop(int j);
  void update_box(const PositionFilter& request, std::int64_t k);
  /// The part of a request that can hold positions: clipped to Q grown by the region margin.
  [[nodiscard]] Box relevant(const PositionFilter& request) const;

  std::shared_ptr<const World> world_;
  int id_;
  Mode mode_ = Mode::kLockstep;
  BoxPolicy policy_;
  AgentCore core_;
  Box box_;
  std::vector<std::pair<std::int64_t, Box>> box_history_;  ///< (step set at, box), newest last
  std::map<int, std::map<std::int64_t, PositionMsg>> positions_;  ///< sender -> step -> sample
  std::map<int, std::map<std::int64_t, BitsetMsg>> bitsets_;      ///< sender -> step -> sample
  std::set<int> dropped_;
  std::int64_t last_step_ = -1;
  bool announced_ = false;
  NodeCounters counters_;
  std::ostream* debug_ = nullptr;
  Vec3 generator_of_step_ = Vec3::Zero();  ///< own position of the last step (the next cell's generator)
};

/// The box [centre - half_width, centre + half_width] of a PositionFilter.
Box filter_box(const PositionFilter& f);
/// True when `inner` lies inside `outer`.
bool box_contains(const Box& outer, const Box& inner);

}  // namespace uavinspect::agent
