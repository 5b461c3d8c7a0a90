// The complete law and the greedy / centralised-tour baselines: goal layer, path tracking and the
// filtered step. docs/algorithm.md, "The complete law", explains every part; the safety filter's
// constraints are in complete_law_constraints.cpp.
#include "uavinspect/planning/complete_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "uavinspect/paper/control.hpp"
#include "uavinspect/planning/goal_policy.hpp"

namespace uavinspect {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// [m] the next-step check wants at least this much beyond the clearance margin.
constexpr double kGuardSlack = 0.05;
/// [m] a waypoint this close is passed even when the next one is not yet in clear sight.
constexpr double kWaypointReached = 1.0;

/// Unit vector perpendicular to n, horizontal when possible ("keep right" for head-on meetings).
Vec3 right_of(const Vec3& n) {
  Vec3 r = n.cross(Vec3::UnitZ());
  if (r.norm() < 1e-6) r = n.cross(Vec3::UnitX());
  return r.normalized();
}

/// Head-on meetings: a UAV constraint that binds gets a small "keep right" bias so that two
/// UAVs whose paths cross slide past each other instead of stopping nose to nose.
void keep_right(const std::vector<VelocityConstraint>& cs, double v_max, Vec3& v_des) {
  for (const auto& k : cs) {
    if (!k.hard && k.normal.dot(v_des) < k.bound) {
      v_des += 0.15 * v_max * right_of(k.normal);
      break;
    }
  }
}

/// Under the camera rule a target counts only where a camera sees it (the viewpoint), not
/// anywhere within the inspection distance of its projection.
bool camera_rule(const ScenarioConfig& c) { return c.inspection_rule == InspectionRule::kCamera; }

}  // namespace

bool uses_goal_layer(LawVariant law) {
  return law == LawVariant::kComplete || law == LawVariant::kGreedy ||
         law == LawVariant::kCentralisedTour;
}

RoutingOptions routing_options(const ScenarioConfig& c, double inspection_distance) {
  RoutingOptions o;
  o.clearance = c.clearance_margin + c.plan_buffer;
  o.region_inset = 1.5;
  o.viewpoint_reach = 0.8 * inspection_distance;
  o.viewpoint_reach_max = 0.95 * inspection_distance;
  // Fallback viewpoints just above the safety filter's floor, so that it does not push the UAV
  // off them.
  o.min_clearance = std::min(o.clearance, c.clearance_margin + c.guard_buffer + 0.3);
  return o;
}

std::optional<ViewRequirement> view_requirement(const ScenarioConfig& c,
                                                std::span<const Vec3> points,
                                                std::span<const Vec3> normals) {
  if (c.inspection_rule != InspectionRule::kCamera) return std::nullopt;
  return ViewRequirement{c.camera, points, normals};
}

CompleteLaw::CompleteLaw(const PlanningView& view, int id) : view_(view), id_(id) {
  if (view_.routing != nullptr) {
    graph_ = view_.routing;
  } else {
    const std::optional<ViewRequirement> camera =
        view_requirement(view_.config, view_.points, view_.normals);
    own_graph_ =
        std::make_unique<RoutingGraph>(view_.surface, view_.config.region, view_.projected,
                                       routing_options(view_.config, view_.inspection_radius),
                                       nullptr, camera ? &*camera : nullptr);
    graph_ = own_graph_.get();
  }
  policy_ = make_goal_policy(view_, *graph_, id);
}

CompleteLaw::~CompleteLaw() = default;

void CompleteLaw::shape_weights(const InspectionBits& /*bits*/, std::vector<double>& /*w*/) const {}

