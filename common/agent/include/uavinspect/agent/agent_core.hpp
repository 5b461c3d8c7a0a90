#pragma once
/// @file agent_core.hpp The per-agent step of Algorithm 1: what one UAV computes each control
/// step from its own measured state and its neighbours' messages. The same class runs inside the
/// in-process mission runner and inside the agent process (behind a DDS adapter), so an
/// in-process run is the exact reference for a distributed one.
///
/// Message timing (docs/architecture.md): messages an agent receives at step k were sent at
/// step k-1. Every agent builds its cell at step k from the positions published at step k-1
/// (its own included), so the team's cells at a step are one consistent Voronoi partition;
/// the control then uses the fresh measured state of step k.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "uavinspect/density/density.hpp"
#include "uavinspect/geometry/box.hpp"
#include "uavinspect/geometry/voronoi.hpp"
#include "uavinspect/paper/dynamics.hpp"
#include "uavinspect/paper/inspection.hpp"
#include "uavinspect/planning/complete_law.hpp"
#include "uavinspect/scenario/camera_rule.hpp"
#include "uavinspect/scenario/scenario.hpp"

namespace uavinspect {

/// A UAV's shared position (topic "position"): sender id, the step it was measured at, position.
struct PositionMsg {
  int sender = 0;
  std::int64_t step = -1;        ///< -1: the announcement before step 0
  double t = 0.0;                ///< [s] simulated time of the measurement
  Vec3 position = Vec3::Zero();  ///< [m] earth frame
  std::uint32_t seq = 0;         ///< the writer's sample number (transport/sequence.hpp); 0: unset
};

/// A UAV's inspection-status set (topic "bitset"), addressed to its Voronoi neighbours.
struct BitsetMsg {
  int sender = 0;
  std::int64_t step = 0;
  double t = 0.0;
  std::vector<std::uint64_t> words;  ///< bit l = target l inspected
  std::uint32_t count = 0;           ///< inspected targets (check against words)
  std::uint32_t version = 0;         ///< increases whenever the sender's set changes
  std::vector<int> recipients;       ///< the sender's Voronoi neighbours when it was sent
  /// The writer's sample number on the link to the one recipient of a sample in transit (each
  /// recipient's link counts on its own); 0: unset.
  std::uint32_t seq = 0;
};

struct AgentInput {
  std::int64_t step = 0;
  double t = 0.0;                      ///< [s] simulated time of the measurement
  KinematicState measured;             ///< own measured state at step `step`
  CameraPose camera;                   ///< own measured heading and gimbal pitch [rad]
  std::vector<PositionMsg> positions;  ///< what the position filter let through (sent at step-1)
  std::vector<BitsetMsg> bitsets;      ///< bitsets addressed to this agent (sent at step-1)
  /// Peers without a usable position this step that the UAV senses on board, and lost peers as
  /// obstacles (complete_law.hpp); only the separation constraints read them. Empty whenever
  /// every peer is heard, so they change nothing in such a run.
  std::vector<SensedPeer> sensed;
  std::vector<LostPeer> lost;
  bool peers_may_brake = false;  ///< real time (LawInput::peers_may_brake)
};

/// A ball of the flower rule's request (PositionFilter::balls).
struct FilterBall {
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;  ///< [m]
};

/// True when `inner` lies inside `outer` shrunk by `shrink` [m].
inline bool ball_inside(const FilterBall& inner, const FilterBall& outer, double shrink = 0.0) {
  return (inner.centre - outer.centre).norm() + inner.radius <= outer.radius - shrink;
}

/// What the agent asks of the transport for the next step: positions inside the axis-aligned box
/// centre +- half_width (a superset of the ball of radius R of Cortes et al.'s adaptive-radius
/// rule), and bitsets addressed to its id. Under the flower rule (exchange.positions: flower,
/// docs/algorithm.md "Which positions an agent needs") a position must also lie inside one of
/// `balls`: the balls through the own generator centred at the cell's vertices, grown by a
/// margin. No generator outside them can cut the cell.
struct PositionFilter {
  Vec3 centre = Vec3::Zero();
  double half_width = 0.0;        ///< [m]
  bool flower = false;            ///< also inside one of `balls` (none: nothing passes)
  std::vector<FilterBall> balls;  ///< the flower rule's balls, each inside the box
  [[nodiscard]] bool passes(const Vec3& x) const {
    if (!((x - centre).cwiseAbs().array() <= half_width).all()) return false;
    if (!flower) return true;
    return std::any_of(balls.begin(), balls.end(), [&](const FilterBall& b) {
      return (x - b.centre).squaredNorm() <= b.radius * b.radius;
    });
  }
  /// The smallest axis-aligned box holding every position that passes (lo > hi: none does).
  [[nodiscard]] Box bounds() const;
  /// The filter with the box and every ball shrunk by d >= 0 [m] (balls that vanish dropped).
  [[nodiscard]] PositionFilter shrunk(double d) const;
};

struct AgentDiagnostics {
  VoronoiCell cell;  ///< V_i used this step (built from step-1 positions)
  /// The cell integrals below were computed this step: always under the paper's laws; under the
  /// goal-layer laws on the cost-sample steps (simulation.cost_period) and when the law, without
  /// a goal, fell back to the centroid. Otherwise `integrals` and `centroid` are zero.
  bool integrated = false;
  CellIntegrals integrals;          ///< M_V, first moment, cost of eq. (9) for this cell
  Vec3 centroid = Vec3::Zero();     ///< C_V (or the fallback when M_V ~ 0)
  Vec3 attraction = Vec3::Zero();   ///< u_c, eq. (15)
  Vec3 repulsion = Vec3::Zero();    ///< u_o, eq. (19)
  std::size_t newly_inspected = 0;  ///< by this agent's own flight this step
  std::size_t merged = 0;           ///< new bits learned from neighbours this step
  double needed_radius = 0.0;       ///< 2 max |p_i - vertex|: generators beyond cannot cut V_i
  bool radius_sufficient = true;    ///< the filter in force covered needed_radius
};

struct AgentOutput {
  Vec3 u = Vec3::Zero();  ///< command [m/s^2], earth frame, eq. (18)
  /// The camera (camera rule only; 0 and the gimbal as measured otherwise): yaw rate [rad/s]
  /// and gimbal pitch [rad] that point it at the goal, or the nearest target left.
  double yaw_rate = 0.0;
  double gimbal_pitch = 0.0;
  PositionMsg position;             ///< always published
  std::optional<BitsetMsg> bitset;  ///< published when changed, on a new neighbour, or periodically
  PositionFilter filter;            ///< positions wanted at the next step
  AgentDiagnostics diag;
};

/// One UAV's controller. Deterministic: the same inputs give bit-identical outputs.

class AgentCore {
 public:
  AgentCore(std::shared_ptr<const Scenario> world, int id);
  ~AgentCore();
  AgentCore(AgentCore&&) noexcept;
  AgentCore& operator=(AgentCore&&) noexcept;

