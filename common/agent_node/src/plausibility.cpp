#include "uavinspect/agent_node/plausibility.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "uavinspect/scenario/camera_rule.hpp"

namespace uavinspect::agent {

namespace {
constexpr std::size_t kRecentSteps = 8;  ///< accepted samples kept per UAV for duplicate checks
}

Plausibility::Plausibility(std::shared_ptr<const Scenario> world, int self,
                           PlausibilityLimits limits)
    : world_(std::move(world)),
      self_(self),
      limits_(limits),
      v_lim_(limits.speed_factor * world_->config.v_max),
      explained_(world_->targets.size()) {
  // Everybody's first reference: the start position, the same in every process (the config's
  // list or its seeded random placement), as the announcement of step -1.
  for (const Vec3& p : world_->starts) latest_.push_back(Sample{-1, p});
}

double Plausibility::time_of(std::int64_t step) const {
  return static_cast<double>(std::max<std::int64_t>(step, 0)) * world_->config.dt;
}

double Plausibility::lead_cap(std::int64_t latest_step, bool realtime) const {
  return time_of(latest_step) +
         (realtime ? limits_.lead_s : limits_.lead_steps * world_->config.dt);
}

bool Plausibility::in_range(const Vec3& p) const {
  const Box& q = world_->config.region;
  return p.allFinite() && (p - q.center()).norm() <= 3.0 * q.diameter();
}

bool Plausibility::accept_position(const PositionMsg& m, std::int64_t latest_step, bool realtime) {
  const int n = world_->config.uav_count;
  if (m.sender < 0 || m.sender >= n || m.sender == self_) return false;
  const double dt = world_->config.dt;
  if (!in_range(m.position) || !std::isfinite(m.t) || m.step < -1 ||
      std::abs(m.t - time_of(m.step)) > 0.5 * dt ||
      time_of(m.step) > lead_cap(latest_step, realtime) + 0.5 * dt) {
    ++rejections_[m.sender].positions_invalid;
    return false;
  }
  // A step already accepted: only the same position again (a duplicate) is.
  auto& recent = seen_[m.sender];
  if (const auto it = recent.find(m.step); it != recent.end()) {
    if ((it->second - m.position).norm() <= limits_.tolerance) return true;
    ++rejections_[m.sender].positions_jump;
    return false;
  }
  const Sample& ref = latest_[static_cast<std::size_t>(m.sender)];
  const double span = std::abs(time_of(m.step) - time_of(ref.step));
  if ((m.position - ref.p).norm() > v_lim_ * span + limits_.tolerance) {
    ++rejections_[m.sender].positions_jump;
    return false;
  }
  accept(m.sender, Sample{m.step, m.position});
  return true;
}

void Plausibility::own_position(std::int64_t step, const Vec3& p) {
  if (p.allFinite()) accept(self_, Sample{step, p});
}

void Plausibility::accept(int j, const Sample& s) {
  Sample& last = latest_[static_cast<std::size_t>(j)];
  explain(last, s);
  auto& recent = seen_[j];
  recent[s.step] = s.p;
  while (recent.size() > kRecentSteps) recent.erase(recent.begin());
  if (s.step > last.step) last = s;
}

void Plausibility::explain(const Sample& a, const Sample& b) {
  const auto& q = inspected_points(*world_);
  const double r = inspection_reach(*world_);
  if (std::abs(b.step - a.step) == 1) {
    // Consecutive steps: the UAV's own inspection segment (AgentCore::step), older end first.
    const Sample& from = a.step < b.step ? a : b;
    const Sample& to = a.step < b.step ? b : a;
    for (std::size_t l = 0; l < q.size(); ++l) {
      if (!explained_.inspected(l) && first_contact(from.p, to.p, q[l], r) >= 0.0) {
        explained_.mark(l);
      }
    }
    return;
  }
  // Further apart: a path from a to b at speed <= v_lim that came within r of q satisfies
  // |q - a| + |q - b| <= v_lim |t_b - t_a| + 2 r.
  const double reach =
      v_lim_ * std::abs(time_of(b.step) - time_of(a.step)) + 2.0 * r + limits_.tolerance;
  for (std::size_t l = 0; l < q.size(); ++l) {
    if (explained_.inspected(l)) continue;
    const double da = (q[l] - a.p).norm();
    if (da > reach) continue;
    if (da + (q[l] - b.p).norm() <= reach) explained_.mark(l);
  }
}

bool Plausibility::reachable(std::size_t l, int sender, double t_sender, double t_others) const {
  const Vec3& q = inspected_points(*world_)[l];
  const double r = inspection_reach(*world_);
  for (std::size_t j = 0; j < latest_.size(); ++j) {
    const Sample& s = latest_[j];
    const double t = static_cast<int>(j) == sender ? t_sender : t_others;
    const double ball = v_lim_ * std::max(0.0, t - time_of(s.step)) + r + limits_.tolerance;
    if ((q - s.p).norm() <= ball) return true;
  }
  return false;
}

Plausibility::Verdict Plausibility::judge(const BitsetMsg& m, std::int64_t latest_step,
                                          bool realtime) const {
  // The sender's own claims are of its step; what it merged was sent a step earlier (lock-step;
  // real time may merge a peer's set of the same step). No honest peer is more than a lead ahead.
  const double cap = lead_cap(latest_step, realtime);
  const double t_sender = std::min(time_of(m.step), cap);
  const double t_others = std::min(time_of(realtime ? m.step : m.step - 1), cap);
  Verdict v = Verdict::kAccept;
  for (std::size_t w = 0; w < m.words.size(); ++w) {
    for (std::uint64_t bits = m.words[w]; bits != 0; bits &= bits - 1) {
      const std::size_t l = 64 * w + static_cast<std::size_t>(std::countr_zero(bits));
      if (explained_.inspected(l)) continue;
      if (!reachable(l, m.sender, t_sender, t_others)) return Verdict::kReject;
      v = Verdict::kHold;
    }
  }
  return v;
}

bool Plausibility::accept_bitset(const BitsetMsg& m, std::int64_t latest_step, bool realtime) {
  const int n = world_->config.uav_count;
  if (m.sender < 0 || m.sender >= n || m.sender == self_) return false;
  const std::size_t targets = world_->targets.size();
  const double dt = world_->config.dt;
  bool well_formed =
      std::isfinite(m.t) && m.step >= 0 && std::abs(m.t - time_of(m.step)) <= 0.5 * dt;
  std::size_t count = 0;
  if (well_formed) {
    try {
      count = InspectionBits::from_words(targets, m.words).count();  // size, stray bits
    } catch (const std::invalid_argument&) {
      well_formed = false;
    }
  }
  if (!well_formed || count != m.count) {
    ++rejections_[m.sender].bitsets_malformed;
    return false;
  }
  switch (judge(m, latest_step, realtime)) {
    case Verdict::kAccept:
      explained_.merge(InspectionBits::from_words(targets, m.words));
      return true;
    case Verdict::kHold:
      // Bounded: a flood of merely reachable claims is rejected, not stored.
      if (held_.size() < 4 * static_cast<std::size_t>(n)) {
        held_.push_back(m);
        return false;
      }
      break;
    case Verdict::kReject:
      break;
  }
  ++rejections_[m.sender].bitsets_unexplained;
  return false;
}

std::vector<BitsetMsg> Plausibility::release(std::int64_t step, bool realtime) {
  std::vector<BitsetMsg> out;
  std::vector<BitsetMsg> keep;
  for (BitsetMsg& m : held_) {
    if (m.step >= step) {
      keep.push_back(std::move(m));
    } else if (judge(m, step - 1, realtime) == Verdict::kReject) {
      ++rejections_[m.sender].bitsets_unexplained;
    } else {
      // Still only reachable: nothing newer is known of its sender; the balls are sound.
      explained_.merge(InspectionBits::from_words(world_->targets.size(), m.words));
      out.push_back(std::move(m));
    }
  }
  held_ = std::move(keep);
  return out;
}

bool Plausibility::accept_state(const runtime::StateMsg& s) {
  const bool ok = s.s.p.allFinite() && s.s.v.allFinite() && std::isfinite(s.heading) &&
                  std::isfinite(s.gimbal_pitch) && s.step >= 0 &&
                  std::abs(s.t - time_of(s.step)) <= 0.5 * world_->config.dt &&
                  s.alive.size() == static_cast<std::size_t>(world_->config.uav_count);
  if (!ok) ++rejections_[runtime::kWorldSender].states_invalid;
  return ok;
}

std::int64_t Plausibility::total() const {
  std::int64_t t = 0;
  for (const auto& [sender, r] : rejections_) t += r.total();
  return t;
}

}  // namespace uavinspect::agent
