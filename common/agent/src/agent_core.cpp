#include "uavinspect/agent/agent_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "uavinspect/paper/control.hpp"
#include "uavinspect/planning/complete_law.hpp"

namespace uavinspect {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The flower rule's growth of a ball of radius r [m]: max(min, fraction r) plus the peers'
// prediction error (docs/algorithm.md; chosen at N = 50, docs/performance.md).
constexpr double kFlowerMarginMin = 0.5;
constexpr double kFlowerMarginFraction = 0.05;
// ... times this for the step after a miss.
constexpr double kFlowerRetryFactor = 4.0;

/// The flower rule's certificate: the cell is exact when every ball of its own flower (centred at
/// a vertex v, through the generator g) lies inside one ball of the request its positions passed:
/// a generator that could cut the cell lies in that flower, and every generator inside the
/// request was delivered.
bool flower_covers(const ConvexPolytope& cell, const Vec3& g, const std::vector<FilterBall>& f) {
  for (const Vec3& v : cell.vertices) {
    const FilterBall own{v, (v - g).norm()};
    if (std::none_of(f.begin(), f.end(), [&](const FilterBall& b) { return ball_inside(own, b); }))
      return false;
  }
  return true;
}

}  // namespace

Box PositionFilter::bounds() const {
  const Vec3 h = Vec3::Constant(half_width);
  Box b{centre - h, centre + h};
  if (!flower) return b;
  Box f{Vec3::Constant(kInf), Vec3::Constant(-kInf)};  // lo > hi: nothing
  for (const FilterBall& ball : balls) {
    const Vec3 r = Vec3::Constant(ball.radius);
    f.lo = f.lo.cwiseMin(ball.centre - r);
    f.hi = f.hi.cwiseMax(ball.centre + r);
  }
  return Box{b.lo.cwiseMax(f.lo), b.hi.cwiseMin(f.hi)};
}

PositionFilter PositionFilter::shrunk(double d) const {
  PositionFilter f = *this;
  f.half_width -= d;
  f.balls.clear();
  for (const FilterBall& b : balls) {
    if (b.radius > d) f.balls.push_back({b.centre, b.radius - d});
  }
  return f;
}

std::int64_t bitset_period_steps(double dt) {
  return std::max<std::int64_t>(1, std::llround(1.0 / dt));
}

std::int64_t cost_period_steps(const ScenarioConfig& c) {
  return std::max<std::int64_t>(1, std::llround(c.cost_period / c.dt));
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

  // Algorithm 1 lines 7-9 for the segment flown during the last step (eq. (13) along the path),
  // or, under the camera rule, for what the camera sees now (camera_rule.hpp).
  const bool camera = world_->config.inspection_rule == InspectionRule::kCamera;
  if (camera) {
    const std::vector<int> seen = seen_targets(*world_, in.measured.p, in.camera, bits_);
    for (const int l : seen) bits_.mark(static_cast<std::size_t>(l));
    d.newly_inspected = seen.size();
  } else {
    d.newly_inspected = inspect_segment(world_->projected, last_position_, in.measured.p,
                                        world_->inspection_radius, bits_, nullptr);
  }
  last_position_ = in.measured.p;
  merge_bitsets(in, d);  // lines 2-3
  build_cell(in, d);     // line 4
  // Line 5. The goal-layer laws use M_V and C_V only without a goal (command() integrates then)
  // and H only for the record: the integrals, most of a step's cost, run on the sample steps.
  if (!complete_ || in.step % cost_period_steps(world_->config) == 0) integrate(d);
  // Line 6: the command, eq. (18).
  out.u = command(in, d);
  out.gimbal_pitch = in.camera.pitch;
  if (camera) {
    const std::optional<int> aim =
        camera_aim(*world_, in.measured.p, complete_ ? complete_->goal() : -1, bits_);
    if (aim) {
      const CameraCommand c =
          point_camera(*world_, in.measured.p, in.camera, *aim, world_->config.dt);
      out.yaw_rate = c.yaw_rate;
      out.gimbal_pitch = c.gimbal_pitch;
    }
  }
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
  if (c.position_exchange == PositionExchange::kFlower) track_fixes(in);
  d.cell = voronoi_cell(c.region, generator_, id_, others_);
  d.needed_radius =
      d.cell.polytope.empty() ? 0.0 : 2.0 * d.cell.polytope.max_distance_from(generator_);
  // Sufficient when the box in force held every generator within needed_radius of ours: either
  // it reaches that far around the generator (the box was centred on it), or it covers all of Q.
  // Under the flower rule, when the request's balls held the cell's own flower.
  const bool covers_region = filter_.passes(c.region.lo) && filter_.passes(c.region.hi);
  if (filter_.flower) {
    d.radius_sufficient =
        d.cell.polytope.empty() || flower_covers(d.cell.polytope, generator_, filter_.balls);
  } else {
    d.radius_sufficient = covers_region || d.needed_radius <= filter_.half_width;
  }
}

