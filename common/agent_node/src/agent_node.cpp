#include "uavinspect/agent_node/agent_node.hpp"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <limits>

namespace uavinspect::agent {

Box filter_box(const PositionFilter& f) {
  const Vec3 h = Vec3::Constant(f.half_width);
  return Box{f.centre - h, f.centre + h};
}

bool box_contains(const Box& outer, const Box& inner) {
  return (inner.lo.array() >= outer.lo.array()).all() &&
         (inner.hi.array() <= outer.hi.array()).all();
}

namespace {

Box grown(const Box& b, double m) {
  const Vec3 d = Vec3::Constant(m);
  return Box{b.lo - d, b.hi + d};
}

Box intersection(const Box& a, const Box& b) {
  return Box{a.lo.cwiseMax(b.lo), a.hi.cwiseMin(b.hi)};  // lo > hi somewhere: empty
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// The request's balls grown by `grow`, without those inside another, merged pairwise (nearest
// centres first, into the smallest ball holding both) down to runtime::kMaxRegionBalls.
std::vector<FilterBall> merged_balls(const std::vector<FilterBall>& request, double grow) {
  std::vector<FilterBall> in;
  for (const FilterBall& b : request) in.push_back({b.centre, b.radius + grow});
  std::vector<FilterBall> out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    bool inside = false;
    for (std::size_t j = 0; j < in.size() && !inside; ++j) {
      // Of two equal balls the first stays.
      inside = j != i && ball_inside(in[i], in[j]) && (!ball_inside(in[j], in[i]) || j < i);
    }
    if (!inside) out.push_back(in[i]);
  }
  while (out.size() > runtime::kMaxRegionBalls) {
    std::size_t a = 0, b = 1;
    double best = kInf;
    for (std::size_t i = 0; i < out.size(); ++i) {
      for (std::size_t j = i + 1; j < out.size(); ++j) {
        const double d = (out[i].centre - out[j].centre).norm();
        if (d < best) {
          best = d;
          a = i;
          b = j;
        }
      }
    }
    const FilterBall& x = out[a];
    const FilterBall& y = out[b];
    FilterBall m;
    if (ball_inside(y, x)) {
      m = x;
    } else if (ball_inside(x, y)) {
      m = y;
    } else {
      m.radius = 0.5 * (best + x.radius + y.radius);
      m.centre = x.centre + (y.centre - x.centre) * ((m.radius - x.radius) / best);
    }
    out[a] = m;
    out.erase(out.begin() + static_cast<std::ptrdiff_t>(b));
  }
  return out;
}
// The reader's first box is in its creation QoS: every writer filters with it from the match on.
constexpr std::int64_t kCreation = std::numeric_limits<std::int64_t>::min() / 2;

std::string fmt17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

AgentNode::AgentNode(std::shared_ptr<const Scenario> world, int id, BoxPolicy policy,
                     PlausibilityLimits limits, LossPolicy loss)
    : world_(std::move(world)),
      id_(id),
      policy_(policy),
      loss_(loss),
      core_(world_, id),
      peers_(world_->config, id, loss),
      plausible_(world_, id, limits) {}

Box AgentNode::first_box() const {
  // The core's first request is all of Q (AgentCore::announce()).
  PositionFilter f;
  f.centre = world_->config.region.center();
  f.half_width = world_->config.region.diameter();
  return grown(relevant(f), std::max(policy_.grow_min, policy_.grow_fraction * f.half_width));
}

PositionMsg AgentNode::announce() {
  KinematicState s;
  s.p = world_->starts[static_cast<std::size_t>(id_)];
  PositionMsg m = core_.announce(s);
  region_ = first_box();
  box_history_.assign(1, BoxEntry{kCreation, -kInf, region_});
  published_[m.step] = m;
  announced_ = true;
  return m;
}

void AgentNode::on_position(const PositionMsg& m) {
  if (m.sender == id_ || m.sender < 0 || m.sender >= world_->config.uav_count) return;
  ++counters_.positions_received;
  if (mode_ == Mode::kLockstep && m.step >= 0 && !dropped_.count(m.sender)) {
    const auto used = cache_requests_.find(m.step + 1);
    const auto per = positions_.find(m.sender);
    const bool seen = per != positions_.end() && per->second.count(m.step) > 0;  // a repeat
    if (used != cache_requests_.end() && !seen && used->second.passes(m.position)) {
      ++counters_.late_samples;
    }
  }
  if (!plausible_.accept_position(m, last_step_, mode_ == Mode::kRealtime)) return;  // counted
  // Real time: a peer the transport lost that speaks again is back.
  if (m.step >= 0 && link_lost_.erase(m.sender) > 0) update_drop(m.sender);
  peers_.heard(m);
  announced_peers_.insert(m.sender);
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
  if (mode_ == Mode::kLockstep && m.step >= 0 && m.step + 1 <= last_step_ &&
      !dropped_.count(m.sender)) {
    const auto per = bitsets_.find(m.sender);
    if (per == bitsets_.end() || per->second.count(m.step) == 0) ++counters_.late_samples;
  }
  if (!plausible_.accept_bitset(m, last_step_, mode_ == Mode::kRealtime)) return;  // counted there
  auto& per = bitsets_[m.sender];
  per[m.step] = m;
  while (per.size() > 4) per.erase(per.begin());
}

void AgentNode::update_drop(int j) {
  const bool lost = world_dead_.count(j) || link_lost_.count(j);
  if (lost && dropped_.insert(j).second) {
    core_.drop_neighbour(j);
    positions_.erase(j);
    bitsets_.erase(j);
    bitset_given_.erase(j);
  } else if (!lost && dropped_.erase(j) > 0) {
    core_.readmit_neighbour(j);
    peers_.forget(j);
    ++counters_.readmitted_peers;
  }
}

void AgentNode::on_peer_lost(int sender) {
  if (sender == id_ || sender < 0 || sender >= world_->config.uav_count) return;
  if (mode_ == Mode::kRealtime) {
    link_lost_.insert(sender);
    update_drop(sender);
  } else if (pending_) {
    // Lock-step: the world's mask decides the drop, but a query does not wait for a peer the
    // transport already saw go.
    pending_->awaited.erase(sender);
  }
}

void AgentNode::rejoin() {
  rejoining_ = true;
  pending_.reset();
}

Box AgentNode::relevant(const PositionFilter& request) const {
  const Box& q = world_->config.region;
  const Box limit = grown(q, policy_.region_margin_fraction * q.diameter());
  const Box r = request.bounds();
  Box c{r.lo.cwiseMax(limit.lo), r.hi.cwiseMin(limit.hi)};
  c.hi = c.hi.cwiseMax(c.lo);  // empty intersections collapse to a point
  return c;
}

void AgentNode::update_box(const PositionFilter& request, std::int64_t k) {
  if (request.flower && world_->config.exchange_filter == ExchangeFilter::kBalls) {
    update_flower_region(request, k);
    return;
  }
  const Box r = relevant(request);
  const double margin = std::max(policy_.grow_min, policy_.grow_fraction * request.half_width);
  const double keep = policy_.keep_fraction * margin;
  const Box& box = region_.box;
  const bool near_edge = !box_contains(grown(box, -keep), r);
  const bool too_big = box.volume() > policy_.shrink_ratio * grown(r, margin).volume();
  if (near_edge || too_big || !region_.balls.empty()) {
    region_ = runtime::PositionRegion(grown(r, margin));
    box_history_.push_back(BoxEntry{k, kInf, region_});
    ++counters_.box_changes;
  }
}

double AgentNode::settle_window() const {
  const double dt = world_->config.dt;
  double window = static_cast<double>(policy_.settle_steps + 1) * dt;
  if (step_wall_.size() >= 2 && policy_.settle_wall_s > 0.0) {
    const auto first = step_wall_.begin(), last = std::prev(step_wall_.end());
    const double wall_per_step =
        (last->second - first->second) / static_cast<double>(last->first - first->first);
    if (wall_per_step > 0.0) {
      window = std::max(window, (policy_.settle_wall_s / wall_per_step + 1.0) * dt);
    }
  } else if (policy_.settle_wall_s > 0.0) {
    window = kInf;  // no pace seen yet
  }
  return window;
}

void AgentNode::update_flower_region(const PositionFilter& request, std::int64_t k) {
  // The request's balls grown by how far they may move before a new region settles at every
  // writer; kept while every request ball lies inside one of them shrunk by the keep margin.
  const double v = world_->config.v_max;
  const double grow = std::max(
      policy_.flower_grow_min,
      std::min(policy_.flower_grow_speeds * v * settle_window(), world_->config.region.diameter()));
  const double keep = policy_.keep_fraction * grow;
  const Box r = relevant(request);
  const bool inside =
      !region_.balls.empty() && box_contains(grown(region_.box, -keep), r) &&
      std::all_of(request.balls.begin(), request.balls.end(), [&](const FilterBall& b) {
        return std::any_of(region_.balls.begin(), region_.balls.end(),
                           [&](const FilterBall& o) { return ball_inside(b, o, keep); });
      });
  const bool too_big = region_.box.volume() > policy_.shrink_ratio * grown(r, grow).volume();
  if (inside && !too_big) return;
  runtime::PositionRegion next(grown(r, grow));
  next.balls = merged_balls(request.balls, grow);
  region_ = std::move(next);
  box_history_.push_back(BoxEntry{k, kInf, region_});
  ++counters_.box_changes;
}

std::size_t AgentNode::settled_index(std::int64_t k) const {
  // Every step k-1 position was written after this node's step k-2 had been called (real time
  // may skip steps: the newest recorded step before it is an earlier, so safe, bound).
  const auto w = step_wall_.upper_bound(k - 2);
  const double written_after = w == step_wall_.begin() ? -kInf : std::prev(w)->second;
  std::size_t s = 0;
  for (std::size_t i = 0; i < box_history_.size(); ++i) {
    const BoxEntry& e = box_history_[i];
    if (e.set_at == kCreation || (e.set_at <= k - 1 - policy_.settle_steps &&
                                  e.stamp + policy_.settle_wall_s <= written_after)) {
      s = i;
    }
  }
  return s;
}

Box AgentNode::certain_box(std::int64_t k) const {
  // The writers apply the newest parameters they received, in order; every box from the newest
  // surely received one on may be the one a writer applied (or, when it filtered with an older
  // one, the one this reader re-evaluated with on arrival).
  const std::size_t s = settled_index(k);
  Box c = box_history_[s].region.box;
  for (std::size_t i = s + 1; i < box_history_.size(); ++i) {
    if (box_history_[i].set_at <= k - 1) c = intersection(c, box_history_[i].region.box);
  }
  return c;
}

bool AgentNode::certainly_inside(std::int64_t k, const Vec3& x, double margin) const {
  const std::size_t s = settled_index(k);
  for (std::size_t i = s; i < box_history_.size(); ++i) {
    if (i > s && box_history_[i].set_at > k - 1) continue;
    if (!box_history_[i].region.shrunk(margin).contains(x)) return false;
  }
  return true;
}

bool AgentNode::covered(std::int64_t k, const PositionFilter& request) const {
  if (!box_contains(certain_box(k), relevant(request))) return false;
  const std::size_t s = settled_index(k);
  for (std::size_t i = s; i < box_history_.size(); ++i) {
    const BoxEntry& e = box_history_[i];
    if ((i > s && e.set_at > k - 1) || e.region.balls.empty()) continue;
    // A region of balls holds a flower request whose every ball lies inside one of its balls;
    // it certifies no cube request.
    if (!request.flower) return false;
    for (const FilterBall& b : request.balls) {
      const bool held = std::any_of(e.region.balls.begin(), e.region.balls.end(),
                                    [&](const FilterBall& o) { return ball_inside(b, o); });
      if (!held) return false;
    }
  }
  return true;
}

const runtime::PositionQueryMsg* AgentNode::pending_query() const {
  return pending_ ? &pending_->query : nullptr;
}

void AgentNode::on_reply(const runtime::PositionReplyMsg& r) {
  if (!pending_ || r.recipient != id_ || r.step != pending_->query.step) return;
  if (!pending_->awaited.count(r.sender) || pending_->replies.count(r.sender)) return;
  if (r.inside && (r.position.sender != r.sender || r.position.step != r.step)) return;
  if (r.inside && !plausible_.accept_position(r.position, last_step_, mode_ == Mode::kRealtime)) {
    return;  // counted there
  }
  ++counters_.replies_received;
  if (r.inside) ++counters_.reply_positions;
  pending_->replies.emplace(r.sender, r);
}

bool AgentNode::replies_complete() const {
  return !pending_ || pending_->replies.size() == pending_->awaited.size();
}

std::vector<int> AgentNode::awaited() const {
  std::vector<int> out;
  if (!pending_) return out;
  for (int j : pending_->awaited) {
    if (!pending_->replies.count(j)) out.push_back(j);
  }
  return out;
}

void AgentNode::abandon_query() {
  if (!pending_ || pending_->abandoned) return;
  pending_->abandoned = true;
  ++counters_.query_timeouts;
}

std::optional<runtime::PositionReplyMsg> AgentNode::answer(const runtime::PositionQueryMsg& q) {
  if (q.sender == id_ || q.sender < 0 || q.sender >= world_->config.uav_count) return std::nullopt;
  const auto it = published_.find(q.step);
  // A step older than the record: no answer. One it has no position of (it was dead or not yet
  // back then): "not inside", which is true.
  if (it == published_.end() && (published_.empty() || q.step < published_.begin()->first)) {
    return std::nullopt;
  }
  runtime::PositionReplyMsg r;
  r.sender = id_;
  r.recipient = q.sender;
  r.step = q.step;
  r.inside = it != published_.end() && q.filter.passes(it->second.position);
  if (r.inside) {
    r.position = it->second;
  } else {
    r.position.sender = id_;
    r.position.step = q.step;
    r.position.position = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  ++counters_.replies_sent;
  return r;
}

std::optional<StepResult> AgentNode::step(const runtime::StateMsg& state, double wall_s) {
  if (!announced_) announce();
  if (state.step <= last_step_) {
    ++counters_.stale_states;
    return std::nullopt;
  }
  begin(state, wall_s);
  // The step k-1 positions are those inside the box in force at their writers; the core's
  // request must lie inside every box that may have been in force then.
  const std::int64_t k = state.step;
  const PositionFilter filter = core_.filter();
  const bool inside = covered(k, filter);
  box_history_.erase(box_history_.begin(),
                     box_history_.begin() + static_cast<std::ptrdiff_t>(settled_index(k)));
  if (!positions_ready(k, filter, inside)) return std::nullopt;
  AgentInput in;
  in.step = k;
  in.t = state.t;
  in.measured = state.s;
  in.camera = {state.heading, state.gimbal_pitch};
  in.peers_may_brake = mode_ == Mode::kRealtime;
  collect_positions(k, filter, in);
  collect_bitsets(k, in);
  peers_.inputs(
      state,
      mode_ == Mode::kRealtime ? runtime::ClockMode::kRealtime : runtime::ClockMode::kLockstep,
      filter, dropped_, in);
  return finish(state, std::move(in));
}

void AgentNode::begin(const runtime::StateMsg& state, double wall_s) {
  const std::int64_t k = state.step;
  mode_ = state.mode == runtime::ClockMode::kRealtime ? Mode::kRealtime : Mode::kLockstep;
  if (pending_ && pending_->query.step != k - 1) pending_.reset();  // a newer state overtook it
  if (step_wall_.emplace(k, wall_s).second) {
    for (BoxEntry& e : box_history_) {
      if (e.stamp == kInf) e.stamp = wall_s;  // set at the end of an earlier step
    }
    while (step_wall_.size() > 4) step_wall_.erase(step_wall_.begin());
  }
  // The world's view of who is alive (lock-step: the only source, so drops are simultaneous);
  // a UAV alive again was readmitted by the world.
  for (std::size_t j = 0; j < state.alive.size(); ++j) {
    const int peer = static_cast<int>(j);
    if (peer == id_) continue;
    if (state.alive[j] == 0 && world_dead_.insert(peer).second) update_drop(peer);
    if (state.alive[j] != 0 && world_dead_.erase(peer) > 0) update_drop(peer);
  }
  peers_.sensed(state);
  if (rejoining_) {
    // Back after a gap (stopped, or restarted with this id): the cell's generator and the
    // inspected segment start from where the UAV is now, and the first request is all of Q.
    core_.announce(state.s);
    rejoining_ = false;
  }
}

bool AgentNode::positions_ready(std::int64_t k, const PositionFilter& filter, bool covered) {
  if (!covered && mode_ == Mode::kLockstep) {
    if (!pending_) {
      Pending p;
      p.query.sender = id_;
      p.query.step = k - 1;
      // The wire's query holds the box only (the IDL's PositionFilter): the flower rule's balls
      // cut the replies here (collect_positions), in process and over DDS alike.
      p.query.filter.centre = filter.centre;
      p.query.filter.half_width = filter.half_width;
      for (int j = 0; j < world_->config.uav_count; ++j) {
        if (j != id_ && !dropped_.count(j)) p.awaited.insert(j);
      }
      pending_ = std::move(p);
      ++counters_.queries;
      ++counters_.box_uncovered;
      if (!replies_complete()) return false;  // ask first (no peer alive: nothing to ask)
    } else if (!replies_complete() && !pending_->abandoned) {
      return false;
    }
  } else if (!covered) {
    ++counters_.box_uncovered;
  }
  if (pending_ && !replies_complete()) ++counters_.unverified_steps;
  if (pending_ && debug_) {
    *debug_ << "query," << k << ',' << pending_->replies.size() << ',' << pending_->awaited.size()
            << '\n';
  }
  return true;
}

void AgentNode::collect_positions(std::int64_t k, const PositionFilter& filter, AgentInput& in) {
  const bool answered = pending_.has_value();
  if (mode_ == Mode::kLockstep && !answered) {
    cache_requests_[k] = filter;
    while (cache_requests_.size() > 3) cache_requests_.erase(cache_requests_.begin());
  }
  for (int j = 0; j < world_->config.uav_count; ++j) {
    if (j == id_ || dropped_.count(j)) continue;
    const PositionMsg* m = nullptr;
    const auto per = positions_.find(j);
    if (answered) {
      const auto rep = pending_->replies.find(j);
      if (rep != pending_->replies.end()) {
        // The peer's own record decides. A replied position inside the certain box must have
        // come through the reader as well; if not, a box took longer than settle_wall_s to reach
        // that writer, and steps without a query may have missed positions too.
        const runtime::PositionReplyMsg& a = rep->second;
        if (a.inside && certainly_inside(k, a.position.position) &&
            (per == positions_.end() || !per->second.count(k - 1))) {
          ++counters_.certain_box_misses;
        }
        // The query carries only the request's box (the flower rule's balls stay here).
        if (a.inside && filter.passes(a.position.position)) in.positions.push_back(a.position);
        continue;
      }
    }
    if (per != positions_.end()) {
      if (mode_ == Mode::kLockstep) {
        auto it = per->second.find(k - 1);
        if (it != per->second.end()) m = &it->second;
      } else if (!per->second.empty()) {
        // Real time: the newest, unless it is stale (the peer is silent; PeerWatch keeps it as
        // an obstacle instead of a generator).
        m = &per->second.rbegin()->second;
        if (m->step < k - loss_.silent_steps) {
          ++counters_.stale_positions;
          m = nullptr;
        }
      }
    }
    if (m != nullptr && filter.passes(m->position)) in.positions.push_back(*m);
  }
  pending_.reset();
}

void AgentNode::collect_bitsets(std::int64_t k, AgentInput& in) {
  // Bitsets held by the checks until the positions of their step were in: those that pass now.
  for (BitsetMsg& b : plausible_.release(k, mode_ == Mode::kRealtime)) {
    bitsets_[b.sender].try_emplace(b.step, std::move(b));
  }
  for (auto& [sender, per] : bitsets_) {
    if (dropped_.count(sender)) continue;
    if (mode_ == Mode::kLockstep) {
      auto it = per.find(k - 1);
      if (it != per.end()) in.bitsets.push_back(it->second);
      continue;
    }
    // Real time: every bitset not given before, except one older than a bitset of the same
    // sender already given (a sender's sets only grow: it carries nothing new).
    auto& newest = bitset_given_[sender];
    for (auto& [step, b] : per) {
      if (step <= newest) {
        ++counters_.late_bitsets;
        continue;
      }
      in.bitsets.push_back(b);
      newest = step;
    }
    per.clear();
  }
}

std::optional<StepResult> AgentNode::finish(const runtime::StateMsg& state, AgentInput in) {
  const std::int64_t k = state.step;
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
  counters_.voronoi_degree += static_cast<std::int64_t>(r.out.diag.cell.neighbours.size());
  counters_.sensed_used += static_cast<std::int64_t>(in.sensed.size());
  counters_.lost_used += static_cast<std::int64_t>(in.lost.size());

  runtime::CommandMsg& c = r.command;
  c.sender = id_;
  c.step = k;
  c.t = state.t;
  c.u = r.out.u;
  c.yaw_rate = r.out.yaw_rate;
  c.gimbal_pitch = r.out.gimbal_pitch;
  c.cell_cost = r.out.diag.integrals.cost;
  c.cost_sampled = r.out.diag.integrated;
  c.cell_volume = r.out.diag.cell.polytope.empty() ? 0.0 : r.out.diag.cell.polytope.volume();
  c.radius_sufficient = r.out.diag.radius_sufficient;
  c.positions_used = static_cast<std::uint32_t>(in.positions.size());
  c.bitsets_used = static_cast<std::uint32_t>(in.bitsets.size());
  c.bitset_words_used = words;
  c.voronoi_degree = static_cast<std::uint32_t>(r.out.diag.cell.neighbours.size());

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
  plausible_.own_position(k, state.s.p);  // explains this UAV's own inspections to the checks

  published_[k] = r.out.position;
  while (published_.size() > 8) published_.erase(published_.begin());

  // Both modes follow the request (hysteresis); in lock-step a box that may not have reached
  // every writer yet is covered by the query above, never guessed.
  const runtime::PositionRegion before = region_;
  update_box(r.out.filter, k);
  if (!runtime::same_region(region_, before)) r.new_region = region_;
  r.input = std::move(in);
  return r;
}

}  // namespace uavinspect::agent
