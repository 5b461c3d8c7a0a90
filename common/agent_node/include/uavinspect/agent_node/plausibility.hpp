#pragma once
/// @file plausibility.hpp What an agent checks of its peers' samples before it uses them, with or
/// without DDS Security (docs/security.md, "Plausibility"): a faulty or compromised agent, or an
/// unauthenticated one on an unsecured network, must not be able to move a peer's generator
/// farther than a UAV can fly, claim inspections nobody could have made, or hand the core NaN.
///
/// - Positions: finite, within 3 diameters of Q's centre (the world stops a run beyond 2), and
///   reachable from the sender's last accepted position at speed_factor * v_max. Every UAV's
///   first reference is its start position (the config fixes it for every process), so a
///   forger cannot seed a history, and a sample stamped further ahead of this agent's clock than
///   an honest peer can be (the lead below) is refused: otherwise a forged far-future sample
///   would pass by the long span and become the reference that the honest ones are then judged
///   by. Of two samples of one step only the first can be accepted.
/// - Bitsets: the size and count of a well-formed set, and every claimed target "explained":
///   some UAV may have come within r of it. From each UAV's accepted positions (this agent's own
///   measured states included): between the samples of two consecutive steps, exactly the
///   targets the UAV itself inspected (the same segment test, first_contact(), on the same
///   doubles); between samples further apart, the ellipsoid |q - p_a| + |q - p_b| <= v_lim
///   (t_b - t_a) + 2 r (a path of speed <= v_lim that came within r of q lies in it); after a
///   UAV's newest known sample, a ball of radius v_lim (T - t_last) + r that grows until the
///   bitset's time T (the sender's step; the others' claims are a step older in lock-step).
///   Bits merged from neighbours' sets are explained by whoever flew there, so honest sets pass
///   (as long as no UAV flies faster than v_lim). A set claiming a target no UAV can have reached
///   is rejected whole; one whose claims are only reachable (not yet explained: the sender's
///   newest position may not have arrived) is held, and judged again by release() when the
///   agent steps, with every position of the bitset's step known.
/// - States: finite position and velocity, a step >= 0 and an alive mask of N entries.
/// Every rejection is counted per sender. The checks only ever drop samples: a run in which no
/// sample is rejected is the run without them, bit for bit.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "uavinspect/agent/agent_core.hpp"
#include "uavinspect/paper/inspection.hpp"
#include "uavinspect/scenario/scenario.hpp"
#include "uavinspect/transport/messages.hpp"

namespace uavinspect::agent {

struct PlausibilityLimits {
  /// v_lim = speed_factor * v_max of the config. The paper's law does not bound the speed by
  /// v_max: 25.5 m/s = 1.70 v_max was the fastest of the six paper configurations (3, 5, 7 UAVs,
  /// paper and complete law), so 3 leaves a margin and still rejects a jump of a few metres.
  double speed_factor = 3.0;
  /// [m] rounding allowance on every distance bound.
  double tolerance = 1e-6;
  /// A position's or bitset's time may lead this agent's latest state by this many steps
  /// (lock-step: a peer may have stepped once more) ...
  int lead_steps = 2;
  /// ... or by this long in real time [s].
  double lead_s = 1.0;
};

/// Rejections of one sender's samples, by reason.
struct Rejections {
  std::int64_t positions_invalid = 0;    ///< NaN, out of range, time not that of the step or
                                         ///< further ahead of this agent's clock than the lead
  std::int64_t positions_jump = 0;       ///< farther than v_lim allows from the last one
  std::int64_t bitsets_malformed = 0;    ///< size, count or time
  std::int64_t bitsets_unexplained = 0;  ///< a target no UAV could have reached
  std::int64_t states_invalid = 0;       ///< the world's (sender -1) measured states
  [[nodiscard]] std::int64_t total() const {
    return positions_invalid + positions_jump + bitsets_malformed + bitsets_unexplained +
           states_invalid;
  }
};

class Plausibility {
 public:
  /// `self`: this agent's id (its own positions come through own_position()).
  Plausibility(std::shared_ptr<const Scenario> world, int self, PlausibilityLimits limits = {});

  /// A peer's position (from the position reader or a query reply); `latest_step` is this
  /// agent's newest state step (-1 before the first), `realtime` its mode. True: use it.
  bool accept_position(const PositionMsg& m, std::int64_t latest_step, bool realtime);
  /// This agent's own measured position at `step` (explains its own inspections).
  void own_position(std::int64_t step, const Vec3& p);
  /// A peer's bitset; `latest_step` is this agent's newest state step, `realtime` its mode.
  /// False when rejected (counted) or held (release() hands it back if it passes later).
  bool accept_bitset(const BitsetMsg& m, std::int64_t latest_step, bool realtime);
  /// The held bitsets of steps before `step` (the agent's step about to be taken), judged
  /// again with what is known now: those that pass, in arrival order; the others are counted.
  std::vector<BitsetMsg> release(std::int64_t step, bool realtime);
  /// The world's measured state of this agent's UAV.
  bool accept_state(const runtime::StateMsg& s);

  /// Rejections by sender (-1: the world); only senders with at least one.
  [[nodiscard]] const std::map<int, Rejections>& rejections() const { return rejections_; }
  [[nodiscard]] std::int64_t total() const;
  [[nodiscard]] double speed_limit() const { return v_lim_; }

 private:
  struct Sample {
    std::int64_t step = -1;
    Vec3 p = Vec3::Zero();
  };
  [[nodiscard]] double time_of(std::int64_t step) const;
  /// The latest time a peer's sample may claim while this agent's newest state is `latest_step`.
  [[nodiscard]] double lead_cap(std::int64_t latest_step, bool realtime) const;
  [[nodiscard]] bool in_range(const Vec3& p) const;
  /// Marks the targets of the stretch between two accepted samples of one UAV.
  void explain(const Sample& a, const Sample& b);
  /// Records an accepted sample of UAV `j` (after the checks).
  void accept(int j, const Sample& s);
  enum class Verdict { kAccept, kHold, kReject };
  /// Every claim explained (accept), else reachable by some UAV by then (hold), else reject.
  [[nodiscard]] Verdict judge(const BitsetMsg& m, std::int64_t latest_step, bool realtime) const;
  /// True when some UAV could have come within r of target `l`: the sender by `t_sender`, the
  /// others by `t_others`.
  [[nodiscard]] bool reachable(std::size_t l, int sender, double t_sender, double t_others) const;

  std::shared_ptr<const Scenario> world_;
  int self_;
  PlausibilityLimits limits_;
  double v_lim_ = 0.0;
  std::vector<Sample> latest_;  ///< per UAV: the accepted sample with the highest step
  std::map<int, std::map<std::int64_t, Vec3>> seen_;  ///< per UAV: accepted samples of recent steps
  InspectionBits explained_;
  std::vector<BitsetMsg> held_;  ///< arrival order; bounded (a flood is rejected)
  std::map<int, Rejections> rejections_;
};

}  // namespace uavinspect::agent
