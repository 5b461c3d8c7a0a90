#pragma once
/// @file complete_law.hpp The default control law ("complete"): the paper's structure (Voronoi
/// partition, Gaussian density on projected targets, neighbour bitsets, PD tracking) plus what
/// completion and safety need; and the two comparison baselines that share its tracker and
/// safety filter ("greedy", "centralised-tour"). docs/algorithm.md ("The complete law")
/// describes each addition and why.
///
/// Layers, per step, for one UAV (all inputs local: own state, own cell, own bitset, and the
/// positions its transport delivered):
///  1. goal: a projected target to inspect, chosen by the law's GoalPolicy (goal_policy.hpp;
///     complete: own-cell targets by estimated flight time, or, with none in the cell, the target
///     where this UAV's claim beats its owner's most; greedy: the nearest own-cell target; tour:
///     the next one of the precomputed route), reached along a shortest path of the RoutingGraph
///     (clear of the real surface); shared by the laws: the stall rule and the corner cut;
///  2. tracking: a desired velocity along the path (speed profile that brakes with a fraction
///     of a_max before the goal), followed by u = (v_cmd - v) / dt, the PD law of eq. (15) with
///     the position error shaped by the profile;
///  3. safety filter: v_cmd = the velocity nearest the desired one that satisfies braking
///     constraints towards the real surface, Q's faces and every known UAV (exact small QP),
///     then |u| <= a_max and |v| <= v_max.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "uavinspect/geometry/voronoi.hpp"
#include "uavinspect/paper/dynamics.hpp"
#include "uavinspect/paper/inspection.hpp"
#include "uavinspect/planning/planning_view.hpp"
#include "uavinspect/planning/routing.hpp"
#include "uavinspect/planning/velocity_filter.hpp"

namespace uavinspect {

/// True for the laws that CompleteLaw handles (complete, greedy, centralised-tour).
bool uses_goal_layer(LawVariant law);

/// The RoutingGraph options a scenario's config implies (clearance_margin + complete.plan_buffer,
/// viewpoints within 0.8 of the inspection distance, Q inset 1.5 m).
RoutingOptions routing_options(const ScenarioConfig& config, double inspection_distance);

/// The camera rule's demand on the viewpoints (RoutingGraph's `view`); none under the radius
/// rules.
std::optional<ViewRequirement> view_requirement(const ScenarioConfig& config,
                                                std::span<const Vec3> points,
                                                std::span<const Vec3> normals);

/// A peer's published position as the law sees it (the agent's PositionMsg, converted).
struct PeerFix {
  int id = 0;
  double t = 0.0;         ///< [s] simulated time of the fix
  Vec3 p = Vec3::Zero();  ///< [m] earth frame
};

/// A UAV seen by the own UAV's proximity sensor (the world's ground truth within the sensing
/// radius, docs/runtime.md "Failure handling"), handed to the law only for a peer whose
/// communicated position is missing (silent, dead or cut off), so that separation does not
/// depend on communication.
struct SensedPeer {
  int id = 0;
  double t = 0.0;          ///< [s] simulated time of the measurement
  Vec3 p = Vec3::Zero();   ///< [m] earth frame
  Vec3 v = Vec3::Zero();   ///< [m/s] earth frame
  bool cooperates = true;  ///< false: dead in the world's view (it brakes and holds, it does
                           ///< not yield), so this UAV keeps the whole separation itself
};

/// A lost peer as an obstacle: the region it can reach from its last known state while its
/// vehicle brakes (the world's failsafe), the capsule of radius `radius` around the segment
/// [from, to]. Kept until the world reports the peer alive again (or it is sensed instead).
struct LostPeer {
  int id = 0;
  Vec3 from = Vec3::Zero();  ///< [m] last known position
  Vec3 to = Vec3::Zero();    ///< [m] where braking from the last known velocity stops
  double radius = 0.0;       ///< [m] what the hold before the brake may add
  bool hard = true;          ///< dead (true) or only silent (false: it may fly elsewhere)
};

/// What one step of the law is given: all local (own state, own cell, the positions delivered).
struct LawInput {
  double t = 0.0;                  ///< [s] simulated time of the measurement
  KinematicState measured;         ///< own measured state
  std::span<const PeerFix> peers;  ///< positions the transport delivered this step
  const VoronoiCell& cell;         ///< V_i of this step (eq. (8))
  /// M_V and C_V of eq. (11) (C_V: the fallback when M_V ~ 0), integrated on the first call:
  /// the integrals are most of an agent step's cost, and the law needs them only without a goal.
  std::function<std::pair<double, Vec3>()> moments;
  std::span<const SensedPeer> sensed;  ///< peers without a usable position, sensed on board
  std::span<const LostPeer> lost;      ///< lost peers not sensed: their braking regions
  /// Real time: a peer's autopilot may brake at a_max at any step (the failsafe when its
  /// commands are late), so the pair envelopes also keep the room to stop behind a braking peer.
  bool peers_may_brake = false;
};

struct LawOutput {
  Vec3 u = Vec3::Zero();           ///< command [m/s^2], earth frame
  Vec3 attraction = Vec3::Zero();  ///< the tracking term (within the limits)
  Vec3 repulsion = Vec3::Zero();   ///< what the safety filter changed
};

class GoalPolicy;

class CompleteLaw {
 public:
  /// Builds (or takes from the view) the routing graph and the goal policy of view.config.law
  /// (make_goal_policy). Precondition: uses_goal_layer(view.config.law). `view` must outlive the
  /// law.
  CompleteLaw(const PlanningView& view, int id);
  ~CompleteLaw();
  CompleteLaw(const CompleteLaw&) = delete;
  CompleteLaw& operator=(const CompleteLaw&) = delete;
  /// Re-weights b_l before the density integrals (hook for density shaping; the complete law
  /// keeps the paper's b_l, see docs/algorithm.md).
  void shape_weights(const InspectionBits& bits, std::vector<double>& weights) const;
  /// The command for this step, with the tracking term and what the safety filter changed.
  LawOutput command(const LawInput& in, const InspectionBits& bits);

