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
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uavinspect/paper/quadrotor.hpp"
#include "uavinspect/recorder/recorder.hpp"
#include "uavinspect/transport/messages.hpp"
#include "uavinspect/transport/sequence.hpp"

namespace uavinspect::worldsim {

enum class Dynamics { kDoubleIntegrator, kQuadrotor };

/// What each UAV's autopilot enforces whatever its agent sends (docs/runtime.md, "The vehicle's
/// autopilot"), modelled on PX4's offboard mode: setpoints must keep coming or the vehicle holds.
struct AutopilotOptions {
  /// kAuto clamps for the laws that respect the limits (complete, greedy, centralised-tour); the
  /// paper's laws fly eq. (18) as written, which has no acceleration bound, so their runs (and
  /// their accel violations) stay those of the paper's model. kOn / kOff force it.
  enum class Clamp { kAuto, kOn, kOff };
  Clamp clamp = Clamp::kAuto;
  /// Real time: a command answering a state more than this many steps old is not applied again;
  /// the vehicle brakes at up to a_max to a hover and holds until a fresh one arrives. Lock-step
  /// commands always answer the current step.
  int command_validity_steps = 3;
};

/// What the autopilot of one UAV did over a run.
struct AutopilotCounters {
  std::int64_t clamped = 0;         ///< commands with |u| > a_max, flown at a_max
  std::int64_t rejected = 0;        ///< commands with a NaN or infinite field, never flown
  std::int64_t held_steps = 0;      ///< real time: steps flown on a command of an earlier step
  std::int64_t stale_steps = 0;     ///< real time: steps in the hold, the newest command too old
  std::int64_t failsafe_steps = 0;  ///< steps in the hold for any reason (dead, stale, rejected)
};

struct WorldOptions {
  runtime::ClockMode mode = runtime::ClockMode::kLockstep;
  Dynamics dynamics = Dynamics::kDoubleIntegrator;
  QuadrotorParams quadrotor;
  MissionOptions mission;
  AutopilotOptions autopilot;
  /// [m] range of the on-board proximity sensor: each state carries the true positions of the
  /// UAVs within it (StateMsg::nearby); 0 switches it off.
  double sensing_radius = 50.0;
};

/// A dead agent the world took back.
struct Rejoin {
  int uav = 0;
  std::int64_t step = 0;  ///< the first step it is alive again
  double t = 0.0;         ///< [s] simulated
};

struct Death {
  int uav = 0;
  std::int64_t step = 0;  ///< the step the world was waiting for / at
  double t = 0.0;         ///< [s] simulated
  std::string reason;
};

/// When the world declares a silent agent dead (docs/runtime.md, "Silence and a stalled receive
/// path"). `age` is, per accepted agent, the wall seconds since its last heartbeat. An agent
/// silent for `timeout` is dead, unless its silence has a shared cause:
/// - every heard agent (two or more) has been silent for `stall_window`: this process's own
///   receive path, or a shared-memory port every agent writes to, is stalling; or
/// - the agent is one of two or more silent agents (each for `stall_window`) whose silences
///   began within `together` of each other: they are all blocked on one thing, most likely a
///   shared-memory port whose interprocess mutex a killed process held (Fast DDS 2.9 locks it
///   with a 1 s timeout, so every write into that port waits a second and fails, until the dead
///   participant's lease removes it; a killed agent is also told by the launcher, at once).
/// Then only a silence of `stalled_timeout` counts, and also for `stall_window` after the stall
/// ended (`since_stall`) or after the agent was last in such a group (`since_together`, per
/// agent; absent: never), so that the agents it held are heard again before they are judged.
/// Agents heartbeat at least every 50 ms in every wait, so live agents do not fall silent for
/// `stall_window` unless something blocks them. One agent alone is judged by `timeout`.
struct SilenceRule {
  double timeout = 1.0;          ///< [s] wall
  double stall_window = 0.3;     ///< [s] wall: every agent silent this long: a shared stall
  double stalled_timeout = 3.0;  ///< [s] wall: the timeout while the stall lasts
  double together = 0.15;        ///< [s] wall: silences that began this close share a cause
};
struct SilenceVerdict {
  std::vector<int> dead;           ///< the agents to declare dead now, in increasing id
  std::vector<double> dead_limit;  ///< [s] per dead agent, the silence that counted
  bool stalled = false;            ///< every heard agent silent for stall_window: a shared stall
  double limit = 0.0;              ///< [s] the silence that counted for an ungrouped agent
  std::vector<int> together;       ///< silent agents in a group (increasing id)
};
/// The heartbeat timeout [s] for a team of `agents` when none is given: max(1 s, 50 ms per
/// agent), runtime::team_silence_timeout (also every DDS writer's least liveliness lease): a
/// bench run at 50 agents lost byte-identity to a starved agent declared dead at 1 s
/// (docs/runtime.md, "Detection").
double default_heartbeat_timeout(int agents);
SilenceVerdict silent_agents(const std::map<int, double>& age, const SilenceRule& rule,
                             double since_stall = std::numeric_limits<double>::infinity(),
                             const std::map<int, double>& since_together = {});

/// An agent process's exit as the launcher reports it on the world's stdin (uavinspect run
/// starts the world with --exit-reports): one line "exited ID HOW", HOW as the launcher
/// describes the wait status ("killed by signal 9 (Killed)", "exit code 1").
struct ExitReport {
  int uav = -1;
  std::string how;
};
/// Parses one such line; std::nullopt, with `error` saying what was expected, otherwise.
std::optional<ExitReport> parse_exit_report(const std::string& line, std::string* error);

class WorldCore {
 public:
  WorldCore(std::shared_ptr<const Scenario> world, WorldOptions options);

