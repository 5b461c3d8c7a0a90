#include "agent_node.hpp"

#include <algorithm>
#include <cstdio>

namespace uavinspect::agent {

Box filter_box(const PositionFilter& f) {
  const Vec3 h = Vec3::Constant(f.half_width);
  return Box{f.centre - h, f.centre + h};
}

bool box_contains(const Box& outer, const Box& inner) {
  return (inner.lo.array() >= outer.lo.array()).all() && (inner.hi.array() <= outer.hi.array()).all();
}

namespace {

Box grown(const Box& b, double m) {
  const Vec3 d = Vec3::Constant(m);
  return Box{b.lo - d, b.hi + d};
}

std::string fmt17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

AgentNode::AgentNode(std::shared_ptr<const World> world, int id, BoxPolicy policy)
    : world_(world), id_(id), policy_(policy), core_(std::move(world), id) {}

PositionMsg AgentNode::announce() {
  KinematicState s;
  s.p = world_->starts[static_cast<std::size_t>(id_)];
  const PositionMsg m = core_.announce(s);
  const PositionFilter& f = core_.filter();
  const double half = f.half_width;
  box_ = grown(relevant(f), std::max(policy_.grow_min, policy_.grow_fraction * half));
  box_history_.assign(1, {-2, box_});
  announced_ = true;
  return m;
}

void AgentNode::on_position(const PositionMsg& m) {
  if (m.sender == id_ || m.sender < 0 || m.sender >= world_->config.uav_count) return;
  ++counters_.positions_received;
  auto& per = positions_[m.sender];
  per[m.step] = m;
  // Keep the few newest steps: lock-step needs k-1 while k may already have arrived.
  while (per.size() > 4) per.erase(per.begin());
}

void AgentNode::on_bitset(const BitsetMsg& m, int recipient) {
  if (m.sender == id_ || m.sender < 0 || m.sender >= world_->config.uav_count) return;
  ++counters_.bitsets_received;
  if (debug_) {
    *debug_ << "bitset," << last_step_ << ',' << m.sender << ',' << m.step << ',' << recipient
            << '\n';
  }
  if (recipient != id_) return;  // the filter should make this impossible; never use it
  auto& per = bitsets_[m.sender];
  per[m.step] = m;
  while (per.size() > 4) per.erase(per.begin());
}

void AgentNode::drop(int j) {
  if (j == id_ || !dropped_.insert(j).second) return;
  core_.drop_neighbour(j);
  positions_.erase(j);
  bitsets_.erase(j);
}

void AgentNode::on_peer_lost(int sender) {
  if (mode_ == Mode::kRealtime) drop(sender);
}

Box AgentNode::relevant(const PositionFilter& request) const {
  const Box& q = world_->config.region;
  const Box limit = grown(q, policy_.region_margin_fraction * q.diameter());
  const Box r = filter_box(request);
  Box c{r.lo.cwiseMax(limit.lo), r.hi.cwiseMin(limit.hi)};
  c.hi = c.hi.cwiseMax(c.lo);  // empty intersections collapse to a point
  return c;
}

void AgentNode::update_box(const PositionFilter& request, std::int64_t k) {
  const Box r = relevant(request);
  const double margin = std::max(policy_.grow_min, policy_.grow_fraction * request.half_width);
  const double keep = policy_.keep_fraction * margin;
  const bool near_edge = !box_contains(grown(box_, -keep), r);
  const bool too_big = box_.volume() > policy_.shrink_ratio * grown(r, margin).volume();
  if (near_edge || too_big) {
    box_ = grown(r, margin);
    box_history_.emplace_back(k, box_);
    ++counters_.box_changes;
    while (box_history_.size() > 8) box_history_.erase(box_history_.begin());
  }
}

std::optional<StepResult> AgentNode::step(const runtime::StateMsg& state) {
  if (!announced_) announce();
  if (state.step <= last_step_) {
    ++counters_.stale_states;
    return std::nullopt;
  }
  const std::int64_t k = state.step;
  mode_ = state.mode == runtime::ClockMode::kRealtime ? Mode::kRealtime : Mode::kLockstep;

  // The world's view of who is alive (lock-step: the only source, so drops are simultaneous).
  for (std::size_t j = 0; j < state.alive.size(); ++j) {
    if (state.alive[j] == 0) drop(static_cast<int>(j));
  }

  // The box in force when the positions used now were written (step k-1): the newest one set
  // at step k-2 or before; the core's request must lie inside it.
  const Box request = relevant(core_.filter());
  const Box* in_force = nullptr;
  for (const auto& [set_at, b] : box_history_) {
    if (set_at <= k - 2) in_force = &b;
  }
  if (in_force == nullptr || !box_contains(*in_force, request)) ++counters_.box_uncovered;

  AgentInput in;
  in.step = k;
  in.t = state.t;
  in.measured = state.s;
  for (auto& [sender, per] : positions_) {
    if (dropped_.count(sender)) continue;
    const PositionMsg* m = nullptr;
    if (mode_ == Mode::kLockstep) {
      auto it = per.find(k - 1);
      if (it != per.end()) m = &it->second;
    } else if (!per.empty()) {
      m = &per.rbegin()->second;
    }
    if (m != nullptr && core_.filter().passes(m->position)) in.positions.push_back(*m);
  }
  for (auto& [sender, per] : bitsets_) {
    if (dropped_.count(sender)) continue;
    if (mode_ == Mode::kLockstep) {
      auto it = per.find(k - 1);
      if (it != per.end()) in.bitsets.push_back(it->second);
    } else {
      for (auto& [s, b] : per) in.bitsets.push_back(b);
      per.clear();
    }
  }
  std::uint32_t words = 0;
  for (const BitsetMsg& b : in.bitsets) words += static_cast<std::uint32_t>(b.words.size());

  StepResult r;
  r.out = core_.step(in);
  last_step_ = k;
  ++counters_.steps;
  if (!r.out.diag.radius_sufficient) ++counters_.radius_misses;
  counters_.positions_used += static_cast<std::int64_t>(in.positions.size());
  counters_.bitsets_used += static_cast<std::int64_t>(in.bitsets.size());
  counters_.bitset_words_used += words;

  runtime::CommandMsg& c = r.command;
  c.sender = id_;
  c.step = k;
  c.t = state.t;
  c.u = r.out.u;
  c.cell_cost = r.out.diag.integrals.cost;
  c.cell_volume = r.out.diag.cell.polytope.empty() ? 0.0 : r.out.diag.cell.polytope.volume();
  c.radius_sufficient = r.out.diag.radius_sufficient;
  c.positions_used = static_cast<std::uint32_t>(in.positions.size());
  c.bitsets_used = static_cast<std::uint32_t>(in.bitsets.size());
  c.bitset_words_used = words;

  if (debug_) {
    *debug_ << "cell," << k << ',' << fmt17(c.cell_volume) << ',';
    for (std::size_t n = 0; n < r.out.diag.cell.neighbours.size(); ++n) {
      *debug_ << (n ? ";" : "") << r.out.diag.cell.neighbours[n];
    }
    // The generator of this step's cell: the own position published at step k-1.
    const Vec3 g = k == 0 ? world_->starts[static_cast<std::size_t>(id_)] : generator_of_step_;
    *debug_ << ',' << fmt17(g.x()) << ',' << fmt17(g.y()) << ',' << fmt17(g.z()) << '\n';
  }
  generator_of_step_ = state.s.p;

  const Box before = box_;
  // Lock-step keeps the first box (all of Q and its margin): a filter change reaches the writers
  // asynchronously, and a jump of the adaptive radius within one step could outrun it, which
  // breaks the bit-identity with run_mission(). Real time follows the request (hysteresis).
  if (mode_ == Mode::kRealtime) update_box(r.out.filter, k);
  if (!box_contains(box_, before) || !box_contains(before, box_)) r.new_box = box_;
  return r;
}

}  // namespace uavinspect::agent
