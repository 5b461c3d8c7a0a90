// The complete law's safety filter, its half-spaces of velocities: the real surface (closest
// points and probes ahead), open meshes' inside() probes, Q's faces, and the other UAVs (heard,
// sensed on board, or lost). docs/algorithm.md, "Velocity safety filter"; the rest of the law
// (goal layer, path tracking, the step) is in complete_law.cpp.
#include <algorithm>
#include <cmath>
#include <limits>

#include "uavinspect/planning/complete_law.hpp"

namespace uavinspect {
namespace {

/// Fraction of a_max the safety filter's braking envelopes assume.
constexpr double kGuardBrake = 0.5;
/// [m] spacing of the inside() probes ahead of the UAV.
constexpr double kInsideProbe = 0.5;
/// Adds n . v >= bound unless it can never bind (bound <= never); a hard constraint on the same
/// plane as one already there is merged into it (the stricter bound is kept).
void add_constraint(std::vector<VelocityConstraint>& out, const Vec3& n, double bound, bool hard,
                    double never) {
  if (bound <= never) return;
  for (auto& e : out) {
    if (e.hard == hard && e.normal.dot(n) > 0.9999) {  // the same plane: keep the stricter
      e.bound = std::max(e.bound, bound);
      return;
    }
  }
  out.push_back({n, bound, hard});
}

/// Keeps every hard constraint and, of the UAV ones, the six tightest at the current velocity
/// (the QP enumerates subsets of three, so its cost grows with the cube of the count).
void keep_tightest(const Vec3& v, std::vector<VelocityConstraint>& out) {
  const auto first_soft = std::stable_partition(out.begin(), out.end(),
                                                [](const VelocityConstraint& k) { return k.hard; });
  const auto slack = [&](const VelocityConstraint& k) { return k.normal.dot(v) - k.bound; };
  std::stable_sort(first_soft, out.end(),
                   [&](const VelocityConstraint& a, const VelocityConstraint& b) {
                     return slack(a) < slack(b);
                   });
  const auto n_hard = static_cast<std::size_t>(first_soft - out.begin());
  if (out.size() > n_hard + 6) out.resize(n_hard + 6);
}

}  // namespace

std::vector<VelocityConstraint> CompleteLaw::constraints(const LawInput& in,
                                                         const Vec3& v_des) const {
  const ScenarioConfig& c = view_.config;
  Envelope e;
  // The envelopes brake with half of a_max: two orthogonal constraints braking at once need
  // a_max / sqrt(2), three a_max * sqrt(3) / 2, so the filter never asks for more than a_max.
  e.decel = kGuardBrake * c.a_max;
  e.speed = in.measured.v.norm();
  // Approach speeds this fast or faster can never bind below v_max: leave such constraints out.
  e.never = -(c.v_max + 1.0);
  e.step_travel = e.speed * c.dt + 0.5 * c.a_max * c.dt * c.dt;  // the most of one step
  std::vector<VelocityConstraint> out;
  surface_constraints(in.measured, v_des, e, out);
  region_constraints(in.measured.p, e, out);
  uav_constraints(in, e, out);
  unheard_constraints(in, out);
  keep_tightest(in.measured.v, out);
  return out;
}

void CompleteLaw::surface_constraints(const KinematicState& state, const Vec3& v_des,
                                      const Envelope& e,
                                      std::vector<VelocityConstraint>& out) const {
  const ScenarioConfig& c = view_.config;
  const Vec3& p = state.p;
  const Vec3& v = state.v;
  // The real surface: the closest point to p, and to points ahead along the current and the
  // desired velocity (so a wall met at an angle, or a concave corner, is seen before the
  // closest-point normal turns towards it).
  const double floor_s = c.clearance_margin + c.guard_buffer;
  const double d0 = view_.surface.distance(p);
  std::vector<Vec3> probes{p};
  const double reach = (c.v_max * c.v_max) / (2.0 * e.decel) + 2.0;
  if (d0 < floor_s + reach + e.step_travel) {
    for (const Vec3& dir : {v, v_des}) {
      const double s = dir.norm();
      if (s < 1e-6) continue;
      const Vec3 u = dir / s;
      const double ahead = std::min(reach, s * s / (2.0 * e.decel) + 2.0 + s * c.dt);
      for (const double f : {0.35, 0.7, 1.0}) probes.push_back(p + f * ahead * u);
    }
  }
  for (std::size_t k = 0; k < probes.size(); ++k) {
    const Vec3 cp = view_.surface.closest_point(probes[k]);
    Vec3 n = p - cp;
    double dist = n.norm();
    if (dist < 1e-9) continue;
    n /= dist;
    if (k == 0 && dist < floor_s && view_.surface.inside(p)) {
      n = -n;
      dist = -dist;
    }
    add_constraint(out, n, -approach_limit(dist - floor_s - e.step_travel, e.decel), true, e.never);
  }

  // Open meshes (scans with openings): the inside of W is not enclosed by triangles, so the
  // closest-point constraints do not see an opening; probe inside() ahead along the current and
  // the desired velocity and brake for the first inside point.
  if (!view_.surface.inside(p)) {
    for (const Vec3& dir : {v, v_des}) {
      VelocityConstraint k;
      if (inside_constraint(p, dir, e.speed, k))
        add_constraint(out, k.normal, k.bound, true, e.never);
    }
  }
}

void CompleteLaw::region_constraints(const Vec3& p, const Envelope& e,
                                     std::vector<VelocityConstraint>& out) const {
  const ScenarioConfig& c = view_.config;
  // Q's faces (positions inside Q, with a 0.5 m buffer).
  const double floor_q = 0.5;
  for (int k = 0; k < 3; ++k) {
    Vec3 n = Vec3::Zero();
    n[k] = 1.0;
    add_constraint(out, n,
                   -approach_limit(p[k] - c.region.lo[k] - floor_q - e.step_travel, e.decel), true,
                   e.never);
    add_constraint(out, -n,
                   -approach_limit(c.region.hi[k] - p[k] - floor_q - e.step_travel, e.decel), true,
                   e.never);
  }
}

double CompleteLaw::stop_behind(const LawInput& in, const Vec3& n, const Vec3& vj, double room,
                                double decel) const {
  if (!in.peers_may_brake) return -std::numeric_limits<double>::infinity();
  // Real time: the pair envelopes assume the peer keeps its velocity for a step, and share the
  // correction. But a peer whose commands are late is braked to a hover at up to a_max by its
  // autopilot (the failsafe, docs/runtime.md), unannounced: seen as 57 steps below the
  // separation (2.50 m) in a fault-free real-time run under load, a follower at 13 m/s behind
  // a leader that braked. So this UAV also keeps the room to stop behind a peer that moves away
  // and brakes now: it travels away^2 / (2 a_max) more before it is at rest.
  const double away = std::max(0.0, -n.dot(vj));
  return -approach_limit(room + away * away / (2.0 * view_.config.a_max), decel);
}

void CompleteLaw::uav_constraints(const LawInput& in, const Envelope& e,
                                  std::vector<VelocityConstraint>& out) const {
  const ScenarioConfig& c = view_.config;
  const Vec3& p = in.measured.p;
  const Vec3& v = in.measured.v;
  // Other UAVs, from their last published positions moved on by their estimated velocity to
  // now. The pair's constraint on the relative velocity, n.(v_i - v_j) >= -sqrt(2 a room), is
  // shared (reciprocally, as in ORCA): each UAV corrects its share of the pair's error, and the
  // share is larger for the UAV that is doing the approaching (the follower in a queue), so a
  // UAV squeezed between a leader and a follower only has to yield a little to the follower.
  const double floor_u = c.separation + c.guard_buffer;
  for (const auto& [j, nb] : neighbours_) {
    const auto newer = [j = j](const SensedPeer& s) { return s.id == j; };
    if (std::any_of(in.sensed.begin(), in.sensed.end(), newer)) continue;  // sensed instead
    const Vec3 vj = nb.has_v ? nb.v : Vec3::Zero();
    const Vec3 pj = nb.p + vj * std::max(0.0, in.t - nb.t);
    Vec3 n = p - pj;
    double dist = n.norm();
    if (dist < 1e-9) {
      n = (id_ < j ? -1.0 : 1.0) * Vec3::UnitX();
    } else {
      n /= dist;
    }
    const double room = dist - floor_u - (e.speed + vj.norm()) * c.dt - c.a_max * c.dt * c.dt;
    const double b_rel = -approach_limit(room, e.decel);
    const double g0 = n.dot(v - vj) - b_rel;            // >= 0: the pair is within its envelope
    const double mine = -n.dot(v), theirs = n.dot(vj);  // speeds towards each other
    const double share = std::clamp(
        0.5 + 0.5 * (mine - theirs) / (std::abs(mine) + std::abs(theirs) + 1.0), 0.1, 0.9);
    VelocityConstraint k{n, n.dot(v) - share * g0, false, share};
    k.bound = std::max(k.bound, stop_behind(in, n, vj, room, e.decel));
    if (k.bound > e.never) out.push_back(k);
  }
}

void CompleteLaw::unheard_constraints(const LawInput& in,
                                      std::vector<VelocityConstraint>& out) const {
  const ScenarioConfig& c = view_.config;
  const Vec3& p = in.measured.p;
  const Vec3& v = in.measured.v;
  const double decel = kGuardBrake * c.a_max;
  const double never = -(c.v_max + 1.0);
  const double floor_u = c.separation + c.guard_buffer;
  const double speed = v.norm();
  const auto away = [&](const Vec3& from, double tie) {
    Vec3 n = p - from;
    const double d = n.norm();
    return std::pair{d < 1e-9 ? Vec3(tie * Vec3::UnitX()) : Vec3(n / d), d};
  };
  // Sensed peers: ground truth now, so the pair constraint of the loop above without the shared
  // correction: this UAV keeps the whole envelope (a silent peer may not see it, a dead one
  // does not yield).
  for (const SensedPeer& s : in.sensed) {
    const Vec3 pj = s.p + s.v * std::max(0.0, in.t - s.t);
    const auto [n, dist] = away(pj, id_ < s.id ? -1.0 : 1.0);
    const double room = dist - floor_u - (speed + s.v.norm()) * c.dt - c.a_max * c.dt * c.dt;
    const VelocityConstraint k{
        n, std::max(n.dot(s.v) - approach_limit(room, decel), stop_behind(in, n, s.v, room, decel)),
        !s.cooperates, 1.0};
    if (k.bound > never) out.push_back(k);
  }
  // Lost peers: static capsules (the peer brakes to a hold somewhere inside).
  for (const LostPeer& l : in.lost) {
    const Vec3 axis = l.to - l.from;
    const double len2 = axis.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((p - l.from).dot(axis) / len2, 0.0, 1.0) : 0.0;
    const auto [n, dist] = away(l.from + s * axis, id_ < l.id ? -1.0 : 1.0);
    const double room = dist - l.radius - floor_u - speed * c.dt - c.a_max * c.dt * c.dt;
    const VelocityConstraint k{n, -approach_limit(room, decel), l.hard, 1.0};
    if (k.bound > never) out.push_back(k);
  }
}

bool CompleteLaw::inside_constraint(const Vec3& p, const Vec3& dir, double speed,
                                    VelocityConstraint& out) const {
  const ScenarioConfig& c = view_.config;
  const double s = dir.norm();
  if (s < 1e-6) return false;
  const Vec3 u = dir / s;
  const double decel = kGuardBrake * c.a_max;
  const double v_ref = std::max(s, speed);
  const double horizon = v_ref * v_ref / (2.0 * decel) + 2.0 + v_ref * c.dt + c.guard_buffer;
  for (double x = kInsideProbe; x <= horizon + 1e-9; x += kInsideProbe) {
    if (!view_.surface.inside(p + x * u)) continue;
    const double step_travel = speed * c.dt + 0.5 * c.a_max * c.dt * c.dt;
    out.normal = -u;
    out.bound = -approach_limit(x - kInsideProbe - c.guard_buffer - step_travel, decel);
    out.hard = true;
    return true;
  }
  return false;
}

}  // namespace uavinspect
