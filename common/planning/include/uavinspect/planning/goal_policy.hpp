#pragma once
/// @file goal_policy.hpp The goal layer of the goal-seeking laws: one policy per law, each
/// choosing the projected target a UAV flies to next. CompleteLaw (complete_law.hpp) owns one
/// policy and shares everything else between the laws: the tracker, the stall rule, the corner
/// cut and the safety filter. A new goal-seeking law is a new GoalPolicy plus its case in
/// make_goal_policy() (and in uses_goal_layer()). docs/algorithm.md ("The complete law") says
/// what each rule is for.
#include <map>
#include <memory>
#include <span>
#include <vector>

#include "uavinspect/geometry/polytope.hpp"
#include "uavinspect/paper/inspection.hpp"
#include "uavinspect/planning/planning_view.hpp"
#include "uavinspect/planning/routing.hpp"

namespace uavinspect {

/// The targets a policy may choose at time t: not inspected in the own (merged) bitset, with a
/// reachable viewpoint, and not blocked by the stall rule (target -> time it is blocked until).
class OpenTargets {
 public:
  OpenTargets(const RoutingGraph& graph, const InspectionBits& bits,
              const std::map<int, double>& blocked, double t)
      : graph_(graph), bits_(bits), blocked_(blocked), t_(t) {}
  [[nodiscard]] bool operator()(std::size_t l) const {
    if (bits_.inspected(l) || !graph_.reachable(l)) return false;
    const auto b = blocked_.find(static_cast<int>(l));
    return b == blocked_.end() || b->second <= t_;
  }
  /// Inspected in the own bitset (whether or not reachable or blocked).
  [[nodiscard]] bool inspected(std::size_t l) const { return bits_.inspected(l); }

 private:
  const RoutingGraph& graph_;
  const InspectionBits& bits_;
  const std::map<int, double>& blocked_;
  double t_;
};

/// What a policy reads when it re-chooses: all local to the UAV.
struct GoalQuery {
  Vec3 p = Vec3::Zero();         ///< [m] own measured position
  Vec3 v = Vec3::Zero();         ///< [m/s] own measured velocity
  const ConvexPolytope& cell;    ///< own Voronoi cell V_i (eq. (8))
  std::span<const Vec3> others;  ///< last known positions of the other UAVs heard from
  int previous = -1;             ///< the goal before this re-choice (-1: none)
  const OpenTargets& open;
};

/// A policy's choice: the target to fly to (-1: none), the target expected after it (-1: none;
/// it shapes the speed through the goal) and the routing-graph nodes from here to the goal's
/// viewpoint (empty when the graph does not connect them: the tracker then flies straight).
struct GoalChoice {
  int goal = -1;
  int next = -1;
  std::vector<int> path;
};

class GoalPolicy {
 public:
  virtual ~GoalPolicy() = default;
  /// Chooses the goal; called at the first step, every replan_period, when the goal is inspected
  /// and when the stall rule gives it up.
  virtual GoalChoice choose(const GoalQuery& q) = 0;
  /// True when the goal is also re-chosen as soon as its viewpoint leaves the own cell.
  [[nodiscard]] virtual bool rechoose_outside_cell() const { return false; }
};

/// The complete law's goal: own-cell targets ordered by estimated flight time into a short open
/// tour (with hysteresis); with none in the own cell, the target where this UAV's claim beats
/// its owner's most; with no graph connection at all, the nearest open target.
class CompleteGoal final : public GoalPolicy {
 public:
  CompleteGoal(const ScenarioConfig& config, const RoutingGraph& graph)
      : config_(config), graph_(graph) {}
  GoalChoice choose(const GoalQuery& q) override;

 private:
  struct CellTour;
  [[nodiscard]] double flight_time(const ShortestPaths& sp, const GoalQuery& q,
                                   std::size_t l) const;
  [[nodiscard]] CellTour order_own_cell(const ShortestPaths& sp, const GoalQuery& q,
                                        const std::vector<int>& own) const;
  void keep_previous(const CellTour& tour, const GoalQuery& q, GoalChoice& choice) const;
  [[nodiscard]] int claim_elsewhere(const ShortestPaths& sp, const GoalQuery& q,
                                    bool& any_path) const;

  const ScenarioConfig& config_;
  const RoutingGraph& graph_;
};

/// Baseline "greedy": the nearest (straight-line) open viewpoint in the own cell, else the
/// nearest anywhere; re-chosen also when the goal's viewpoint leaves the own cell.
class GreedyGoal final : public GoalPolicy {
 public:
  explicit GreedyGoal(const RoutingGraph& graph) : graph_(graph) {}
  GoalChoice choose(const GoalQuery& q) override;
  [[nodiscard]] bool rechoose_outside_cell() const override { return true; }

 private:
  const RoutingGraph& graph_;
};

/// Baseline "centralised-tour": the next open target of this UAV's precomputed route (tour.hpp).
class TourGoal final : public GoalPolicy {
 public:
  TourGoal(const RoutingGraph& graph, std::vector<int> route)
      : graph_(graph), route_(std::move(route)) {}
  GoalChoice choose(const GoalQuery& q) override;

 private:
  const RoutingGraph& graph_;
  std::vector<int> route_;  ///< this UAV's targets in order
  std::size_t pos_ = 0;     ///< route_[.. pos_) are inspected
};

/// The policy of view.config.law for UAV `id`; for centralised-tour its route is taken from
/// view.tour or, without one, planned here. Precondition: uses_goal_layer(view.config.law).
/// `view` and `graph` must outlive the policy.
std::unique_ptr<GoalPolicy> make_goal_policy(const PlanningView& view, const RoutingGraph& graph,
                                             int id);

}  // namespace uavinspect
