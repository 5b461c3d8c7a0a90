#include "uavinspect/agent_node/agent_driver.hpp"

namespace uavinspect::agent {

AgentDriver::AgentDriver(std::shared_ptr<const Scenario> scenario, int id, runtime::AgentLink& link,
                         BoxPolicy policy, std::function<double()> clock)
    : id_(id), link_(link), node_(std::move(scenario), id, policy), clock_(std::move(clock)) {}

void AgentDriver::start() {
  const PositionMsg announcement = node_.announce();
  link_.set_position_box(node_.box());
  link_.send(announcement);
}

void AgentDriver::take(runtime::AgentInbox& in) {
  // States first, then what the peers sent (the Fast DDS adapter reads its readers in this
  // order: everything of step k-1 was in the caches before the world wrote state k).
  for (runtime::StateMsg& s : in.states) {
    if (s.uav != id_ || !node_.plausibility().accept_state(s)) continue;  // counted there
    if (s.mode == runtime::ClockMode::kRealtime) pending_.clear();        // the newest only
    pending_.push_back(std::move(s));
  }
  for (const PositionMsg& m : in.positions) node_.on_position(m);
  for (const BitsetMsg& b : in.bitsets) {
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
  for (const runtime::StatusMsg& s : in.status) mission_phase_ = static_cast<int>(s.phase);
  for (const int j : in.peers_lost) node_.on_peer_lost(j);
}

int AgentDriver::pump() {
  inbox_.clear();
  link_.receive(inbox_);
  take(inbox_);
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
  if (r.new_box) link_.set_position_box(*r.new_box);
  link_.send(r.out.position);
  if (r.out.bitset) link_.send(*r.out.bitset);
  // Lock-step: every step-k sample must be in its readers' caches before the command lets the
  // world publish state k+1.
  if (mode == runtime::ClockMode::kLockstep) link_.flush();
  // What the node counted that can break a lock-step run (the link adds its own), for observers.
  runtime::CommandMsg c = r.command;
  const NodeCounters& n = node_.counters();
  c.problems =
      static_cast<std::uint32_t>(n.query_timeouts + n.unverified_steps + n.certain_box_misses);
  link_.send(c);
}

}  // namespace uavinspect::agent
