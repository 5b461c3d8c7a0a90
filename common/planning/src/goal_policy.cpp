// The goal policies of the goal-seeking laws: complete, greedy and centralised-tour.
// docs/algorithm.md, "The complete law" ("Goal", "Empty own cell", "Baselines"), says why.
#include "uavinspect/planning/goal_policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "uavinspect/planning/tour.hpp"

namespace uavinspect {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Own-cell targets (nearest by flight time) ordered into the cell tour at each re-choice.
constexpr std::size_t kCellTour = 32;
/// An idle UAV leaves a target to an owner closer than this fraction of its own distance.
constexpr double kLeaveToOwner = 0.5;
/// [m] how far outside the own cell a viewpoint may lie and still count as inside it.
constexpr double kInCell = 1e-6;

/// The open target whose viewpoint is nearest to x (squared straight-line distance; the lowest
/// index among equals) among those `keep` accepts; -1 when there is none.
template <typename Keep>
int nearest_open(const RoutingGraph& g, const OpenTargets& open, const Vec3& x, Keep keep) {
  double best = kInf;
  int found = -1;
  for (std::size_t l = 0; l < g.target_count(); ++l) {
    if (!open(l)) continue;
    const double dist = (g.viewpoint(l) - x).squaredNorm();
    if (dist < best && keep(l)) {
      best = dist;
      found = static_cast<int>(l);
    }
  }
  return found;
}

constexpr auto kAny = [](std::size_t) { return true; };

/// The graph path from p to the goal's viewpoint (empty for no goal or no connection).
std::vector<int> path_from(const RoutingGraph& g, const Vec3& p, int goal) {
  if (goal < 0) return {};
  const ShortestPaths sp = g.from_point(p);
  return sp.path_to(goal).nodes;
}

}  // namespace

// --- complete -----------------------------------------------------------------------------------

/// The own cell's targets (the kCellTour quickest) ordered as an open path from here.
struct CompleteGoal::CellTour {
  std::vector<int> cand;      ///< target ids
  std::vector<double> start;  ///< [m] flight time from here, as a distance at v_max
  std::vector<float> table;   ///< [m] cand.size()^2 routing-graph distances, row-major
  std::vector<int> order;     ///< visiting order (indices into cand)
};

GoalChoice CompleteGoal::choose(const GoalQuery& q) {
  // Estimated flight time along the routing graph, with the turn the current velocity needs;
  // own-cell targets first; with none, the target this UAV can claim soonest relative to its
  // current (Voronoi) owner.
  const ShortestPaths sp = graph_.from_point(q.p);
  std::vector<int> own;
  for (std::size_t l = 0; l < graph_.target_count(); ++l) {
    if (q.open(l) && std::isfinite(sp.dist[l]) && q.cell.contains(graph_.viewpoint(l), kInCell))
      own.push_back(static_cast<int>(l));
  }
  GoalChoice choice;
  bool any_path = false;
  if (!own.empty()) {
    // The first target of the cell tour is the goal; the second shapes the speed through it.
    const CellTour tour = order_own_cell(sp, q, own);
    choice.goal = tour.cand[static_cast<std::size_t>(tour.order[0])];
    if (tour.order.size() > 1) choice.next = tour.cand[static_cast<std::size_t>(tour.order[1])];
    keep_previous(tour, q, choice);
  } else {
    choice.goal = claim_elsewhere(sp, q, any_path);
  }
  if (choice.goal < 0 && !any_path && own.empty()) {
    // Open targets remain but none is connected to here in the graph (the UAV was pushed into
    // a pocket the graph does not reach): fly straight at the nearest one; the safety filter
    // keeps the flight clear, and the stuck rule moves on if it cannot get there.
    choice.goal = nearest_open(graph_, q.open, q.p, kAny);
  }
  if (choice.goal >= 0) choice.path = sp.path_to(choice.goal).nodes;
  return choice;
}

double CompleteGoal::flight_time(const ShortestPaths& sp, const GoalQuery& q, std::size_t l) const {
  // The direction of the first leg of the path to l.
  int x = static_cast<int>(l);
  for (int guard = 0; guard < 100000 && sp.parent[static_cast<std::size_t>(x)] >= 0; ++guard)
    x = sp.parent[static_cast<std::size_t>(x)];
  const Vec3 leg = graph_.node(x) - q.p;
  const double n = leg.norm();
  const Vec3 dir = n > 1e-9 ? Vec3(leg / n) : Vec3::Zero();
  return sp.dist[l] / config_.v_max + (config_.v_max * dir - q.v).norm() / config_.a_max;
}

CompleteGoal::CellTour CompleteGoal::order_own_cell(const ShortestPaths& sp, const GoalQuery& q,
                                                    const std::vector<int>& own) const {
  // The kCellTour nearest by flight time, ordered as an open path from here: nearest neighbour
  // + 2-opt + Or-opt on routing-graph distances.
  std::vector<std::pair<double, int>> ranked;
  ranked.reserve(own.size());
  for (const int l : own) ranked.emplace_back(flight_time(sp, q, static_cast<std::size_t>(l)), l);
  const std::size_t m = std::min<std::size_t>(ranked.size(), kCellTour);
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(m), ranked.end());
  CellTour tour;
  tour.cand.resize(m);
  tour.start.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    tour.cand[k] = ranked[k].second;
    tour.start[k] = ranked[k].first * config_.v_max;  // flight time back to metres
  }
  tour.table.assign(m * m, 0.0F);
  for (std::size_t a = 0; a < m; ++a) {
    const std::vector<double> da = graph_.distances_to(tour.cand[a], tour.cand);
    for (std::size_t b = 0; b < m; ++b)
      tour.table[a * m + b] = static_cast<float>(std::isfinite(da[b]) ? da[b] : 1e7);
  }
  tour.order = order_open_path(tour.table, tour.start, 20);
  return tour;
}

