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
/// The transport's box follows the core's request in both modes (hysteresis, BoxPolicy). A box
/// change reaches the writers asynchronously, so in lock-step the node steps on the transport's
/// positions only when the core's request lies inside the box *certainly* in force at every
/// writer when the step k-1 positions were written: the intersection of every box that might
/// still have been in force then (certain_box()). Otherwise (a jump of the adaptive radius, a
/// neighbour's death) it does not guess: step() returns nothing and pending_query() holds a
/// PositionQuery for the step k-1 positions inside the request; every live peer answers from its
/// own record (answer()), the adapter passes the replies to on_reply() and calls step() again.
/// In both cases the positions are then cut to the box the core asked for at the previous step
/// (AgentCore::filter()), exactly as run_mission() delivers them.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <vector>

#include "uavinspect/agent/agent_core.hpp"
#include "uavinspect/agent_node/peer_watch.hpp"
#include "uavinspect/agent_node/plausibility.hpp"
#include "uavinspect/geometry/box.hpp"
#include "uavinspect/transport/messages.hpp"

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
  /// Lock-step: a box set at step m counts as applied at every writer for the positions of step
  /// k-1 only when m <= k-1-settle_steps and at least settle_wall_s of wall time lies between the
  /// first call of step(m+1) (after the box was set) and the first call of step(k-2) (before any
  /// step k-1 position was written). Until then every box set since is a candidate too.
  int settle_steps = 2;
  double settle_wall_s = 2.0;  ///< [s] wall; parameter changes travel through discovery
  /// The flower rule's region (docs/topics.md): the request's balls grown by
  /// max(flower_grow_min, flower_grow_speeds * v_max * window), window = how long a region takes
  /// to settle (settle_steps + 1 steps, or settle_wall_s at the wall time per step seen).
  double flower_grow_min = 2.0;  ///< [m]
  double flower_grow_speeds = 3.0;
};

struct NodeCounters {
  std::int64_t steps = 0;
  std::int64_t box_changes = 0;         ///< set_expression_parameters calls asked for
  std::int64_t box_uncovered = 0;       ///< steps whose core request was not inside the box
                                        ///< certainly in force (lock-step: each one is a query)
  std::int64_t queries = 0;             ///< position queries asked (lock-step)
  std::int64_t replies_received = 0;    ///< replies to this node's queries
  std::int64_t reply_positions = 0;     ///< of those, replies carrying a position (inside)
  std::int64_t replies_sent = 0;        ///< answers to peers' queries
  std::int64_t query_timeouts = 0;      ///< queries abandoned before every live peer answered
  std::int64_t unverified_steps = 0;    ///< steps taken with the request outside the certain box
                                        ///< and without every reply: the cell may be wrong
  std::int64_t certain_box_misses = 0;  ///< replied positions inside the certain box that the
                                        ///< reader had not received: the settle assumption failed
  std::int64_t radius_misses = 0;       ///< steps whose filter did not cover the adaptive radius
  std::int64_t positions_received = 0, bitsets_received = 0;
  std::int64_t positions_used = 0, bitsets_used = 0, bitset_words_used = 0;
  std::int64_t voronoi_degree = 0;    ///< sum over steps of |N_i| (mean: / steps)
  std::int64_t stale_states = 0;      ///< states older than the last one stepped (ignored)
  std::int64_t stale_positions = 0;   ///< real time: peer-steps whose newest position was too
                                      ///< old to be a generator (LossPolicy::silent_steps)
  std::int64_t late_bitsets = 0;      ///< real time: bitsets older than one already merged
  std::int64_t sensed_used = 0;       ///< peer-steps separated by the proximity sensor alone
  std::int64_t lost_used = 0;         ///< peer-steps separated from a lost peer's braking region
  std::int64_t readmitted_peers = 0;  ///< dropped peers taken back (alive again, or heard again)
  /// Lock-step: step-k samples this node would have used (a position inside the request it
  /// stepped on, a bitset addressed to it) that arrived after it had stepped k+1 on its cache.
  /// Each one is a step that differs from the in-process run (with ordered delivery, the
  /// transport broke its order; docs/runtime.md, "Lock-step").
  std::int64_t late_samples = 0;
};

struct StepResult {
  AgentInput input;  ///< what the core was given (for observers and tests)
  AgentOutput out;
  runtime::CommandMsg command;
  /// Set the position reader's filter parameters to this region.
  std::optional<runtime::PositionRegion> new_region;
};