void CompleteLaw::update_neighbours(const LawInput& in) {
  for (const PeerFix& m : in.peers) {
    if (m.id == id_ || !m.p.allFinite()) continue;
    auto it = neighbours_.find(m.id);
    if (it == neighbours_.end()) {
      neighbours_[m.id] = Neighbour{m.p, m.t, Vec3::Zero(), false};
      continue;
    }
    Neighbour& nb = it->second;
    if (m.t > nb.t) {
      const double span = m.t - nb.t;
      // A velocity from two fixes up to 1 s apart; older fixes are too stale to differentiate.
      if (span <= 1.0 + 1e-9) {
        nb.v = (m.p - nb.p) / span;
        nb.has_v = true;
      } else {
        nb.has_v = false;
      }
      nb.p = m.p;
      nb.t = m.t;
    }
  }
  // Forget UAVs not heard of for 2 s (they left the filter or were dropped).
  for (auto it = neighbours_.begin(); it != neighbours_.end();) {
    if (in.t - it->second.t > 2.0) {
      it = neighbours_.erase(it);
    } else {
      ++it;
    }
  }
}

void CompleteLaw::choose_goal(const LawInput& in, const InspectionBits& bits) {
  const OpenTargets open(*graph_, bits, blocked_, in.t);
  std::vector<Vec3> others;
  others.reserve(neighbours_.size());
  for (const auto& [j, nb] : neighbours_) others.push_back(nb.p);
  const int previous = goal_;
  const GoalChoice choice = policy_->choose(
      GoalQuery{in.measured.p, in.measured.v, in.cell.polytope, others, previous, open});
  goal_ = choice.goal;
  next_ = choice.next;
  clear_waypoints();
  for (const int x : choice.path) push_waypoint(x);
  if (goal_ >= 0 && waypoints_.empty()) push_waypoint(goal_);
  cut_corner(in.measured.p);
  if (goal_ != previous) {
    progress_best_ = kInf;
    progress_time_ = in.t;
  }
  next_replan_ = in.t + view_.config.replan_period;
}

void CompleteLaw::cut_corner(const Vec3& p) {
  // Corner cut: the target counts once the UAV is within the inspection distance of its
  // projected point, so the path need not touch the viewpoint. Aim at the point of a ball around
  // the viewpoint (radius 0.7 of the inspection distance left over) nearest to the straight line
  // from the previous waypoint to the next target, when that point is clear.
  if (goal_ < 0 || next_ < 0) return;
  const ScenarioConfig& c = view_.config;
  const RoutingGraph& g = *graph_;
  const auto gl = static_cast<std::size_t>(goal_);
  const Vec3 w = g.viewpoint(gl);
  // Under the camera rule only the viewpoint is known to see q (near it the view may be
  // occluded): no cut.
  const double rho =
      camera_rule(c)
          ? 0.0
          : 0.7 * std::max(0.0, view_.inspection_radius - (w - view_.projected[gl]).norm());
  const Vec3 prev = waypoints_.size() >= 2 ? waypoints_[waypoints_.size() - 2] : p;
  const Vec3 h = g.viewpoint(static_cast<std::size_t>(next_));
  const Vec3 seg = h - prev;
  const double len2 = seg.squaredNorm();
  const double s = len2 > 1e-12 ? std::clamp((w - prev).dot(seg) / len2, 0.0, 1.0) : 0.0;
  const Vec3 m = prev + s * seg;
  const Vec3 off = m - w;
  const Vec3 a = off.norm() <= rho ? m : Vec3(w + off * (rho / off.norm()));
  if (rho > 0 && g.sight_clear(prev, a, g.options().clearance) &&
      g.sight_clear(a, h, 0.5 * g.options().clearance) &&
      c.region.contains(a, -g.options().region_inset)) {
    waypoints_.back() = a;
  }
}

void CompleteLaw::clear_waypoints() {
  waypoints_.clear();
  waypoint_clear_.clear();
}

void CompleteLaw::push_waypoint(int node) {
  const RoutingGraph& g = *graph_;
  const double kept = g.node_clearance(node);
  waypoints_.push_back(g.node(node));
  // The edge check's own tolerance (routing.cpp) below a fallback node's clearance.
  waypoint_clear_.push_back(kept < g.options().clearance ? kept - 0.05 : g.options().clearance);
}

