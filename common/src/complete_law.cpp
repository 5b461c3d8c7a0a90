#include "uavinspect/complete_law.hpp"

#include <algorithm>
#include <cmath>

#include "uavinspect/control.hpp"

namespace uavinspect {

CompleteLaw::CompleteLaw(const World& world, int id) : world_(world), id_(id) {}

void CompleteLaw::shape_weights(const InspectionBits& /*bits*/, std::vector<double>& /*w*/) const {}

Vec3 limit_command(const Vec3& u, const Vec3& v, double v_max, double a_max, double dt) {
  Vec3 out = u;
  const double n = out.norm();
  if (n > a_max) out *= a_max / n;
  const Vec3 v_next = v + dt * out;
  const double s = v_next.norm();
  if (s > v_max && s > 0) {
    // Remove the part of the command that raises the speed beyond v_max.
    const Vec3 target = v_next * (v_max / s);
    out = (target - v) / dt;
    const double m = out.norm();
    if (m > a_max) out *= a_max / m;
  }
  return out;
}

Vec3 CompleteLaw::command(const AgentInput& in, AgentDiagnostics& d, const InspectionBits& bits,
                          const std::vector<Generator>& others) {
  const ScenarioConfig& c = world_.config;
  const Vec3& p = in.measured.p;
  const Vec3& v = in.measured.v;

  // Stall detection: slow and nothing new for stall_time -> fly to uninspected targets.
  const bool progress = d.newly_inspected + d.merged > 0;
  if (!progress && v.norm() < c.stall_speed) {
    quiet_time_ += c.dt;
  } else if (progress) {
    quiet_time_ = 0.0;
  }
  if (quiet_time_ >= c.stall_time) goal_mode_ = true;

  Vec3 u;
  if (goal_mode_) {
    if (goal_ >= 0 && bits.inspected(static_cast<std::size_t>(goal_))) goal_ = -1;
    if (goal_ < 0) {
      double best_in = 1e300, best_any = 1e300;
      int in_cell = -1, any = -1;
      for (std::size_t l = 0; l < world_.projected.size(); ++l) {
        if (bits.inspected(l)) continue;
        const double dist = (world_.projected[l] - p).squaredNorm();
        if (dist < best_any) {
          best_any = dist;
          any = static_cast<int>(l);
        }
        if (dist < best_in && d.cell.polytope.contains(world_.projected[l], 1e-6)) {
          best_in = dist;
          in_cell = static_cast<int>(l);
        }
      }
      goal_ = in_cell >= 0 ? in_cell : any;
    }
    if (goal_ >= 0) {
      const Vec3 to = world_.projected[static_cast<std::size_t>(goal_)] - p;
      const double dist = to.norm();
      const double speed = std::min(c.v_max, std::sqrt(2.0 * 0.5 * c.a_max * dist));
      const Vec3 v_des = dist > 1e-9 ? Vec3(to * (speed / dist)) : Vec3::Zero();
      d.attraction = (v_des - v) / 0.5;
    } else {
      d.attraction = -c.kd * v;
    }
  } else {
    d.attraction = centroidal_control(LawVariant::kPaperNormalised, c.kp, c.kd,
                                      d.integrals.mass, d.centroid, p, v);
  }

  // Safety: keep clear of the real surface and of the other UAVs.
  d.repulsion = Vec3::Zero();
  const double guard = c.clearance_margin + 4.0;
  const Vec3 closest = world_.surface->closest_point(p);
  Vec3 away = p - closest;
  double dist = away.norm();
  if (world_.surface->inside(p)) {
    away = -away;
  }
  if (dist > 1e-9 && dist < guard) {
    const Vec3 nrm = away / dist;
    const double depth = (guard - dist) / (guard - c.clearance_margin + 1e-9);
    d.repulsion += c.a_max * std::min(1.0, depth) * nrm;
    const double vin = v.dot(nrm);
    if (vin < 0) d.repulsion -= vin * nrm / 0.5;
  }
  for (const Generator& g : others) {
    const Vec3 diff = p - g.position;
    const double s = diff.norm();
    const double sguard = c.separation + 3.0;
    if (s > 1e-9 && s < sguard) d.repulsion += c.a_max * (sguard - s) / sguard * diff / s;
  }
  u = d.attraction + d.repulsion;
  (void)id_;
  return limit_command(u, v, c.v_max, c.a_max, c.dt);
}

}  // namespace uavinspect
