#include "uavinspect/mission/mission.hpp"

namespace uavinspect {

agent::BoxPolicy InProcessNetwork::in_process_box_policy() {
  agent::BoxPolicy p;
  p.settle_steps = 0;
  p.settle_wall_s = 0.0;
  return p;
}

namespace {

/// The agents' inputs and outputs of step k, for the observer.
void observe(std::int64_t k, const std::vector<agent::AgentDriver>& agents,
             const StepObserver& observer) {
  std::vector<AgentInput> ins;
  std::vector<AgentOutput> outs;
  for (const agent::AgentDriver& a : agents) {
    const agent::StepResult* r = a.last();
    if (r == nullptr || r->command.step != k) continue;
    ins.push_back(r->input);
    outs.push_back(r->out);
  }
  observer(k, ins, outs);
}

}  // namespace

InProcessRun run_in_process(const std::shared_ptr<const Scenario>& scenario,
                            const MissionOptions& options, const InProcessNetwork& network,
                            const StepObserver& observer, const RunControl& control) {
  const int n = scenario->config.uav_count;
  runtime::MemoryBus bus(n, network.faults);
  worldsim::WorldOptions wo;
  wo.mode = network.mode;
  wo.mission = options;
  worldsim::WorldCore world(scenario, wo);
  std::int64_t k = -1;
  const double wall_per_step = network.wall_per_step;
  const auto clock = [&k, wall_per_step] { return static_cast<double>(k) * wall_per_step; };
  std::vector<agent::AgentDriver> agents;
  agents.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    agents.emplace_back(scenario, i, bus.agent(i), network.box_policy,
                        wall_per_step > 0.0 ? std::function<double()>(clock)
                                            : std::function<double()>());
  }
  bus.set_step(-1);
  for (agent::AgentDriver& a : agents) a.start();

  const bool lockstep = network.mode == runtime::ClockMode::kLockstep;
  runtime::WorldInbox inbox;
  int stopped = 0;
  for (;;) {
    k = world.step();
    bus.set_step(k);
    if (world.begin_step()) break;
    // Stopped from outside: step k ends the run, as the time limit would end it.
    if (control.stop != nullptr && (stopped = control.stop->load()) != 0) break;
    for (const runtime::StateMsg& s : world.states()) bus.world().send(s);
    for (int round = 0; round < network.max_rounds; ++round) {
      for (agent::AgentDriver& a : agents) a.pump();
      inbox.clear();
      bus.world().receive(inbox);
      for (const runtime::CommandMsg& c : inbox.commands) world.on_command(c);
      for (const runtime::AgentLoss& lost : inbox.agents_lost) {
        world.declare_dead(lost.id, lost.reason);
      }
      if (!lockstep || world.all_answered()) break;
    }
    if (lockstep) {
      for (const int uav : world.unanswered()) {
        world.declare_dead(uav, "no command within the in-process round limit");
      }
    }
    if (observer) observe(k, agents, observer);
    if (world.end_step()) break;
    if (control.after_step) control.after_step(world);
  }
  InProcessRun run;
  run.result = world.finish();
  run.stopped = stopped;
  for (const agent::AgentDriver& a : agents) {
    run.agents.push_back(a.node().counters());
    run.rejected.push_back(a.node().plausibility().total());
  }
  run.bus = bus.counters();
  return run;
}

MissionResult run_mission(const std::shared_ptr<const Scenario>& scenario,
                          const MissionOptions& options) {
  return run_in_process(scenario, options).result;
}

}  // namespace uavinspect