Vec3 CompleteLaw::track(const Vec3& p, const Vec3& v) {
  const ScenarioConfig& c = view_.config;
  const RoutingGraph& g = *graph_;
  if (goal_ < 0 || waypoints_.empty()) {
    return Vec3::Zero();
  }
  // String pulling: aim at the farthest of the next few waypoints in clear sight; drop the ones
  // before it. The sight line keeps the clearance of the graph's edges up to that waypoint: an
  // edge to a fallback viewpoint was built with less than options().clearance (routing.cpp), and
  // asking for more kept a UAV circling the lattice node before such a viewpoint until the stall
  // rule gave the target up (building target 190). A waypoint the UAV has reached is passed.
  const double sight = std::min(g.options().clearance, 0.9 * view_.surface.distance(p));
  std::size_t aim = 0;
  const std::size_t look = std::min<std::size_t>(waypoints_.size(), 4);
  for (std::size_t k = look; k-- > 1;) {
    double need = sight;
    for (std::size_t j = 0; j <= k; ++j) need = std::min(need, waypoint_clear_[j]);
    if (g.sight_clear(p, waypoints_[k], need)) {
      aim = k;
      break;
    }
  }
  if (aim == 0 && waypoints_.size() > 1 && (waypoints_.front() - p).norm() < kWaypointReached)
    aim = 1;
  if (aim > 0) {
    waypoints_.erase(waypoints_.begin(), waypoints_.begin() + static_cast<std::ptrdiff_t>(aim));
    waypoint_clear_.erase(waypoint_clear_.begin(),
                          waypoint_clear_.begin() + static_cast<std::ptrdiff_t>(aim));
  }
  const Vec3 carrot = waypoints_.front();
  double remaining = (carrot - p).norm();
  for (std::size_t k = 1; k < waypoints_.size(); ++k)
    remaining += (waypoints_[k] - waypoints_[k - 1]).norm();
  progress_ = remaining;

  // Speed at the goal: full speed through when the next target lies straight ahead, slower for
  // a turn, zero when nothing follows.
  const Vec3 goal_pt = waypoints_.back();
  double v_end = 0.0;
  if (next_ >= 0) {
    const Vec3 in_dir = waypoints_.size() > 1 ? Vec3(goal_pt - waypoints_[waypoints_.size() - 2])
                                              : Vec3(goal_pt - p);
    const Vec3 out_dir = g.viewpoint(static_cast<std::size_t>(next_)) - goal_pt;
    double cosang = 1.0;
    if (in_dir.norm() > 1e-6 && out_dir.norm() > 1e-6)
      cosang = in_dir.normalized().dot(out_dir.normalized());
    v_end = c.v_max * std::max(0.2, 0.5 * (1.0 + cosang));
  }
  // The target is inspected within the inspection distance of its projected point, before the
  // viewpoint is reached: brake for the point that much earlier than the viewpoint.
  // (Not under the camera rule: there only the viewpoint is known to see the target.)
  const double slack =
      camera_rule(c)
          ? 0.0
          : 0.8 * std::max(0.0,
                           view_.inspection_radius -
                               (goal_pt - view_.projected[static_cast<std::size_t>(goal_)]).norm());
  const double room = std::max(0.0, remaining - slack);
  const double decel = c.brake_fraction * c.a_max;
  double speed = std::min(c.v_max, std::sqrt(v_end * v_end + 2.0 * decel * room));
  const Vec3 to = carrot - p;
  const double dist = to.norm();
  if (dist < 1e-9) return Vec3::Zero();
  // Never faster than what stops at the carrot itself when it is the last waypoint.
  if (waypoints_.size() == 1 && next_ < 0) speed = std::min(speed, std::sqrt(2.0 * decel * dist));
  (void)v;
  return to * (speed / dist);
}