class AgentNode {
 public:
  /// Precondition: 0 <= id < world->config.uav_count (AgentCore throws otherwise).
  /// `limits`: the plausibility checks of the peers' samples (plausibility.hpp); `loss`: how
  /// lost peers stay obstacles (peer_watch.hpp).
  AgentNode(std::shared_ptr<const Scenario> world, int id, BoxPolicy policy = {},
            PlausibilityLimits limits = {}, LossPolicy loss = {});

  /// The announcement (step -1) at the start position; call once before anything else.
  PositionMsg announce();
  /// The region the position reader filters with now.
  [[nodiscard]] const runtime::PositionRegion& region() const { return region_; }
  /// The box announce() sets: the core's first request (all of Q) grown by the policy's margin.
  [[nodiscard]] Box first_box() const;

  /// A position sample taken from the reader (own samples are ignored).
  void on_position(const PositionMsg& m);
  /// A bitset sample taken from the reader (every one addressed to this agent).
  void on_bitset(const BitsetMsg& m, int recipient);
  /// Liveliness of `sender`'s writers was lost. Real-time mode drops it at once (and takes it
  /// back when it speaks again); lock-step mode waits for the world's alive mask, so every agent
  /// drops it at the same step, and only stops waiting for its query reply. The mode is the one
  /// of the last state stepped (lock-step before the first). A peer alive again in the mask is
  /// taken back in both modes.
  void on_peer_lost(int sender);
  /// This agent comes back after a gap (the world had declared it dead, or it was restarted
  /// with this id): the next step starts the cell and the inspected path from the measured state
  /// and listens to all of Q, as the first step does.
  void rejoin();

  /// One step on the measured state `state` (its clock mode selects the inputs); `wall_s` is the
  /// wall clock [s] (any origin, non-decreasing) used only to judge which boxes are in force.
  /// Returns nothing for a state older than (or equal to) the last one stepped, and in lock-step
  /// while a position query for this state is pending (pending_query()); call again with the
  /// same state once replies_complete() or after abandon_query().
  std::optional<StepResult> step(const runtime::StateMsg& state, double wall_s);

  /// The query to publish (lock-step), or nullptr: set by step() when the core's request is not
  /// inside certain_box(); cleared by the step that consumes the replies.
  [[nodiscard]] const runtime::PositionQueryMsg* pending_query() const;
  /// A reply taken from the reader; kept when it answers the pending query.
  void on_reply(const runtime::PositionReplyMsg& r);
  /// True when every peer alive at the pending query's state answered (or nothing is pending).
  [[nodiscard]] bool replies_complete() const;
  /// The peers that have not answered the pending query yet.
  [[nodiscard]] std::vector<int> awaited() const;
  /// Gives up waiting (the adapter's timeout): the next step() uses what it has and counts an
  /// unverified step.
  void abandon_query();
  /// The answer to a peer's query from this node's record of what it published at q.step
  /// (the announcement is step -1); nothing for its own query or a step no longer recorded.
  std::optional<runtime::PositionReplyMsg> answer(const runtime::PositionQueryMsg& q);
  /// The box certainly in force at every writer for the positions of step k-1, given the boxes
  /// set so far (the intersection of the candidates; see BoxPolicy::settle_*).
  [[nodiscard]] Box certain_box(std::int64_t k) const;
  /// True when x, and every point within `margin` of it, lies inside every region that may have
  /// been in force at the writers for the positions of step k-1 (the certain box and, for
  /// regions of balls, one ball of each).
  [[nodiscard]] bool certainly_inside(std::int64_t k, const Vec3& x, double margin = 0.0) const;

  [[nodiscard]] int id() const { return id_; }
  [[nodiscard]] const NodeCounters& counters() const { return counters_; }
  [[nodiscard]] const std::set<int>& dropped() const { return dropped_; }
  /// The checks of every peer sample and state before use (plausibility.hpp), and their counts.
  [[nodiscard]] const Plausibility& plausibility() const { return plausible_; }
  Plausibility& plausibility() { return plausible_; }
  [[nodiscard]] std::int64_t last_step() const { return last_step_; }
  /// Peers whose position (the announcement, or any later one) passed the checks. The start-up
  /// waits for all of them: counting writers instead let an unsecured forger speaking for a peer
  /// stand in for that peer's announcement, and step 0 then missed the real one.
  [[nodiscard]] std::size_t peers_announced() const { return announced_peers_.size(); }
  /// The peers whose position passed the checks at least once.
  [[nodiscard]] const std::set<int>& announced_peer_ids() const { return announced_peers_; }
  /// Debug log (CSV lines, docs/runtime.md): "cell,k,volume,n1;n2;..,gx,gy,gz" per step and
  /// "bitset,k,sender,sent_step,recipient" per received bitset. nullptr disables.
  void set_debug_log(std::ostream* os) { debug_ = os; }