  /// The position announcement before step 0 (step = -1), so every agent can build its first
  /// cell. Also sets the initial filter (all of Q: nothing is known yet).
  PositionMsg announce(const KinematicState& initial);
  /// One step of Algorithm 1 (lines 2-9). Messages older than step-1 are ignored.
  AgentOutput step(const AgentInput& in);

  [[nodiscard]] int id() const { return id_; }
  [[nodiscard]] const InspectionBits& bits() const { return bits_; }
  [[nodiscard]] const PositionFilter& filter() const { return filter_; }
  /// Bitset messages rejected as malformed so far.
  [[nodiscard]] std::size_t malformed_messages() const { return malformed_; }
  /// Neighbours lost (e.g. liveliness lost in the distributed runtime) are dropped from the next
  /// cell; their last position is not used again.
  void drop_neighbour(int id);
  /// A dropped neighbour that is back (the world readmitted it): its positions and bitsets count
  /// again from the next step.
  void readmit_neighbour(int id);

 private:
  // The parts of step(), in their order (Algorithm 1's line numbers in agent_core.cpp).
  [[nodiscard]] bool dropped(int id) const;
  void merge_bitsets(const AgentInput& in, AgentDiagnostics& d);
  void build_cell(const AgentInput& in, AgentDiagnostics& d);
  void integrate(AgentDiagnostics& d);
  Vec3 command(const AgentInput& in, AgentDiagnostics& d);
  void publish(const AgentInput& in, AgentOutput& out);
  /// The position filter for the next step (adaptive radius).
  void adapt_filter(const AgentInput& in, const AgentDiagnostics& d);
  /// The flower rule: the delivered peers' fixes and velocities (fixes_).
  void track_fixes(const AgentInput& in);

  std::shared_ptr<const Scenario> world_;
  int id_;
  InspectionBits bits_;
  GaussianField field_;
  IntegrationOptions integration_;
  ExclusionFn exclusion_;
  PositionFilter filter_;
  bool flower_retry_ = false;  ///< filter_ is the flower rule's wider retry after a miss
  struct Fix {
    double t = 0.0;
    Vec3 p = Vec3::Zero();
    Vec3 v = Vec3::Zero();
    bool has_v = false;
  };
  std::unordered_map<int, Fix> fixes_;  ///< flower rule: the peers' newest fixes and velocities
  Vec3 generator_ = Vec3::Zero();       ///< own position published at the previous step
  Vec3 last_position_ = Vec3::Zero();
  bool have_last_ = false;
  std::uint32_t version_ = 0;
  std::int64_t last_bitset_step_ = -1000000;
  std::vector<int> neighbours_;  ///< N_i of the previous step
  std::vector<int> dropped_;
  std::vector<Generator> others_;  ///< generators of the current step
  std::size_t malformed_ = 0;
  std::unique_ptr<CompleteLaw> complete_;  ///< set for complete, greedy, centralised-tour
  std::vector<PeerFix> peers_;             ///< the delivered positions as the law sees them
};

/// Steps between periodic bitset publications (1 s of simulated time at dt).
std::int64_t bitset_period_steps(double dt);

/// Steps between the goal-layer laws' cost samples: simulation.cost_period in steps of dt (at
/// least 1). A step k samples when k is a multiple of it, the same steps for every agent.
std::int64_t cost_period_steps(const ScenarioConfig& c);

}  // namespace uavinspect