LawOutput CompleteLaw::command(const LawInput& in, const InspectionBits& bits) {
  const ScenarioConfig& c = view_.config;
  const Vec3& v = in.measured.v;
  t_ = in.t;
  update_neighbours(in);
  Vec3 v_des = desired_velocity(in, bits);
  // Safety filter.
  std::vector<VelocityConstraint> cs = constraints(in, v_des);
  keep_right(cs, c.v_max, v_des);
  const Vec3 v_cmd = filtered_velocity(in.measured, v_des, cs);
  const Vec3 u = guarded_command(in.measured, step_towards(v, v_cmd, cs), cs);
  const Vec3 u_track = (v_des - v) / c.dt;
  LawOutput out;
  out.u = u;
  out.attraction = limit_command(u_track, v, c.v_max, c.a_max, c.dt);
  out.repulsion = u - out.attraction;
  return out;
}

Vec3 CompleteLaw::desired_velocity(const LawInput& in, const InspectionBits& bits) {
  const ScenarioConfig& c = view_.config;
  const Vec3& p = in.measured.p;
  const Vec3& v = in.measured.v;
  // Goal layer.
  const bool goal_done = goal_ >= 0 && bits.inspected(static_cast<std::size_t>(goal_));
  const bool left_cell =
      policy_->rechoose_outside_cell() && goal_ >= 0 &&
      !in.cell.polytope.contains(graph_->viewpoint(static_cast<std::size_t>(goal_)), 1e-6);
  if (goal_ < 0 || goal_done || in.t >= next_replan_ || left_cell) choose_goal(in, bits);
  Vec3 v_des = track(p, v);
  if (stalled(in.t, v)) {
    blocked_[goal_] = in.t + 10.0 * c.stall_time;
    choose_goal(in, bits);
    v_des = track(p, v);
  }
  if (goal_ < 0) v_des = centroidal_reference(in);
  return v_des;
}

bool CompleteLaw::stalled(double t, const Vec3& v) {
  // Stuck: the remaining path has not shrunk by 1 m for a while -> leave this goal for a while.
  const ScenarioConfig& c = view_.config;
  if (goal_ < 0) return false;
  if (progress_ < progress_best_ - 1.0) {
    progress_best_ = progress_;
    progress_time_ = t;
    return false;
  }
  return (t - progress_time_ >= c.stall_time && v.norm() < c.stall_speed) ||
         t - progress_time_ >= 4.0 * c.stall_time;
}

Vec3 CompleteLaw::centroidal_reference(const LawInput& in) const {
  // Nothing left that this UAV can reach: the paper's centroidal behaviour (eq. (15),
  // normalised) as a velocity reference, so it still spreads over the remaining density.
  const ScenarioConfig& c = view_.config;
  const auto [mass, centroid] = in.moments();
  const Vec3 uc = centroidal_control(LawVariant::kPaperNormalised, c.kp, c.kd, mass, centroid,
                                     in.measured.p, Vec3::Zero());
  Vec3 v_des = uc / c.kd;
  if (v_des.norm() > c.v_max) v_des *= c.v_max / v_des.norm();
  return v_des;
}

Vec3 CompleteLaw::filtered_velocity(const KinematicState& state, const Vec3& v_des,
                                    std::vector<VelocityConstraint>& cs) {
  const ScenarioConfig& c = view_.config;
  const Vec3& p = state.p;
  const Vec3& v = state.v;
  bool feasible = true;
  Vec3 v_cmd = project_velocity(v_des, cs, c.v_max, &feasible);
  // The filtered velocity may point elsewhere than v and v_des: probe it too (a few rounds).
  if (!view_.surface.inside(p)) {
    for (int round = 0; round < 3; ++round) {
      VelocityConstraint k;
      if (!inside_constraint(p, v_cmd, v.norm(), k) || k.normal.dot(v_cmd) >= k.bound - 1e-9) break;
      cs.push_back(k);
      v_cmd = project_velocity(v_des, cs, c.v_max, &feasible);
    }
  }
  if (!feasible) ++infeasible_;
  return v_cmd;
}