void CompleteGoal::keep_previous(const CellTour& tour, const GoalQuery& q,
                                 GoalChoice& choice) const {
  // Hysteresis: keep the previous goal while visiting it first costs little more.
  const std::vector<int>& cand = tour.cand;
  const auto it = std::find(cand.begin(), cand.end(), q.previous);
  if (q.previous < 0 || q.previous == choice.goal || it == cand.end()) return;
  const std::size_t m = cand.size();
  const auto pk = static_cast<std::size_t>(it - cand.begin());
  const auto path_cost = [&](const std::vector<int>& ord) {
    double cost = tour.start[static_cast<std::size_t>(ord[0])];
    for (std::size_t k = 1; k < ord.size(); ++k)
      cost +=
          tour.table[static_cast<std::size_t>(ord[k - 1]) * m + static_cast<std::size_t>(ord[k])];
    return cost;
  };
  std::vector<int> alt{static_cast<int>(pk)};
  for (const int o : tour.order)
    if (o != static_cast<int>(pk)) alt.push_back(o);
  if (path_cost(alt) <= path_cost(tour.order) + config_.v_max * config_.replan_period) {
    choice.goal = q.previous;
    choice.next = alt.size() > 1 ? cand[static_cast<std::size_t>(alt[1])] : -1;
  }
}

int CompleteGoal::claim_elsewhere(const ShortestPaths& sp, const GoalQuery& q,
                                  bool& any_path) const {
  // Nothing in the own cell: help where this UAV can claim a target soonest relative to its
  // owner (the nearest other UAV known), but leave a target to an owner at least twice as
  // close (it will be there first; crowding round the last targets only blocks everyone).
  double best = kInf;
  int goal = -1;
  for (std::size_t l = 0; l < graph_.target_count(); ++l) {
    if (!q.open(l) || !std::isfinite(sp.dist[l])) continue;
    any_path = true;
    double owner = kInf;
    for (const Vec3& o : q.others) owner = std::min(owner, (o - graph_.viewpoint(l)).norm());
    if (!std::isfinite(owner)) owner = 0.0;
    if (owner > 0.0 && owner < kLeaveToOwner * (graph_.viewpoint(l) - q.p).norm()) continue;
    const double s = flight_time(sp, q, l) - config_.claim_weight * owner / config_.v_max;
    if (s < best) {
      best = s;
      goal = static_cast<int>(l);
    }
  }
  return goal;
}

// --- greedy -------------------------------------------------------------------------------------

GoalChoice GreedyGoal::choose(const GoalQuery& q) {
  const auto in_cell = [&](std::size_t l) { return q.cell.contains(graph_.viewpoint(l), kInCell); };
  // Nearest open projected target (straight-line distance) in the own cell; with none there,
  // the nearest anywhere.
  GoalChoice choice;
  choice.goal = nearest_open(graph_, q.open, q.p, in_cell);
  if (choice.goal < 0) choice.goal = nearest_open(graph_, q.open, q.p, kAny);
  if (choice.goal < 0) return choice;
  choice.path = path_from(graph_, q.p, choice.goal);
  // The tracker's speed through the goal needs the target expected next: the nearest open
  // own-cell target to the goal (the greedy rule applied from there).
  const auto goal = static_cast<std::size_t>(choice.goal);
  choice.next = nearest_open(graph_, q.open, graph_.viewpoint(goal),
                             [&](std::size_t l) { return l != goal && in_cell(l); });
  return choice;
}

// --- centralised tour ---------------------------------------------------------------------------

GoalChoice TourGoal::choose(const GoalQuery& q) {
  while (pos_ < route_.size() && q.open.inspected(static_cast<std::size_t>(route_[pos_]))) ++pos_;
  GoalChoice choice;
  for (std::size_t k = pos_; k < route_.size(); ++k) {
    if (!q.open(static_cast<std::size_t>(route_[k]))) continue;
    if (choice.goal < 0) {
      choice.goal = route_[k];
    } else {
      choice.next = route_[k];
      break;
    }
  }
  choice.path = path_from(graph_, q.p, choice.goal);
  return choice;
}

// --- the factory --------------------------------------------------------------------------------

std::unique_ptr<GoalPolicy> make_goal_policy(const PlanningView& view, const RoutingGraph& graph,
                                             int id) {
  switch (view.config.law) {
    case LawVariant::kComplete:
      return std::make_unique<CompleteGoal>(view.config, graph);
    case LawVariant::kGreedy:
      return std::make_unique<GreedyGoal>(graph);
    case LawVariant::kCentralisedTour: {
      const auto uav = static_cast<std::size_t>(id);
      if (view.tour != nullptr) return std::make_unique<TourGoal>(graph, view.tour->routes.at(uav));
      const TourPlan plan = plan_centralised_tours(graph, view.starts);
      return std::make_unique<TourGoal>(graph, plan.routes.at(uav));
    }
    case LawVariant::kPaperLiteral:
    case LawVariant::kPaperNormalised:
      break;
  }
  throw std::invalid_argument(std::string("make_goal_policy: law ") + to_string(view.config.law) +
                              " has no goal layer");
}

}  // namespace uavinspect