  /// Target currently flown to (-1: none).
  [[nodiscard]] int goal() const { return goal_; }
  /// Safety-filter steps whose constraint set had no solution (best effort was applied).
  [[nodiscard]] std::size_t infeasible_steps() const { return infeasible_; }
  /// Steps at which the next-step check overrode the filtered command.
  [[nodiscard]] std::size_t guard_steps() const { return guard_steps_; }

 private:
  struct Neighbour {
    Vec3 p = Vec3::Zero();
    double t = 0.0;
    Vec3 v = Vec3::Zero();
    bool has_v = false;
  };
  /// The braking envelopes of one step's constraints.
  struct Envelope {
    double decel = 0.0;        ///< [m/s^2] the deceleration the envelopes assume
    double speed = 0.0;        ///< [m/s] |v|
    double never = 0.0;        ///< [m/s] bounds at or below this can never bind below v_max
    double step_travel = 0.0;  ///< [m] the most the UAV moves in one step
  };
  void update_neighbours(const LawInput& in);

  // Goal layer and tracking (the goal itself comes from policy_).
  /// The velocity the tracker asks for: re-chooses the goal when due, applies the stall rule,
  /// and falls back to the centroidal law with no goal.
  [[nodiscard]] Vec3 desired_velocity(const LawInput& in, const InspectionBits& bits);
  void choose_goal(const LawInput& in, const InspectionBits& bits);
  /// Moves the last waypoint towards the line to the next target (the corner cut).
  void cut_corner(const Vec3& p);
  /// The stall rule: true when the goal should be given up (updates the progress record).
  [[nodiscard]] bool stalled(double t, const Vec3& v);
  [[nodiscard]] Vec3 centroidal_reference(const LawInput& in) const;
  [[nodiscard]] Vec3 track(const Vec3& p, const Vec3& v);
  void clear_waypoints();
  void push_waypoint(int node);

  // Safety filter and limits.
  [[nodiscard]] std::vector<VelocityConstraint> constraints(const LawInput& in,
                                                            const Vec3& v_des) const;
  void surface_constraints(const KinematicState& state, const Vec3& v_des, const Envelope& e,
                           std::vector<VelocityConstraint>& out) const;
  void region_constraints(const Vec3& p, const Envelope& e,
                          std::vector<VelocityConstraint>& out) const;
  void uav_constraints(const LawInput& in, const Envelope& e,
                       std::vector<VelocityConstraint>& out) const;
  /// Separation constraints for the sensed and the lost peers of `in` (none in a run where every
  /// peer is heard: the inputs are empty then).
  /// The bound on n.v that keeps the room to stop behind a peer at velocity vj braking at a_max
  /// from now on (real time only; -inf otherwise).
  [[nodiscard]] double stop_behind(const LawInput& in, const Vec3& n, const Vec3& vj, double room,
                                   double decel) const;
  void unheard_constraints(const LawInput& in, std::vector<VelocityConstraint>& out) const;
  /// Braking constraint for the first inside-W point along `dir` within the braking horizon.
  bool inside_constraint(const Vec3& p, const Vec3& dir, double speed,
                         VelocityConstraint& out) const;
  /// v_cmd: the nearest velocity to v_des within `cs`, which gains the inside() probes along it.
  [[nodiscard]] Vec3 filtered_velocity(const KinematicState& state, const Vec3& v_des,
                                       std::vector<VelocityConstraint>& cs);
  /// The velocity one step of at most a_max reaches from v towards v_cmd, safe part first.
  [[nodiscard]] Vec3 step_towards(const Vec3& v, const Vec3& v_cmd,
                                  const std::vector<VelocityConstraint>& cs) const;
  /// The command to v_next, unless the next-step check finds a safer one.
  [[nodiscard]] Vec3 guarded_command(const KinematicState& state, const Vec3& v_next,
                                     const std::vector<VelocityConstraint>& cs);

  PlanningView view_;
  int id_;
  const RoutingGraph* graph_ = nullptr;
  std::unique_ptr<RoutingGraph> own_graph_;  ///< when the view carries none (hand-built scenarios)
  std::unique_ptr<GoalPolicy> policy_;       ///< the goal layer of view_.config.law
  int goal_ = -1;
  int next_ = -1;                ///< expected target after the goal (speed at the goal)
  std::vector<Vec3> waypoints_;  ///< path to the goal's viewpoint
  /// [m] per waypoint, the clearance the routing graph kept on the edge into it (lower for a
  /// fallback viewpoint, RoutingGraph::node_clearance); the tracker's line-of-sight test uses it.
  std::vector<double> waypoint_clear_;
  double next_replan_ = -1.0;      ///< [s]
  double progress_ = 0.0;          ///< [m] remaining path length to the goal
  double progress_best_ = 1e300;   ///< [m] shortest remaining path length seen for this goal
  double progress_time_ = 0.0;     ///< [s] when it last improved by 1 m
  std::map<int, double> blocked_;  ///< target -> time until which it is not chosen
  std::map<int, Neighbour> neighbours_;
  double t_ = 0.0;
  std::size_t infeasible_ = 0;
  std::size_t guard_steps_ = 0;
};

}  // namespace uavinspect
