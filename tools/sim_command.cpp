// `uavinspect sim` (alias uavinspect-sim): runs a scenario in one process (every agent core
// stepped through the same per-agent step the agent processes use) and writes a results directory.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "commands.hpp"
#include "setup_progress.hpp"
#include "uavinspect/mission/mission.hpp"
#include "uavinspect/process/app.hpp"
#include "uavinspect/process/signals.hpp"
#include "uavinspect/recorder/partial_results.hpp"
#include "uavinspect/recorder/results.hpp"

namespace uavinspect::tools {
namespace {

// summary.json's "network" figures of a run with faults (docs/runtime.md, "Loss and delay"):
// what the bus did, what the readers counted, what the autopilots did, deaths and rejoins.
std::map<std::string, std::int64_t> fault_figures(const InProcessRun& run) {
  std::map<std::string, std::int64_t> f = {
      {"sent", run.bus.sent},
      {"delivered", run.bus.delivered},
      {"dropped", run.bus.dropped},
      {"partitioned", run.bus.partitioned},
      {"duplicated", run.bus.duplicated},
      {"dead_agents", static_cast<std::int64_t>(run.deaths.size())},
      {"rejoined_agents", static_cast<std::int64_t>(run.rejoins.size())}};
  runtime::LinkCounters links = runtime::total(run.command_links);
  for (const agent::DriverCounters& d : run.drivers) {
    links += runtime::total(d.positions);
    links += runtime::total(d.bitsets);
    links += d.states;
  }
  f["link_received"] = links.received;
  f["link_gaps"] = links.gaps;
  f["link_late"] = links.late;
  for (const worldsim::AutopilotCounters& a : run.autopilot) {
    f["autopilot_clamped"] += a.clamped;
    f["autopilot_rejected"] += a.rejected;
    f["autopilot_stale_steps"] += a.stale_steps;
    f["autopilot_failsafe_steps"] += a.failsafe_steps;
  }
  return f;
}

/// The last line of a run on stderr.
void print_end_line(const Scenario& world, const MissionResult& r, const RunInfo& info,
                    const std::string& out_dir) {
  std::string reachable;
  if (r.reachable_targets >= 0 &&
      r.reachable_targets < static_cast<std::int64_t>(r.target_time.size())) {
    reachable = " (" + std::to_string(r.reachable_inspected) + " of the " +
                std::to_string(r.reachable_targets) + " reachable targets)";
  }
  // One UAV has no pair: its separation is "-", as in summary.json (null).
  char separation[32] = "-";
  if (world.starts.size() > 1) {
    std::snprintf(separation, sizeof separation, "%.2f m", r.safety.min_separation);
  }
  const std::string ended = ended_by(r, info);
  std::fprintf(stderr,
               "uavinspect-sim: %.1f %% inspected%s, mission time %s s, end %.2f s%s%s%s; "
               "min clearance %.2f m, min separation %s, peak |u| %.3g, peak |v| %.3g; "
               "wall %.2f s -> %s\n",
               100.0 * r.completeness, reachable.c_str(),
               r.mission_time >= 0 ? std::to_string(r.mission_time).c_str() : "-", r.end_time,
               r.stalled ? " (stalled)" : "", r.diverged ? " (diverged)" : "",
               ended.empty() ? "" : (" (" + ended + ")").c_str(), r.safety.min_clearance,
               separation, r.safety.peak_accel, r.safety.peak_speed, info.wall_seconds,
               out_dir.c_str());
}

struct SimOptions {
  std::string config_file;
  std::string out_dir = "results/run";
  bool print_default = false;
  double stall_window = 30.0;
  std::string faults_text;
  std::string clock = "auto";
  double flush_period = 10.0;  ///< [s] wall
  double sensing_radius = 50.0;
};

void add_sim_options(CLI::App& app, SimOptions& o) {
  app.add_option("config", o.config_file, "scenario YAML (default: the embedded paper scenario)");
  app.add_option("-o,--out", o.out_dir, "results directory")->capture_default_str();
  app.add_option(
         "--stall-window", o.stall_window,
         "stop when nothing new was inspected for this long and every UAV is slow [s]; 0 = never")
      ->capture_default_str()
      ->check(process::non_negative_number());
  app.add_option(
      "--faults", o.faults_text,
      "simulate a faulty network in process: drop=P,delay=STEPS,jitter=STEPS,"
      "duplicate=P,seed=N,box_lag=STEPS,world,partition=FROM:TO:ID+ID,crash=ID@STEP[:RESTART],"
      "hang=ID@FROM:TO (docs/runtime.md)");
  app.add_option("--clock", o.clock,
                 "lockstep (the world waits for every command) or realtime (zero-order hold of "
                 "the newest command each step); auto: realtime when --faults is given")
      ->check(CLI::IsMember({"auto", "lockstep", "realtime"}))
      ->capture_default_str();
  app.add_option("--flush-period", o.flush_period,
                 "write the results directory every this many wall seconds while the run goes "
                 "(summary.json \"ended\": \"running\"); 0 = only at the end")
      ->capture_default_str()
      ->check(process::non_negative_number());
  app.add_option("--sensing-radius", o.sensing_radius,
                 "range of each UAV's proximity sensor [m]; 0 = none (docs/runtime.md)")
      ->capture_default_str()
      ->check(process::non_negative_number());
  app.add_flag("--print-default-config", o.print_default,
               "print the embedded default config and exit");
}

/// The network of the run (--faults, --clock); its description goes to `info`.
InProcessNetwork network_of(const SimOptions& o, RunInfo& info) {
  InProcessNetwork net;
  if (!o.faults_text.empty()) net.faults = runtime::parse_fault_model(o.faults_text, "--faults");
  net.sensing_radius = o.sensing_radius;
  const bool realtime = o.clock == "realtime" || (o.clock == "auto" && !o.faults_text.empty());
  if (realtime) net.mode = runtime::ClockMode::kRealtime;
  if (realtime || !o.faults_text.empty()) {
    info.network =
        std::string(realtime ? "realtime" : "lockstep") + ", " + runtime::to_string(net.faults);
    std::fprintf(stderr, "uavinspect-sim: in-process network: %s\n", info.network.c_str());
  }
  return net;
}

/// Set-up, run, results. `stop` is the signal that should end the run (0: none); `running` is
/// set once the run starts.
int simulate(const SimOptions& o, const std::atomic<int>& stop, std::atomic<bool>& running) {
  StderrSetupProgress progress("uavinspect-sim");
  const auto setup_start = std::chrono::steady_clock::now();
  progress.begin("config", 0);
  const ScenarioConfig cfg =
      o.config_file.empty() ? default_scenario() : load_config(o.config_file);
  progress.end(cfg.source);
  const auto world = Scenario::build(cfg, &progress);
  const double setup_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - setup_start).count();
  RunInfo info;
  info.setup = progress.stages();
  info.peak_rss_kib_setup = process::peak_rss_kib();
  std::fprintf(stderr, "uavinspect-sim: set-up: %.2f s wall, peak memory %.1f MiB\n", setup_wall,
               static_cast<double>(info.peak_rss_kib_setup) / 1024.0);
  std::fprintf(stderr, "uavinspect-sim: %s, %d UAVs, %zu targets, law %s, rule %s, dt %.4g s\n",
               cfg.source.c_str(), cfg.uav_count, world->targets.size(), to_string(cfg.law),
               to_string(cfg.inspection_rule), cfg.dt);
  MissionOptions opt;
  opt.stall_window = o.stall_window;
  const InProcessNetwork net = network_of(o, info);
  const auto t0 = std::chrono::steady_clock::now();
  const auto wall = [t0] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  PartialResults partial(o.out_dir, o.flush_period, wall);
  RunControl control;
  control.stop = &stop;
  control.after_step = [&](const worldsim::WorldCore& core) {
    info.wall_seconds = wall();
    partial.maybe_write(
        *world, [&core] { return core.snapshot(); }, info);
  };
  running.store(true);
  const InProcessRun run = run_in_process(world, opt, net, {}, control);
  const MissionResult& r = run.result;
  if (run.stopped != 0) info.ended = runtime::ended_by_signal(run.stopped);
  if (!info.network.empty()) info.network_counters = fault_figures(run);
  info.wall_seconds = wall();
  info.peak_rss_kib_end = process::peak_rss_kib();
  write_results(o.out_dir, *world, r, info);
  print_end_line(*world, r, info, o.out_dir);
  if (run.stopped != 0) return 128 + run.stopped;
  return r.complete ? 0 : 3;
}

int run_sim(const SimOptions& o) {
  if (o.print_default) {
    std::cout << default_config_yaml();
    return 0;
  }
  // SIGINT and SIGTERM: during set-up they end the process at once (there is no run to write
  // yet); during the run they end it at the next step, whose results are written as at the time
  // limit, with summary.json "ended": "interrupted" / "terminated", and the exit code is 128 +
  // the signal. The watcher starts before any thread of the run, so every thread inherits the
  // blocked mask.
  std::atomic<int> stop{0};
  std::atomic<bool> running{false};
  runtime::SignalWatcher signals([&stop, &running](int sig) {
    if (!running.load()) {
      std::fprintf(stderr, "uavinspect-sim: %s during set-up; no results written\n",
                   runtime::ended_by_signal(sig));
      std::_Exit(128 + sig);
    }
    stop.store(sig);
  });
  try {
    return simulate(o, stop, running);
  } catch (const InputError& e) {
    std::fprintf(stderr, "uavinspect-sim: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uavinspect-sim: internal error: %s\n", e.what());
    return 1;
  }
}

}  // namespace

process::Command sim_command() {
  return {"sim", "uavinspect-sim",
          "in-process multi-UAV inspection run (the reference runner): CONFIG in, results out",
          [](CLI::App& app) -> std::function<int()> {
            auto o = std::make_shared<SimOptions>();
            add_sim_options(app, *o);
            return [o] { return run_sim(*o); };
          }};
}

}  // namespace uavinspect::tools