Vec3 CompleteLaw::step_towards(const Vec3& v, const Vec3& v_cmd,
                               const std::vector<VelocityConstraint>& cs) const {
  const ScenarioConfig& c = view_.config;
  // PD tracking (eq. (15) with the position error shaped by the speed profile): the velocity
  // error removed in one step, within |u| <= a_max. When the whole change is not possible in one
  // step, the safe part comes first: v_safe is the smallest change that satisfies the
  // constraints, and the step goes from it towards v_cmd as far as a_max allows (both are in the
  // convex constraint set, so every point between them is too). When the current velocity breaks
  // a hard constraint (the surface's or Q's braking envelope), v_safe restores the hard ones
  // alone: the whole step goes to braking for the wall, none to the softer inter-UAV terms. (A
  // follower's constraint once kept a UAV at 12 m/s towards Q's face while its budget went
  // sideways, and it left Q by 1.4 m.)
  const double reach = c.a_max * c.dt;
  Vec3 v_next = v_cmd;
  if ((v_cmd - v).norm() > reach) {
    std::vector<VelocityConstraint> hard;
    for (const auto& k : cs) {
      if (k.hard) hard.push_back(k);
    }
    const bool breaks_hard = worst_violation(v, hard) > 1e-9;
    const Vec3 v_safe = project_velocity(v, breaks_hard ? hard : cs, c.v_max);
    const Vec3 to_safe = v_safe - v;
    if (to_safe.norm() >= reach) {
      v_next = v + to_safe * (reach / to_safe.norm());
    } else {
      // Largest s in [0, 1] with |to_safe + s (v_cmd - v_safe)| <= reach.
      const Vec3 e = v_cmd - v_safe;
      const double a = e.squaredNorm(), b = 2.0 * to_safe.dot(e),
                   cc = to_safe.squaredNorm() - reach * reach;
      double sl = 1.0;
      if (a > 1e-18)
        sl =
            std::clamp((-b + std::sqrt(std::max(0.0, b * b - 4.0 * a * cc))) / (2.0 * a), 0.0, 1.0);
      v_next = v_safe + sl * e;
    }
  }
  return v_next;
}

Vec3 CompleteLaw::guarded_command(const KinematicState& state, const Vec3& v_next,
                                  const std::vector<VelocityConstraint>& cs) {
  const ScenarioConfig& c = view_.config;
  const Vec3& p = state.p;
  const Vec3& v = state.v;
  const double reach = c.a_max * c.dt;
  // Last line of defence, exact for the double integrator (6) the world integrates: the position
  // this command leads to at the next step must be inside Q, outside W and clear of the surface
  // by the margin. If it is not, try the smallest safe change, full braking, and a push away from
  // the closest surface point, in that order; with none safe, the best of them.
  const auto command_for = [&](const Vec3& vn) {
    return limit_command((vn - v) / c.dt, v, c.v_max, c.a_max, c.dt);
  };
  const auto margin_at = [&](const Vec3& uu) {
    const Vec3 x = p + c.dt * v + (0.5 * c.dt * c.dt) * uu;
    if (!c.region.contains(x)) return -1.0;
    const double dist = view_.surface.distance(x);
    return (view_.surface.inside(x) ? -dist : dist) - c.clearance_margin;
  };
  Vec3 u = command_for(v_next);
  double best_margin = margin_at(u);
  if (best_margin < kGuardSlack) {
    const Vec3 away = p - view_.surface.closest_point(p);
    std::vector<Vec3> options{project_velocity(v, cs, c.v_max)};
    const double speed = v.norm();
    options.push_back(speed > reach ? Vec3(v * (1.0 - reach / speed)) : Vec3::Zero());
    if (away.norm() > 1e-9) options.push_back(v + away.normalized() * reach);
    for (const Vec3& vn : options) {
      const Vec3 uu = command_for(vn);
      const double m = margin_at(uu);
      if (m > best_margin) {
        best_margin = m;
        u = uu;
      }
      if (m >= kGuardSlack) break;
    }
    ++guard_steps_;
  }
  return u;
}

}  // namespace uavinspect
