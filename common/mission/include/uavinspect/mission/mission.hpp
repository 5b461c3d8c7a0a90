#pragma once
/// @file mission.hpp The in-process mission runner: the world core and one agent driver per UAV,
/// exactly the logic of the distributed processes, stepped in one process in a fixed order over
/// the in-memory bus (transport/memory_bus.hpp) instead of Fast DDS. Deterministic: the same
/// Scenario and options give a bit-identical result, also with a seeded fault model.
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "uavinspect/agent_node/agent_driver.hpp"
#include "uavinspect/recorder/recorder.hpp"
#include "uavinspect/transport/memory_bus.hpp"
#include "uavinspect/world_core/world_core.hpp"

namespace uavinspect {

/// How the in-process network behaves.
struct InProcessNetwork {
  /// Lock-step: the world waits for every live agent's command before it integrates. Real time:
  /// the world integrates every step with the newest command it has (zero-order hold), as the
  /// distributed real-time mode does on the wall clock; here the clock is the simulated step.
  runtime::ClockMode mode = runtime::ClockMode::kLockstep;
  /// Losses, delays, duplicates, partitions and position-box lag of the bus. The ideal default
  /// reproduces the exchange of docs/architecture.md exactly.
  runtime::FaultModel faults;
  /// The agents' position-box policy. In process a box is in force from the step it was set
  /// (box_lag_steps 0), so nothing needs to settle.
  agent::BoxPolicy box_policy = in_process_box_policy();
  /// The wall clock the agents see at step k is k * wall_per_step [s] (tests of box settling).
  double wall_per_step = 0.0;
  /// Lock-step: pump rounds per step before the missing commands are given up (their agents are
  /// declared dead, as the distributed world does after its step timeout).
  int max_rounds = 64;
  /// Lock-step: pump rounds before an agent gives up waiting for its position query's replies
  /// (the distributed agent's --ack-timeout).
  int query_rounds = 16;
  /// Real time: a live agent without a command for this many steps is declared dead, as the
  /// distributed world learns from the agent's control-loop liveliness (1 s lease). 0: never.
  int lease_steps = 100;
  /// The world's autopilot and proximity sensor (world_core.hpp).
  worldsim::AutopilotOptions autopilot;
  double sensing_radius = 50.0;

  static agent::BoxPolicy in_process_box_policy();
};

/// Called after every agent answered step k, with what each agent was given and returned (tests
/// use it to check cells and message addressing). Agents that did not step at k are left out.
using StepObserver = std::function<void(std::int64_t k, const std::vector<AgentInput>& inputs,
                                        const std::vector<AgentOutput>& outputs)>;

/// Control of a run from outside (uavinspect-sim: signals and partial results).
struct RunControl {
  /// Read at the start of every step k, after the ground truth up to k: non-zero ends the run
  /// at k, as the time limit would (the result's end_time is k dt).
  const std::atomic<int>* stop = nullptr;
  /// Called after every step with the world (e.g. to write partial results).
  std::function<void(const worldsim::WorldCore&)> after_step;
};

/// A whole in-process run: the mission result, and what each agent's node and driver, the bus
/// and the world's autopilot counted (a restarted agent's figures are those of its last life).
struct InProcessRun {
  MissionResult result;
  std::vector<agent::NodeCounters> agents;
  std::vector<agent::DriverCounters> drivers;
  std::vector<std::int64_t> rejected;  ///< samples each agent's plausibility checks dropped
  runtime::BusCounters bus;
  int stopped = 0;  ///< RunControl::stop's value that ended the run; 0: it ended by itself
  std::vector<worldsim::AutopilotCounters> autopilot;
  std::vector<worldsim::Death> deaths;
  std::vector<worldsim::Rejoin> rejoins;
  runtime::LinkTable command_links;  ///< what the world received of each agent's commands
};

InProcessRun run_in_process(const std::shared_ptr<const Scenario>& scenario,
                            const MissionOptions& options = {},
                            const InProcessNetwork& network = {}, const StepObserver& observer = {},
                            const RunControl& control = {});

/// The mission over the ideal in-process network (the reference run).
MissionResult run_mission(const std::shared_ptr<const Scenario>& scenario,
                          const MissionOptions& options = {});

}  // namespace uavinspect
