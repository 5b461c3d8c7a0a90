#include "uavinspect/agent/agent_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "uavinspect/paper/control.hpp"
#include "uavinspect/planning/complete_law.hpp"

namespace uavinspect {

std::int64_t bitset_period_steps(double dt) {
  return std::max<std::int64_t>(1, std::llround(1.0 / dt));
}

AgentCore::AgentCore(std::shared_ptr<const Scenario> world, int id)
    : world_(std::move(world)), id_(id), bits_(world_->targets.size()) {
  const ScenarioConfig& c = world_->config;
  if (id < 0 || id >= c.uav_count) {
    throw std::invalid_argument("agent id " + std::to_string(id) + " outside 0.." +
                                std::to_string(c.uav_count - 1));
  }
  field_.centers = world_->projected;
  field_.weights.assign(world_->projected.size(), 1.0);
  field_.alpha = c.alpha;
  field_.beta = c.beta;
  // Measured actual errors at this tolerance: M <= 2e-4 relative, C <= 0.01 m (density tests).
  integration_.rel_tol = 1e-3;
  if (c.exclude_object_from_density) {
    const SurfaceDistance* surface = world_->surface.get();
    exclusion_ = [surface](const std::vector<Vec3>& pts, std::vector<char>& out) {
      out.resize(pts.size());
      for (std::size_t k = 0; k < pts.size(); ++k) out[k] = surface->inside(pts[k]) ? 1 : 0;
    };
    integration_.exclude = &exclusion_;
  }
  if (uses_goal_layer(c.law))
    complete_ = std::make_unique<CompleteLaw>(world_->planning_view(), id);
}

AgentCore::~AgentCore() = default;
AgentCore::AgentCore(AgentCore&&) noexcept = default;
AgentCore& AgentCore::operator=(AgentCore&&) noexcept = default;

PositionMsg AgentCore::announce(const KinematicState& initial) {
  generator_ = initial.p;
  last_position_ = initial.p;
  have_last_ = true;
  filter_.centre = world_->config.region.center();
  filter_.half_width = world_->config.region.diameter();  // nothing known yet: all of Q
  return PositionMsg{id_, -1, 0.0, initial.p};
}

void AgentCore::drop_neighbour(int id) {
  if (!dropped(id)) dropped_.push_back(id);
}

void AgentCore::readmit_neighbour(int id) {
  dropped_.erase(std::remove(dropped_.begin(), dropped_.end(), id), dropped_.end());
}

AgentOutput AgentCore::step(const AgentInput& in) {
  AgentOutput out;
  AgentDiagnostics& d = out.diag;
  if (!have_last_) announce(in.measured);

  // Algorithm 1 lines 7-9 for the segment flown during the last step (eq. (13) along the path).
  d.newly_inspected = inspect_segment(world_->projected, last_position_, in.measured.p,
                                      world_->inspection_radius, bits_, nullptr);
  last_position_ = in.measured.p;
  merge_bitsets(in, d);  // lines 2-3
  build_cell(in, d);     // line 4
  integrate(d);          // line 5
  // Line 6: the command, eq. (18).
  out.u = command(in, d);
  publish(in, out);
  adapt_filter(in, d);
  out.filter = filter_;
  generator_ = in.measured.p;
  return out;
}

bool AgentCore::dropped(int id) const {
  return std::find(dropped_.begin(), dropped_.end(), id) != dropped_.end();
}

void AgentCore::merge_bitsets(const AgentInput& in, AgentDiagnostics& d) {
  // Lines 2-3: merge the neighbours' sets. The transport delivers only bitsets addressed to us;
  // a malformed one (wrong size, stray bits) is skipped.
  for (const BitsetMsg& m : in.bitsets) {
    if (m.sender == id_ || dropped(m.sender)) continue;
    try {
      d.merged += bits_.merge(InspectionBits::from_words(bits_.size(), m.words));
    } catch (const std::invalid_argument&) {
      ++malformed_;
    }
  }
}

void AgentCore::build_cell(const AgentInput& in, AgentDiagnostics& d) {
  const ScenarioConfig& c = world_->config;
  // Line 4: V_i from the positions published at the previous step (latest per sender).
  std::unordered_map<int, std::size_t> latest;
  others_.clear();
  for (const PositionMsg& m : in.positions) {
    if (m.sender == id_ || dropped(m.sender)) continue;
    if (!m.position.allFinite()) continue;
    auto it = latest.find(m.sender);
    if (it == latest.end()) {
      latest.emplace(m.sender, others_.size());
      others_.push_back({m.sender, m.position});
    } else {
      others_[it->second].position = m.position;
    }
  }
  std::sort(others_.begin(), others_.end(),
            [](const Generator& a, const Generator& b) { return a.id < b.id; });
  d.cell = voronoi_cell(c.region, generator_, id_, others_);
  d.needed_radius =
      d.cell.polytope.empty() ? 0.0 : 2.0 * d.cell.polytope.max_distance_from(generator_);
  // Sufficient when the box in force held every generator within needed_radius of ours: either
  // it reaches that far around the generator (the box was centred on it), or it covers all of Q.
  const bool covers_region = filter_.passes(c.region.lo) && filter_.passes(c.region.hi);
  d.radius_sufficient = covers_region || d.needed_radius <= filter_.half_width;
}

void AgentCore::integrate(AgentDiagnostics& d) {
  // Line 5: M_V and C_V of eq. (11) under the current inspection status (b_l of eq. (12)).
  for (std::size_t l = 0; l < field_.weights.size(); ++l) field_.weights[l] = bits_.weight(l);
  if (complete_) complete_->shape_weights(bits_, field_.weights);
  d.integrals = integrate_cell(d.cell.polytope, field_, generator_, integration_);
  d.centroid =
      d.integrals.centroid(d.cell.polytope.empty() ? generator_ : d.cell.polytope.centroid());
}

void AgentCore::publish(const AgentInput& in, AgentOutput& out) {
  // Outgoing messages: the position always; the bitset when it changed, on a new neighbour, or
  // once a period.
  const ScenarioConfig& c = world_->config;
  const AgentDiagnostics& d = out.diag;
  const bool new_neighbour = std::any_of(
      d.cell.neighbours.begin(), d.cell.neighbours.end(),
      [&](int j) { return !std::binary_search(neighbours_.begin(), neighbours_.end(), j); });
  neighbours_ = d.cell.neighbours;
  out.position = PositionMsg{id_, in.step, in.t, in.measured.p};
  const bool changed = d.newly_inspected + d.merged > 0;
  if (changed) ++version_;
  if (changed || new_neighbour || in.step - last_bitset_step_ >= bitset_period_steps(c.dt)) {
    BitsetMsg b;
    b.sender = id_;
    b.step = in.step;
    b.t = in.t;
    b.words = bits_.words();
    b.count = static_cast<std::uint32_t>(bits_.count());
    b.version = version_;
    b.recipients = neighbours_;
    out.bitset = std::move(b);
    last_bitset_step_ = in.step;
  }
}

void AgentCore::adapt_filter(const AgentInput& in, const AgentDiagnostics& d) {
  const ScenarioConfig& c = world_->config;
  // Adaptive radius (Cortes et al.): the next cell is exact if every generator within
  // 2 max|p_i - v| is known. The margin covers how far the cell can grow in one step; if the
  // filter in force was too small, listen to all of Q for one step to recover.
  const double speed = std::max(c.v_max, in.measured.v.norm());
  const double margin = std::max(5.0, 0.25 * d.needed_radius) + 4.0 * speed * c.dt;
  filter_.centre = in.measured.p;
  filter_.half_width = d.radius_sufficient ? d.needed_radius + margin : c.region.diameter();
}

Vec3 AgentCore::command(const AgentInput& in, AgentDiagnostics& d) {
  const ScenarioConfig& c = world_->config;
  const Vec3& p = in.measured.p;
  const Vec3& v = in.measured.v;
  if (complete_) {
    peers_.clear();
    for (const PositionMsg& m : in.positions) peers_.push_back({m.sender, m.t, m.position});
    const LawInput law_in{in.t,      in.measured,      peers_,
                          d.cell,    d.integrals.mass, d.centroid,
                          in.sensed, in.lost,          in.peers_may_brake};
    const LawOutput o = complete_->command(law_in, bits_);
    d.attraction = o.attraction;
    d.repulsion = o.repulsion;
    return o.u;
  }
  d.attraction = centroidal_control(c.law, c.kp, c.kd, d.integrals.mass, d.centroid, p, v);
  d.repulsion = obstacle_control(p, world_->targets.points, c.mu_o, c.d_o);  // over Q_T, eq. (19)
  return d.attraction + d.repulsion;                                         // eq. (18)
}

}  // namespace uavinspect
