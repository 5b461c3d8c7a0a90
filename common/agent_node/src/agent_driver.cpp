#include "uavinspect/agent_node/agent_driver.hpp"

#include <algorithm>

namespace uavinspect::agent {

AgentDriver::AgentDriver(std::shared_ptr<const Scenario> scenario, int id, runtime::AgentLink& link,
                         BoxPolicy policy, std::function<double()> clock)
    : id_(id),
      link_(link),
      travel_per_step_(scenario->config.v_max * scenario->config.dt),
      node_(std::move(scenario), id, policy),
      clock_(std::move(clock)) {}

void AgentDriver::start(bool rejoining) {
  PositionMsg announcement = node_.announce();
  link_.set_position_region(node_.region());
  if (rejoining) {
    ask_to_rejoin();
    return;
  }
  announcement.seq = ++position_seq_;
  link_.send(announcement);
}

void AgentDriver::ask_to_rejoin() {
  runtime::AgentHello h;
  h.sender = id_;
  h.phase = runtime::AgentPhase::kRunning;
  link_.send(h);
  node_.rejoin();
  pending_.clear();  // states of before the gap
  ++counters_.rejoin_requests;
}

void AgentDriver::count_position(const PositionMsg& m) {
  auto& tracker = position_in_[m.sender];
  const std::uint32_t skipped = tracker.on(m.seq, counters_.positions[m.sender]);
  auto& last = position_last_[m.sender];
  if (skipped > 0 && last.seq != 0) {
    // The skipped samples were written between `last` and `m`; the peer moved at most v_max
    // per step, so if both lie that far inside the box certainly in force, none was filtered.
    const double reach =
        travel_per_step_ * static_cast<double>(std::max<std::int64_t>(1, m.step - last.step));
    const std::int64_t k = node_.last_step() + 1;
    const bool inside = node_.certainly_inside(k, last.position, reach) &&
                        node_.certainly_inside(k, m.position, reach);
    if (!inside) tracker.filtered(skipped, counters_.positions[m.sender]);
  }
  if (m.seq > last.seq) last = m;
}

void AgentDriver::take(runtime::AgentInbox& in) {
  // States first, then what the peers sent (the Fast DDS adapter reads its readers in this
  // order: everything of step k-1 was in the caches before the world wrote state k).
  for (runtime::StateMsg& s : in.states) {
    if (s.uav != id_) continue;
    state_in_.on(s.seq, counters_.states);
    clock_mode_ = s.mode;
    if (!node_.plausibility().accept_state(s)) continue;  // counted there
    if (s.step <= rejoin_asked_) {
      // Written before the world declared this agent dead (it sends a dead UAV no state), read
      // only now, after a stop or a hang: lock-step, a backlog of them stepped on one by one,
      // each waiting for position replies its peers no longer give, held back the step of the
      // readmission, which the world waits for.
      ++counters_.states_before_death;
      continue;
    }
    if (s.mode == runtime::ClockMode::kRealtime) pending_.clear();  // the newest only
    newest_state_ = std::max(newest_state_, s.step);
    pending_.push_back(std::move(s));
  }
  for (const PositionMsg& m : in.positions) {
    if (m.sender != id_) count_position(m);
    node_.on_position(m);
  }
  for (const BitsetMsg& b : in.bitsets) {
    if (b.sender != id_) bitset_in_[b.sender].on(b.seq, counters_.bitsets[b.sender]);
    node_.on_bitset(b, b.recipients.size() == 1 ? b.recipients.front() : -1);
  }
  // Peers' queries are answered at once, also while this agent waits for its own replies.
  for (const runtime::PositionQueryMsg& q : in.queries) {
    if (auto a = node_.answer(q)) {
      link_.send(*a);
      ++counters_.replies_sent;
    }
  }
  for (const runtime::PositionReplyMsg& r : in.replies) node_.on_reply(r);
  for (const runtime::StatusMsg& s : in.status) {
    mission_phase_ = static_cast<int>(s.phase);
    if (s.phase == runtime::Phase::kWaiting) {
      world_absent_.clear();
      for (std::size_t j = 0; j < s.alive.size(); ++j) {
        if (s.alive[j] == 0 && static_cast<int>(j) != id_)
          world_absent_.insert(static_cast<int>(j));
      }
    }
    // The world declared this agent dead (it was stopped, hung or too slow): ask to come back.
    // Not on a status older than a state already taken: the world's "rejoins" status of step k
    // still says dead (the readmission counts from step k + 1) and can arrive with state k + 1;
    // asking again then would clear that state from pending_, and the lock-step world would wait
    // for its command until its timeout (a cascade of deaths in a CI run, 2026-12-24).
    const auto self = static_cast<std::size_t>(id_);
    if (s.phase == runtime::Phase::kRunning && self < s.alive.size() && s.step >= newest_state_) {
      alive_in_world_ = s.alive[self] != 0;
      if (!alive_in_world_) dead_at_ = std::max(dead_at_, s.step);
    }
  }
  for (const int j : in.peers_lost) node_.on_peer_lost(j);
}

std::size_t AgentDriver::peers_accounted() const {
  std::size_t n = world_absent_.size();
  for (const int j : node_.announced_peer_ids()) n += j != id_ && !world_absent_.count(j) ? 1 : 0;
  return n;
}

int AgentDriver::pump() {
  inbox_.clear();
  link_.receive(inbox_);
  take(inbox_);
  if (dead_at_ > rejoin_asked_) {
    rejoin_asked_ = dead_at_;
    ask_to_rejoin();
  }
  int steps = 0;
  while (!pending_.empty()) {
    if (!step_on(pending_.front())) break;
    pending_.pop_front();
    ++steps;
  }
  return steps;
}

bool AgentDriver::step_on(const runtime::StateMsg& state) {
  const double t0 = now();
  std::optional<StepResult> r = node_.step(state, t0);
  if (!r) {
    const runtime::PositionQueryMsg* q = node_.pending_query();
    if (q == nullptr) return true;  // an old state: nothing to do
    if (queried_step_ != state.step) {
      // Lock-step, request outside the box certainly in force: ask every live peer for its
      // step k-1 position inside the request; the step waits for every answer.
      queried_step_ = state.step;
      query_sent_at_ = t0;
      link_.send(*q);
      ++counters_.queries_sent;
    }
    return false;
  }
  const double t1 = now();
  counters_.compute_s += t1 - t0;
  if (queried_step_ == state.step) counters_.query_s += t0 - query_sent_at_;
  publish(*r, state.mode);
  last_ = std::move(r);
  return true;
}

void AgentDriver::publish(const StepResult& r, runtime::ClockMode mode) {
  if (r.new_region) link_.set_position_region(*r.new_region);
  PositionMsg position = r.out.position;
  position.seq = ++position_seq_;
  link_.send(position);
  if (r.out.bitset) {
    // One sample per recipient, each numbered on its own link.
    BitsetMsg one = *r.out.bitset;
    for (const int rec : r.out.bitset->recipients) {
      one.recipients = {rec};
      one.seq = ++bitset_seq_[rec];
      link_.send(one);
    }
  }
  // Lock-step: every step-k sample must be in its readers' caches before the command lets the
  // world publish state k+1.
  if (mode == runtime::ClockMode::kLockstep) link_.flush();
  // What the node counted that can break a lock-step run (the link adds its own), for observers.
  runtime::CommandMsg command = r.command;
  command.seq = ++command_seq_;
  const NodeCounters& n = node_.counters();
  command.problems = static_cast<std::uint32_t>(n.query_timeouts + n.unverified_steps +
                                                n.certain_box_misses + n.late_samples);
  link_.send(command);
}

}  // namespace uavinspect::agent
