#include "uavinspect/mission.hpp"

#include <algorithm>
#include <cmath>

namespace uavinspect {

void update_safety(const World& world, const std::vector<Vec3>& positions,
                   const std::vector<Vec3>& velocities, const std::vector<Vec3>& inputs,
                   SafetyReport& r) {
  const ScenarioConfig& c = world.config;
  const std::size_t n = positions.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = positions[i];
    const double clearance = world.surface->distance(p);
    const bool inside = world.surface->inside(p);
    if (inside) {
      r.entered_object = true;
      r.max_penetration = std::max(r.max_penetration, clearance);
    }
    const double signed_clearance = inside ? -clearance : clearance;
    r.min_clearance = std::min(r.min_clearance, signed_clearance);
    if (signed_clearance < c.clearance_margin) ++r.clearance_violations;
    const double speed = velocities[i].norm();
    r.peak_speed = std::max(r.peak_speed, speed);
    if (speed > c.v_max * (1 + 1e-9)) ++r.speed_violations;
    const double accel = inputs[i].norm();
    r.peak_accel = std::max(r.peak_accel, accel);
    if (accel > c.a_max * (1 + 1e-9)) ++r.accel_violations;
    if (!c.region.contains(p, 1e-9)) {
      r.left_region = true;
      ++r.region_violations;
    }
    for (std::size_t j = i + 1; j < n; ++j) {
      const double sep = (p - positions[j]).norm();
      r.min_separation = std::min(r.min_separation, sep);
      if (sep < c.separation) ++r.separation_violations;
    }
  }
}

namespace {

// Ground-truth eq. (13) along every UAV's segment of the last step; the first contact over all
// UAVs decides the inspection time and the inspector. Returns the number of new inspections.
std::size_t inspect_truth(const World& w, const std::vector<Vec3>& from,
                          const std::vector<Vec3>& to, double t0, double dt,
                          InspectionBits& truth, MissionResult& r) {
  std::size_t fresh = 0;
  for (std::size_t l = 0; l < w.projected.size(); ++l) {
    if (truth.inspected(l)) continue;
    double best = 2.0;
    int by = -1;
    for (std::size_t i = 0; i < from.size(); ++i) {
      const double s = first_contact(from[i], to[i], w.projected[l], w.inspection_radius);
      if (s >= 0.0 && s < best) {
        best = s;
        by = static_cast<int>(i);
      }
    }
    if (by < 0) continue;
    truth.mark(l);
    r.target_time[l] = t0 + best * dt;
    r.target_by[l] = by;
    ++fresh;
  }
  return fresh;
}

}  // namespace

MissionResult run_mission(const std::shared_ptr<const World>& world, const MissionOptions& opt) {
  const ScenarioConfig& c = world->config;
  const int n = c.uav_count;
  const std::size_t targets = world->targets.size();
  MissionResult r;
  r.target_time.assign(targets, -1.0);
  r.target_by.assign(targets, -1);
  r.path_length.assign(static_cast<std::size_t>(n), 0.0);

  std::vector<AgentCore> agents;
  std::vector<KinematicState> state(static_cast<std::size_t>(n));
  std::vector<PositionMsg> sent_pos(static_cast<std::size_t>(n));
  std::vector<std::optional<BitsetMsg>> sent_bits(static_cast<std::size_t>(n));
  std::vector<PositionFilter> filters(static_cast<std::size_t>(n));
  agents.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    agents.emplace_back(world, i);
    state[ui].p = world->starts[ui];
    sent_pos[ui] = agents.back().announce(state[ui]);
    filters[ui] = agents.back().filter();
  }

  InspectionBits truth(targets);
  std::vector<Vec3> prev(static_cast<std::size_t>(n)), pos(static_cast<std::size_t>(n)),
      vel(static_cast<std::size_t>(n)), u(static_cast<std::size_t>(n));
  std::vector<AgentOutput> outs(static_cast<std::size_t>(n));
  const auto max_steps = static_cast<std::int64_t>(std::ceil(c.time_limit / c.dt - 1e-9));
  double last_new = 0.0;
  for (std::int64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * c.dt;
    for (int i = 0; i < n; ++i) {
      pos[static_cast<std::size_t>(i)] = state[static_cast<std::size_t>(i)].p;
      vel[static_cast<std::size_t>(i)] = state[static_cast<std::size_t>(i)].v;
    }
    if (k > 0 && inspect_truth(*world, prev, pos, t - c.dt, c.dt, truth, r) > 0) last_new = t;
    r.steps = k;
    r.end_time = t;
    if (truth.complete() || k >= max_steps) break;

    // The exchange: what each agent's transport would deliver at this step.
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      AgentInput in;
      in.step = k;
      in.t = t;
      in.measured = state[ui];
      for (int j = 0; j < n; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        if (j == i) continue;
        if (filters[ui].passes(sent_pos[uj].position)) {
          in.positions.push_back(sent_pos[uj]);
          ++r.positions_delivered;
        }
        const auto& b = sent_bits[uj];
        if (b && std::binary_search(b->recipients.begin(), b->recipients.end(), i)) {
          in.bitsets.push_back(*b);
          ++r.bitsets_delivered;
          r.bitset_words_delivered += static_cast<std::int64_t>(b->words.size());
        }
      }
      outs[ui] = agents[ui].step(in);
    }
    double cost = 0.0;
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      AgentOutput& o = outs[ui];
      sent_pos[ui] = o.position;
      sent_bits[ui] = std::move(o.bitset);
      filters[ui] = o.filter;
      u[ui] = o.u;
      cost += o.diag.integrals.cost;
      if (!o.diag.radius_sufficient) ++r.radius_misses;
      if (k == 0) r.cells_t0.push_back(o.diag.cell);
    }
    update_safety(*world, pos, vel, u, r.safety);
    if (opt.record_series && k % std::max<std::int64_t>(1, opt.series_stride) == 0) {
      r.series.push_back({t, truth.fraction(), cost, pos, vel, u});
    }

    // The world: eq. (6), exact for the zero-order hold of u over dt.
    bool diverged = false;
    double max_speed = 0.0;
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      prev[ui] = state[ui].p;
      state[ui] = step_double_integrator(state[ui], u[ui], c.dt);
      r.path_length[ui] += (state[ui].p - prev[ui]).norm();
      max_speed = std::max(max_speed, state[ui].v.norm());
      if (!state[ui].p.allFinite() || !state[ui].v.allFinite() ||
          (state[ui].p - c.region.center()).norm() > 2.0 * c.region.diameter()) {
        diverged = true;
      }
    }
    if (diverged) {
      r.diverged = true;
      r.steps = k + 1;
      r.end_time = t + c.dt;
      break;
    }
    if (opt.stall_window > 0 && t + c.dt - last_new >= opt.stall_window &&
        max_speed < opt.stall_stop_speed) {
      r.steps = k + 1;
      r.end_time = t + c.dt;
      break;
    }
  }
  r.completeness = truth.fraction();
  r.complete = truth.complete();
  for (double tt : r.target_time) r.mission_time = std::max(r.mission_time, tt);
  r.stalled = !r.complete && opt.stall_window > 0 && r.end_time - last_new >= opt.stall_window;
  return r;
}

}  // namespace uavinspect