  /// Starts step k = step(): evaluates ground truth along the last step's segments. Returns true
  /// when the mission must stop before this step (complete, time limit, or nobody alive).
  bool begin_step();
  /// The measured states of step k, one per alive UAV, with the alive mask and what each UAV's
  /// proximity sensor sees; numbered per UAV (StateMsg::seq). Call once per step.
  [[nodiscard]] std::vector<runtime::StateMsg> states();
  /// Stores a command. Lock-step: only one answering the current step counts. Real time: the
  /// newest (by step, up to the current one) per UAV. Commands of dead UAVs are ignored.
  void on_command(const runtime::CommandMsg& c);
  /// Lock-step: every alive UAV answered the current step.
  [[nodiscard]] bool all_answered() const;
  [[nodiscard]] std::vector<int> unanswered() const;
  /// The world stops listening to `uav`; from the next state on it is marked dead in the alive
  /// mask, and it brakes to a stop and hovers there (a failsafe hold). Idempotent.
  void declare_dead(int uav, const std::string& reason);
  /// A dead agent asked to come back: it is alive again from the next begin_step() on (its UAV
  /// starts from the hold; lock-step waits for it again). Ignored for a live UAV.
  void readmit(int uav);
  /// A readmit() not yet applied (it applies at the next begin_step()).
  [[nodiscard]] bool readmit_pending() const { return !readmit_.empty(); }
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
  [[nodiscard]] const std::vector<Rejoin>& rejoins() const { return rejoins_; }
  [[nodiscard]] const std::vector<AutopilotCounters>& autopilot() const { return autopilot_; }
  /// Whether the autopilot clamps commands to a_max in this run (AutopilotOptions::clamp).
  [[nodiscard]] bool clamps() const { return clamp_; }
  /// What arrived of each agent's commands (transport/sequence.hpp), by UAV.
  [[nodiscard]] const runtime::LinkTable& command_links() const { return command_links_; }
  /// The step of the newest command taken from `uav` (-1: none yet).
  [[nodiscard]] std::int64_t last_command_step(int uav) const {
    return last_command_[static_cast<std::size_t>(uav)];
  }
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
  /// UAV i's camera: its heading (wrapped) and the gimbal pitch in force.
  [[nodiscard]] CameraPose camera(std::size_t i) const;
  [[nodiscard]] MissionResult with_counters(MissionResult r) const;
  /// The acceleration UAV i flies this step (its command through the autopilot); adds its cell
  /// cost to `cost` (or clears `cost_known` when the command did not integrate it) and its
  /// message counters when the command answers this step; sets the yaw rate it flies and the
  /// gimbal pitch the command asks for (both within the limits).
  [[nodiscard]] Vec3 applied(std::size_t i, double& cost, bool& cost_known, double& yaw_rate);

  std::shared_ptr<const Scenario> world_;
  WorldOptions opt_;
  MissionRecorder rec_;
  std::vector<KinematicState> di_;  ///< double-integrator states
  std::vector<Quadrotor> quad_;     ///< quadrotor states (Dynamics::kQuadrotor)
  std::vector<double> yaw_;         ///< [rad] double-integrator headings, unwrapped
  std::vector<double> gimbal_;      ///< [rad] gimbal pitch in force, below the horizontal
  std::vector<std::optional<runtime::CommandMsg>> cmd_;  ///< per UAV: this step's / newest
  std::vector<std::uint8_t> alive_;
  std::vector<char> hold_;  ///< lock-step: this step's answer was rejected
  std::vector<Death> deaths_;
  std::vector<Rejoin> rejoins_;
  std::vector<int> readmit_;  ///< to be alive again at the next begin_step()
  std::vector<AutopilotCounters> autopilot_;
  bool clamp_ = true;
  std::vector<std::uint32_t> state_seq_;
  std::vector<std::int64_t> last_command_;
  std::map<int, runtime::SequenceTracker> command_in_;
  runtime::LinkTable command_links_;
  std::vector<VoronoiCell> cells_t0_;
  std::int64_t k_ = 0;
  bool begun_ = false;
  std::int64_t radius_misses_ = 0, bitsets_ = 0, words_ = 0;
  double last_cost_ = 0.0;    ///< H of the newest step whose every command carried it (truth)
  MessageLocality locality_;  ///< per UAV: answered steps, positions used, Voronoi degree
  std::vector<std::uint32_t> problems_;  ///< per UAV, from its newest command
  // take_truth(): its sample count, the targets already queued, the queue, the events taken.
  std::uint64_t truth_seq_ = 0;
  std::size_t truth_seen_ = 0;
  std::vector<std::uint8_t> truth_queued_;
  std::vector<runtime::InspectionEvent> truth_queue_;
  std::uint32_t truth_taken_ = 0;
};

}  // namespace uavinspect::worldsim