void AgentCore::track_fixes(const AgentInput& in) {
  // The peers' velocities for the flower rule's prediction, from consecutive fixes of the same
  // sender one to two steps apart (older fixes are too stale); peers not heard are forgotten.
  const double dt = world_->config.dt;
  std::unordered_map<int, Fix> next;
  for (const PositionMsg& m : in.positions) {
    if (m.sender == id_ || dropped(m.sender) || !m.position.allFinite()) continue;
    Fix f{m.t, m.position, Vec3::Zero(), false};
    const auto it = fixes_.find(m.sender);
    if (it != fixes_.end()) {
      const double span = m.t - it->second.t;
      if (span > 0.5 * dt && span <= 2.0 * dt + 1e-9) {
        f.v = (m.position - it->second.p) / span;
        f.has_v = true;
      } else if (span == 0.0) {
        f = it->second;
      }
    }
    auto [slot, fresh] = next.emplace(m.sender, f);
    if (!fresh && m.t > slot->second.t) slot->second = f;
  }
  fixes_ = std::move(next);
}

void AgentCore::integrate(AgentDiagnostics& d) {
  // Line 5: M_V and C_V of eq. (11) under the current inspection status (b_l of eq. (12)).
  for (std::size_t l = 0; l < field_.weights.size(); ++l) field_.weights[l] = bits_.weight(l);
  if (complete_) complete_->shape_weights(bits_, field_.weights);
  d.integrals = integrate_cell(d.cell.polytope, field_, generator_, integration_);
  d.centroid =
      d.integrals.centroid(d.cell.polytope.empty() ? generator_ : d.cell.polytope.centroid());
  d.integrated = true;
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
  const bool was_flower = filter_.flower, was_retry = flower_retry_;
  // Adaptive radius (Cortes et al.): the next cell is exact if every generator within
  // 2 max|p_i - v| is known. The margin covers how far the cell can grow in one step; if the
  // filter in force was too small, listen to all of Q for one step to recover.
  const double speed = std::max(c.v_max, in.measured.v.norm());
  const double margin = std::max(5.0, 0.25 * d.needed_radius) + 4.0 * speed * c.dt;
  const Vec3& next = in.measured.p;  // the generator of the next cell
  filter_.centre = next;
  filter_.half_width = d.radius_sufficient ? d.needed_radius + margin : c.region.diameter();
  filter_.flower = false;
  filter_.balls.clear();
  flower_retry_ = false;
  if (c.position_exchange != PositionExchange::kFlower || d.cell.polytope.empty()) return;
  // Flower rule: one ball per vertex v of this cell, through the next generator, grown by a
  // margin for the vertices' motion in one step (kFlowerMargin*). After a miss the cell may
  // lack a generator, but then it is larger than the true cell and so is its flower: one retry
  // with a wider margin, then the adaptive radius (docs/algorithm.md).
  double factor = 1.0;
  if (!d.radius_sufficient) {
    if (!was_flower || was_retry) return;
    factor = kFlowerRetryFactor;
    flower_retry_ = true;
  }
  filter_.flower = true;
  // The cell of the next step as predicted: the next generator is known; each peer moves on by
  // its velocity from its last two fixes (a_max dt^2 off at most), or stays (v_max dt off).
  std::vector<Generator> predicted = others_;
  bool unknown_velocity = false;
  for (Generator& g : predicted) {
    const auto it = fixes_.find(g.id);
    if (it != fixes_.end() && it->second.has_v) {
      g.position += it->second.v * c.dt;
    } else {
      unknown_velocity = true;
    }
  }
  const VoronoiCell cell = voronoi_cell(c.region, next, id_, predicted);
  const double err = 2.0 * c.a_max * c.dt * c.dt + (unknown_velocity ? 2.0 * c.v_max * c.dt : 0.0);
  double reach = 0.0;
  for (const Vec3& v : cell.polytope.vertices) {
    const double r = (v - next).norm();
    const double grow = factor * (std::max(kFlowerMarginMin, kFlowerMarginFraction * r) + err);
    filter_.balls.push_back({v, r + grow});
    reach = std::max(reach, (v - next).cwiseAbs().maxCoeff() + filter_.balls.back().radius);
  }
  filter_.half_width = reach;  // the cube around the generator that holds every ball
}

Vec3 AgentCore::command(const AgentInput& in, AgentDiagnostics& d) {
  const ScenarioConfig& c = world_->config;
  const Vec3& p = in.measured.p;
  const Vec3& v = in.measured.v;
  if (complete_) {
    peers_.clear();
    for (const PositionMsg& m : in.positions) peers_.push_back({m.sender, m.t, m.position});
    const auto moments = [this, &d] {
      if (!d.integrated) integrate(d);
      return std::pair{d.integrals.mass, d.centroid};
    };
    const LawInput law_in{in.t,    in.measured, peers_,  d.cell,
                          moments, in.sensed,   in.lost, in.peers_may_brake};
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
