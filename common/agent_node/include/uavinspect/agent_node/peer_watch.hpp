#pragma once
/// @file peer_watch.hpp What an agent knows of peers it no longer hears (docs/runtime.md,
/// "Failure handling"): the last known state of every peer, from its positions and from the
/// on-board proximity sensor; and, per step, the separation inputs for the peers whose position
/// is missing: the sensed ones (ground truth, AgentInput::sensed) and, for a lost peer out of
/// sensing range, the region it can reach while its vehicle brakes (AgentInput::lost).
///
/// A peer counts as unheard only when its position certainly should have arrived, so that a run
/// in which every peer is heard gets empty inputs and stays bit for bit what it was:
///  - dropped: dead in the world's mask, or (real time) lost by the transport;
///  - lock-step: its sensed position of step k-1 passes the filter the step-k positions were
///    cut with, and no position of step k-1 from it is among them (every live peer's position
///    inside that filter arrives in lock-step, docs/topics.md);
///  - real time: its newest position is older than LossPolicy::silent_steps and still lies so
///    far inside the filter that it cannot have left it by flying at v_max since.
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "uavinspect/agent/agent_core.hpp"
#include "uavinspect/transport/messages.hpp"

namespace uavinspect::agent {

struct LossPolicy {
  /// Steps a lost peer's vehicle may fly on its last command before its autopilot brakes (the
  /// world's AutopilotOptions::command_validity_steps, plus one step of message delay).
  int hold_steps = 4;
  /// Real time: a peer whose newest position is older than this many steps is silent.
  int silent_steps = 100;
};

class PeerWatch {
 public:
  PeerWatch(const ScenarioConfig& config, int id, LossPolicy policy = {});

  /// A position of `m.sender` taken from the transport.
  void heard(const PositionMsg& m);
  /// The proximity sensor's readings of step `state.step` (StateMsg::nearby).
  void sensed(const runtime::StateMsg& state);
  /// A peer is back (alive again in the world's mask, or heard again after a transport loss).
  void forget(int peer);

  /// The separation inputs of step `state.step` for the peers in `dropped` and for those whose
  /// position is missing from `in.positions` (see the file comment); `filter` is the one the
  /// step's positions were cut with. Appends to in.sensed and in.lost.
  void inputs(const runtime::StateMsg& state, runtime::ClockMode mode, const PositionFilter& filter,
              const std::set<int>& dropped, AgentInput& in) const;

  /// Peers given to the law as sensed / lost so far (each peer-step counted once).
  [[nodiscard]] std::int64_t sensed_used() const { return sensed_used_; }
  [[nodiscard]] std::int64_t lost_used() const { return lost_used_; }

 private:
  struct Known {
    double t = 0.0;  ///< [s] of the newest fix
    std::int64_t step = -1;
    Vec3 p = Vec3::Zero(), v = Vec3::Zero();
    bool has_v = false;
    std::int64_t heard_step = -2;  ///< step of the newest position heard (-2: never)
  };
  [[nodiscard]] LostPeer region(int peer, const Known& k, bool hard) const;
  [[nodiscard]] bool silent(const Known& k, std::int64_t step, const PositionFilter& f) const;

  double dt_, a_max_, v_max_;
  bool flower_;  ///< exchange.positions: flower
  int id_;
  LossPolicy policy_;
  std::map<int, Known> known_;
  std::map<int, Vec3> sensed_before_;  ///< sensed positions of the previous state's step
  std::int64_t sensed_step_ = -2;      ///< that step
  std::map<int, Vec3> sensed_last_;    ///< sensed positions of the newest state
  std::int64_t last_step_ = -2;
  mutable std::int64_t sensed_used_ = 0, lost_used_ = 0;
};

}  // namespace uavinspect::agent