 private:
  /// Drops `j` from the cells, or takes it back, after world_dead_ / link_lost_ changed.
  void update_drop(int j);
  /// The parts of step(): the clock and who is alive; the query (false: wait for replies); the
  /// positions and bitsets for the core; the core's step and the messages it makes.
  void begin(const runtime::StateMsg& state, double wall_s);
  bool positions_ready(std::int64_t k, const PositionFilter& filter, bool covered);
  void collect_positions(std::int64_t k, const PositionFilter& filter, AgentInput& in);
  void collect_bitsets(std::int64_t k, AgentInput& in);
  std::optional<StepResult> finish(const runtime::StateMsg& state, AgentInput in);
  void update_box(const PositionFilter& request, std::int64_t k);
  /// The flower rule's region for `request` (a union of balls) and whether it must replace the
  /// one in force.
  void update_flower_region(const PositionFilter& request, std::int64_t k);
  /// True when `request` lies inside every region that may have been in force for step k-1.
  [[nodiscard]] bool covered(std::int64_t k, const PositionFilter& request) const;
  /// How long [simulated s] a region takes to settle at the wall time per step seen lately.
  [[nodiscard]] double settle_window() const;
  /// Index in box_history_ of the newest box surely applied for the positions of step k-1.
  [[nodiscard]] std::size_t settled_index(std::int64_t k) const;
  /// The part of a request that can hold positions: clipped to Q grown by the region margin.
  [[nodiscard]] Box relevant(const PositionFilter& request) const;

  std::shared_ptr<const Scenario> world_;
  int id_;
  Mode mode_ = Mode::kLockstep;
  BoxPolicy policy_;
  LossPolicy loss_;
  AgentCore core_;
  PeerWatch peers_;
  Plausibility plausible_;
  runtime::PositionRegion region_;
  struct BoxEntry {
    std::int64_t set_at;  ///< step at whose end the box was set (the first box: before step 0)
    double stamp;         ///< [s] wall at the first step() call after it was set (+inf: not yet)
    runtime::PositionRegion region;
  };
  std::vector<BoxEntry> box_history_;         ///< newest last; pruned below the newest settled one
  std::map<std::int64_t, double> step_wall_;  ///< step -> wall [s] of its first step() call
  std::map<std::int64_t, PositionMsg> published_;  ///< own positions by step (the last few)
  struct Pending {
    runtime::PositionQueryMsg query;
    std::set<int> awaited;                             ///< peers alive at the query's state
    std::map<int, runtime::PositionReplyMsg> replies;  ///< responder -> reply
    bool abandoned = false;
  };
  std::optional<Pending> pending_;
  std::map<int, std::map<std::int64_t, PositionMsg>> positions_;  ///< sender -> step -> sample
  std::set<int> announced_peers_;                             ///< senders with an accepted position
  std::map<int, std::map<std::int64_t, BitsetMsg>> bitsets_;  ///< sender -> step -> sample
  std::set<int> dropped_;     ///< out of the cells: world_dead_ and link_lost_
  std::set<int> world_dead_;  ///< dead in the newest alive mask
  std::set<int> link_lost_;   ///< real time: the transport saw them go, not heard since
  std::map<int, std::int64_t> bitset_given_;  ///< real time: sender -> step of the newest merged
  std::int64_t last_step_ = -1;
  /// Lock-step: the request of each of the last few steps taken on the reader's cache (not on
  /// query replies), to recognise a sample that came too late for its step.
  std::map<std::int64_t, PositionFilter> cache_requests_;
  bool announced_ = false;
  bool rejoining_ = false;
  NodeCounters counters_;
  std::ostream* debug_ = nullptr;
  Vec3 generator_of_step_ =
      Vec3::Zero();  ///< own position of the last step (the next cell's generator)
};

/// The box [centre - half_width, centre + half_width] of a PositionFilter.
Box filter_box(const PositionFilter& f);
/// True when `inner` lies inside `outer`.
bool box_contains(const Box& outer, const Box& inner);

}  // namespace uavinspect::agent
