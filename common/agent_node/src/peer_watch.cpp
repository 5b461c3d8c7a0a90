#include "uavinspect/agent_node/peer_watch.hpp"

#include <algorithm>
#include <cmath>

namespace uavinspect::agent {

PeerWatch::PeerWatch(const ScenarioConfig& config, int id, LossPolicy policy)
    : dt_(config.dt),
      a_max_(config.a_max),
      v_max_(config.v_max),
      flower_(config.position_exchange == PositionExchange::kFlower),
      id_(id),
      policy_(policy) {}

void PeerWatch::heard(const PositionMsg& m) {
  if (m.sender == id_ || !m.position.allFinite()) return;
  Known& k = known_[m.sender];
  if (m.step <= k.heard_step) return;  // late: a newer one is known
  if (k.heard_step >= -1 && m.step > k.step && m.t > k.t) {
    k.v = (m.position - k.p) / (m.t - k.t);
    k.has_v = m.t - k.t <= 1.0 + 1e-9;  // fixes further apart are too stale to differentiate
  }
  if (m.step >= k.step) {
    k.p = m.position;
    k.t = m.t;
    k.step = m.step;
  }
  k.heard_step = m.step;
}

void PeerWatch::sensed(const runtime::StateMsg& state) {
  if (state.step <= last_step_) return;
  sensed_before_ = state.step == last_step_ + 1 ? std::move(sensed_last_) : std::map<int, Vec3>{};
  sensed_step_ = state.step - 1;
  sensed_last_.clear();
  last_step_ = state.step;
  for (const SensedPeer& s : state.nearby) {
    if (s.id == id_ || !s.p.allFinite() || !s.v.allFinite()) continue;
    sensed_last_[s.id] = s.p;
    Known& k = known_[s.id];
    if (state.step < k.step) continue;
    k.p = s.p;
    k.v = s.v;
    k.has_v = true;
    k.t = s.t;
    k.step = state.step;
  }
}

void PeerWatch::forget(int peer) {
  const auto it = known_.find(peer);
  if (it != known_.end()) it->second.heard_step = -2;
}

LostPeer PeerWatch::region(int peer, const Known& k, bool hard) const {
  // It flies on for up to hold_steps (|u| <= a_max), then brakes straight at a_max: the stop
  // point of straight braking from the last velocity, moved by at most (|v| + a tau) tau for the
  // velocity the hold may have added (the stop point is (|v| / a)-Lipschitz in v), plus the
  // hold's own displacement 1/2 a tau^2.
  const double tau = policy_.hold_steps * dt_;
  const Vec3 v = k.has_v ? k.v : Vec3::Zero();
  const double speed = v.norm();
  const double w = k.has_v ? speed + a_max_ * tau : v_max_ + a_max_ * tau;
  LostPeer l;
  l.id = peer;
  l.from = k.p;
  l.to = k.p + v * tau + v * (speed / (2.0 * a_max_));
  l.radius = 0.5 * a_max_ * tau * tau + w * tau + (k.has_v ? 0.0 : w * w / (2.0 * a_max_));
  l.hard = hard;
  return l;
}

bool PeerWatch::silent(const Known& k, std::int64_t step, const PositionFilter& f) const {
  if (k.heard_step < -1) return false;  // never heard: nothing says it should be
  const std::int64_t age = step - k.heard_step;
  if (age <= policy_.silent_steps) return false;
  // It cannot have left the filter since: its last fix lies deeper inside than v_max allows.
  const PositionFilter inner = f.shrunk(v_max_ * static_cast<double>(age) * dt_);
  return inner.half_width > 0.0 && inner.passes(k.p);
}

void PeerWatch::inputs(const runtime::StateMsg& state, runtime::ClockMode mode,
                       const PositionFilter& filter, const std::set<int>& dropped,
                       AgentInput& in) const {
  const std::int64_t k = state.step;
  const auto used = [&](int j) {
    return std::any_of(in.positions.begin(), in.positions.end(),
                       [j](const PositionMsg& m) { return m.sender == j; });
  };
  std::set<int> sensed_now;
  for (const SensedPeer& s : state.nearby) {
    if (s.id == id_ || !s.p.allFinite() || !s.v.allFinite()) continue;
    // Real time: a peer whose newest position is more than hold_steps old sends no commands
    // either, so its autopilot may be braking it on its own while that position (up to
    // silent_steps old) stays its generator: the sensed state is a separation constraint too,
    // of a peer that does not yield (SIGSTOP test at 83def86: UAV 4 followed UAV 3 at 11.6 m/s on
    // UAV 3's 1 s old position while UAV 3 braked, and came within 1.45 m).
    const auto it_known = known_.find(s.id);
    const bool late =
        mode == runtime::ClockMode::kRealtime &&
        (it_known == known_.end() || it_known->second.heard_step < k - policy_.hold_steps);
    if (used(s.id) && !late) continue;
    bool unheard = dropped.count(s.id) != 0 || late;
    if (!unheard && mode == runtime::ClockMode::kLockstep) {
      const auto before = sensed_before_.find(s.id);
      unheard =
          sensed_step_ == k - 1 && before != sensed_before_.end() && filter.passes(before->second);
    }
    // The flower rule delivers only the peers that can cut the cell: a nearby one it left out is
    // kept apart through the sensor (a separation constraint on its sensed state).
    if (!unheard && flower_) unheard = true;
    if (!unheard) continue;
    SensedPeer p = s;
    p.cooperates = s.cooperates && !dropped.count(s.id) && mode == runtime::ClockMode::kLockstep;
    in.sensed.push_back(p);
    sensed_now.insert(s.id);
    ++sensed_used_;
  }
  for (const auto& [j, known] : known_) {
    if (j == id_ || sensed_now.count(j) || used(j)) continue;
    const bool dead = dropped.count(j) != 0;
    if (!dead && !(mode == runtime::ClockMode::kRealtime && silent(known, k, filter))) continue;
    in.lost.push_back(region(j, known, dead));
    ++lost_used_;
  }
}

}  // namespace uavinspect::agent
