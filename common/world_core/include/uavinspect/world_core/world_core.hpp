#pragma once
/// @file world_core.hpp The world simulator's logic without DDS: every UAV's true state, the
/// dynamics (the double integrator (6), or the quadrotor (1)-(4) through (5)), the commands of
/// the step, who is alive, and the mission bookkeeping through MissionRecorder, the same one
/// run_mission() uses, so both runners write the same results.
///
/// A step k: begin_step() (ground truth up to k; stop?), states() to publish, on_command() for
/// what arrives, then end_step() (record, integrate with each UAV's command held over dt).
/// Lock-step: end_step() only when all_answered() or the missing agents were declared dead.
/// Real time: end_step() on the wall-clock tick with each UAV's newest command (zero-order hold).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uavinspect/paper/quadrotor.hpp"
#include "uavinspect/recorder/recorder.hpp"
#include "uavinspect/transport/messages.hpp"

namespace uavinspect::worldsim {

enum class Dynamics { kDoubleIntegrator, kQuadrotor };

struct WorldOptions {
  runtime::ClockMode mode = runtime::ClockMode::kLockstep;
  Dynamics dynamics = Dynamics::kDoubleIntegrator;
  QuadrotorParams quadrotor;
  MissionOptions mission;
};

struct Death {
  int uav = 0;
  std::int64_t step = 0;  ///< the step the world was waiting for / at
  double t = 0.0;         ///< [s] simulated
  std::string reason;
};

class WorldCore {
 public:
  WorldCore(std::shared_ptr<const Scenario> world, WorldOptions options);

  /// Starts step k = step(): evaluates ground truth along the last step's segments. Returns true
  /// when the mission must stop before this step (complete, time limit, or nobody alive).
  bool begin_step();
  /// The measured states of step k, one per alive UAV, with the alive mask.
  [[nodiscard]] std::vector<runtime::StateMsg> states() const;
  /// Stores a command. Lock-step: only one answering the current step counts. Real time: the
  /// newest (by step, up to the current one) per UAV. Commands of dead UAVs are ignored.
  void on_command(const runtime::CommandMsg& c);
  /// Lock-step: every alive UAV answered the current step.
  [[nodiscard]] bool all_answered() const;
  [[nodiscard]] std::vector<int> unanswered() const;
  /// The world stops listening to `uav`; from the next state on it is marked dead in the alive
  /// mask, and it brakes to a stop and hovers there (a failsafe hold). Idempotent.
  void declare_dead(int uav, const std::string& reason);
  /// Ends step k: records the step and integrates every UAV over dt. Returns true when the
  /// mission must stop (divergence, or settled with nothing new inspected).
  bool end_step();
  /// The result (MissionRecorder::finish() plus the agents' message counters).
  MissionResult finish();
  /// What finish() would return now, the run going on (partial results).
  [[nodiscard]] MissionResult snapshot() const;

  [[nodiscard]] std::int64_t step() const { return k_; }
  [[nodiscard]] double time() const { return static_cast<double>(k_) * world_->config.dt; }
  [[nodiscard]] bool alive(int uav) const { return alive_[static_cast<std::size_t>(uav)] != 0; }
  [[nodiscard]] int alive_count() const;
  [[nodiscard]] const std::vector<std::uint8_t>& alive_mask() const { return alive_; }
  [[nodiscard]] const std::vector<Death>& deaths() const { return deaths_; }
  [[nodiscard]] double completeness() const { return rec_.truth().fraction(); }
  [[nodiscard]] std::size_t inspected() const { return rec_.truth().count(); }
  [[nodiscard]] const Scenario& world() const { return *world_; }
  /// Largest tilt of any UAV so far [rad] (quadrotor dynamics; 0 otherwise).
  [[nodiscard]] double peak_tilt() const;
  /// The status message for `phase`.
  [[nodiscard]] runtime::StatusMsg status(runtime::Phase phase, const std::string& message) const;
  /// The ground truth now, for observers (topic uavinspect/truth): every UAV's true position,
  /// the alive mask, each agent's newest reported message problems, completeness, H, and the
  /// first inspections not taken before (earliest first, at most runtime::kMaxTruthEvents; the
  /// rest come with the next calls). Only this bookkeeping changes: the mission does not.
  runtime::TruthMsg take_truth();
  /// First inspections not yet taken by take_truth().
  [[nodiscard]] bool truth_pending() const;

 private:
  [[nodiscard]] KinematicState kinematic(std::size_t i) const;
  [[nodiscard]] MissionResult with_counters(MissionResult r) const;

  std::shared_ptr<const Scenario> world_;
  WorldOptions opt_;
  MissionRecorder rec_;
  std::vector<KinematicState> di_;  ///< double-integrator states
  std::vector<Quadrotor> quad_;     ///< quadrotor states (Dynamics::kQuadrotor)
  std::vector<std::optional<runtime::CommandMsg>> cmd_;  ///< per UAV: this step's / newest
  std::vector<std::uint8_t> alive_;
  std::vector<Death> deaths_;
  std::vector<VoronoiCell> cells_t0_;
  std::int64_t k_ = 0;
  bool begun_ = false;
  std::int64_t radius_misses_ = 0, positions_ = 0, bitsets_ = 0, words_ = 0;
  std::vector<std::uint32_t> problems_;  ///< per UAV, from its newest command
  // take_truth(): its sample count, the targets already queued, the queue, the events taken.
  std::uint64_t truth_seq_ = 0;
  std::size_t truth_seen_ = 0;
  std::vector<std::uint8_t> truth_queued_;
  std::vector<runtime::InspectionEvent> truth_queue_;
  std::uint32_t truth_taken_ = 0;
};

}  // namespace uavinspect::worldsim
