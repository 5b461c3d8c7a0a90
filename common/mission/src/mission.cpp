#include "uavinspect/mission/mission.hpp"

#include <algorithm>
#include <functional>
#include <memory>

namespace uavinspect {

agent::BoxPolicy InProcessNetwork::in_process_box_policy() {
  agent::BoxPolicy p;
  p.settle_steps = 0;
  p.settle_wall_s = 0.0;
  return p;
}

namespace {

using AgentPtr = std::unique_ptr<agent::AgentDriver>;

/// The agents' inputs and outputs of step k, for the observer.
void observe(std::int64_t k, const std::vector<AgentPtr>& agents, const StepObserver& observer) {
  std::vector<AgentInput> ins;
  std::vector<AgentOutput> outs;
  for (const AgentPtr& a : agents) {
    const agent::StepResult* r = a->last();
    if (r == nullptr || r->command.step != k) continue;
    ins.push_back(r->input);
    outs.push_back(r->out);
  }
  observer(k, ins, outs);
}

/// The in-process mission: the world core, one driver per agent, the bus, and the agents'
/// process faults (crash, restart, hang) applied at the start of their steps.
class Runner {
 public:
  Runner(const std::shared_ptr<const Scenario>& scenario, const MissionOptions& options,
         const InProcessNetwork& network)
      : scenario_(scenario),
        net_(network),
        n_(scenario->config.uav_count),
        bus_(n_, network.faults),
        world_(scenario, world_options(options, network)),
        crashed_(static_cast<std::size_t>(n_), 0),
        hung_(static_cast<std::size_t>(n_), 0) {
    for (int i = 0; i < n_; ++i) agents_.push_back(make_agent(i));
    bus_.set_step(-1);
    for (AgentPtr& a : agents_) a->start();
  }

  InProcessRun run(const StepObserver& observer, const RunControl& control) {
    const bool lockstep = net_.mode == runtime::ClockMode::kLockstep;
    std::vector<std::uint8_t> mask = world_.alive_mask();
    for (;;) {
      k_ = world_.step();
      bus_.set_step(k_);
      apply_process_faults();
      if (world_.begin_step()) break;
      // Stopped from outside: step k ends the run, as the time limit would end it.
      if (control.stop != nullptr && (stopped_ = control.stop->load()) != 0) break;
      for (const runtime::StateMsg& s : world_.states()) bus_.world().send(s);
      // The mission status, as the distributed world's (~10 Hz, and on every change of the
      // alive set): how an agent the world declared dead learns it.
      if (world_.alive_mask() != mask || k_ % 10 == 0) {
        mask = world_.alive_mask();
        bus_.world().send(world_.status(runtime::Phase::kRunning, ""));
      }
      for (int round = 0; round < net_.max_rounds; ++round) {
        pump_agents(lockstep && round >= net_.query_rounds);
        receive();
        if (!lockstep || world_.all_answered()) break;
      }
      if (lockstep) {
        for (const int uav : world_.unanswered()) {
          world_.declare_dead(uav, "no command within the in-process round limit");
        }
      } else {
        check_leases();
      }
      if (observer) observe(k_, agents_, observer);
      if (world_.end_step()) break;
      if (control.after_step) control.after_step(world_);
    }
    return result();
  }

 private:
  static worldsim::WorldOptions world_options(const MissionOptions& options,
                                              const InProcessNetwork& network) {
    worldsim::WorldOptions wo;
    wo.mode = network.mode;
    wo.mission = options;
    wo.autopilot = network.autopilot;
    wo.sensing_radius = network.sensing_radius;
    return wo;
  }

  AgentPtr make_agent(int i) {
    const double wall_per_step = net_.wall_per_step;
    std::function<double()> clock;
    if (wall_per_step > 0.0) {
      clock = [this, wall_per_step] { return static_cast<double>(k_) * wall_per_step; };
    }
    return std::make_unique<agent::AgentDriver>(scenario_, i, bus_.agent(i), net_.box_policy,
                                                clock);
  }

  void apply_process_faults() {
    using Kind = runtime::ProcessFault::Kind;
    for (const runtime::ProcessFault& f : net_.faults.processes) {
      if (f.uav < 0 || f.uav >= n_) continue;
      const auto i = static_cast<std::size_t>(f.uav);
      if (f.kind == Kind::kHang) {
        if (k_ == f.from_step) hung_[i] = 1;
        if (k_ == f.to_step) hung_[i] = 0;
      } else if (k_ == f.from_step) {
        crashed_[i] = 1;
        bus_.disconnect(f.uav);
      } else if (k_ == f.to_step && crashed_[i]) {
        // Restarted with the same id: a new process, which asks the world to take it back.
        crashed_[i] = 0;
        bus_.reconnect(f.uav);
        agents_[i] = make_agent(f.uav);
        agents_[i]->start(true);
      }
    }
  }

  void pump_agents(bool give_up_queries) {
    for (std::size_t i = 0; i < agents_.size(); ++i) {
      if (crashed_[i] || hung_[i]) continue;
      if (give_up_queries && agents_[i]->waiting_for_replies()) agents_[i]->abandon_query();
      agents_[i]->pump();
    }
  }

  void receive() {
    inbox_.clear();
    bus_.world().receive(inbox_);
    for (const runtime::CommandMsg& c : inbox_.commands) world_.on_command(c);
    for (const runtime::AgentHello& h : inbox_.hellos) {
      if (h.sender >= 0 && h.sender < n_ && !world_.alive(h.sender)) world_.readmit(h.sender);
    }
    for (const runtime::AgentLoss& lost : inbox_.agents_lost) {
      world_.declare_dead(lost.id, lost.reason);
    }
  }

  void check_leases() {
    if (net_.lease_steps <= 0) return;
    for (int i = 0; i < n_; ++i) {
      if (!world_.alive(i)) continue;
      if (k_ - std::max<std::int64_t>(0, world_.last_command_step(i)) > net_.lease_steps) {
        world_.declare_dead(i, "no command for the liveliness lease");
      }
    }
  }

  InProcessRun result() {
    InProcessRun run;
    run.result = world_.finish();
    run.stopped = stopped_;
    for (const AgentPtr& a : agents_) {
      run.agents.push_back(a->node().counters());
      run.drivers.push_back(a->counters());
      run.rejected.push_back(a->node().plausibility().total());
    }
    run.bus = bus_.counters();
    run.autopilot = world_.autopilot();
    run.deaths = world_.deaths();
    run.rejoins = world_.rejoins();
    run.command_links = world_.command_links();
    return run;
  }

  std::shared_ptr<const Scenario> scenario_;
  InProcessNetwork net_;
  int n_;
  runtime::MemoryBus bus_;
  worldsim::WorldCore world_;
  std::vector<AgentPtr> agents_;
  std::vector<char> crashed_, hung_;
  runtime::WorldInbox inbox_;
  std::int64_t k_ = -1;
  int stopped_ = 0;  ///< RunControl::stop's value that ended the run
};

}  // namespace

InProcessRun run_in_process(const std::shared_ptr<const Scenario>& scenario,
                            const MissionOptions& options, const InProcessNetwork& network,
                            const StepObserver& observer, const RunControl& control) {
  Runner runner(scenario, options, network);
  return runner.run(observer, control);
}

MissionResult run_mission(const std::shared_ptr<const Scenario>& scenario,
                          const MissionOptions& options) {
  return run_in_process(scenario, options).result;
}

}  // namespace uavinspect
