// uavinspect-world: the world simulator process (docs/runtime.md).
//   uavinspect-world --config FILE [--domain D] [--mode lockstep|realtime] [--out DIR] ...
// Integrates every UAV, publishes each one's measured state, evaluates ground-truth inspection,
// ends the mission at 100 % or the time limit and writes the results directory.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

#include "dds_world.hpp"
#include "uavinspect/dds/transport_cli.hpp"
#include "uavinspect/process/app.hpp"

namespace {

// The waits and periods of the world's loop [s].
void add_timing_options(CLI::App& app, uavinspect::worldsim::WorldAppOptions& o) {
  app.add_option("--step-timeout", o.step_timeout,
                 "lock-step: an agent silent this long is dead [s]")
      ->capture_default_str()
      ->check(uavinspect::process::positive_number());
  app.add_option("--heartbeat-timeout", o.heartbeat_timeout,
                 "an agent whose control loop sent no heartbeat for this long is dead [s] "
                 "(default: max(1, 0.05 per agent))")
      ->check(uavinspect::process::positive_number());
  app.add_option(
         "--startup-timeout", o.startup_timeout,
         "wait this long for the agents, then start without those that never said hello [s]")
      ->capture_default_str()
      ->check(uavinspect::process::positive_number());
  app.add_option("--startup-grace", o.startup_grace,
                 "after the start-up timeout, wait this long more for agents still starting [s]")
      ->capture_default_str()
      ->check(uavinspect::process::non_negative_number());
  app.add_option("--rejoin-grace", o.rejoin_grace,
                 "every agent dead: wait this long for one to rejoin before the run ends [s]")
      ->capture_default_str()
      ->check(uavinspect::process::non_negative_number());
  app.add_option(
         "--stall-window", o.world.mission.stall_window,
         "stop when nothing new was inspected for this long and every UAV is slow [s]; 0 = never")
      ->capture_default_str()
      ->check(uavinspect::process::non_negative_number());
  app.add_flag("--exit-reports", o.exit_reports,
               "read the launcher's reports of agent process exits on stdin (\"exited ID HOW\"); "
               "uavinspect run passes it");
  app.add_option("--flush-period", o.flush_period,
                 "write the results directory every this many wall seconds while running; 0 = only "
                 "at the end")
      ->capture_default_str()
      ->check(uavinspect::process::non_negative_number());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace uavinspect;
  worldsim::WorldAppOptions o;
  std::string mode = "lockstep", dynamics = "double-integrator", out = "results/run";
  double tilt_deg = o.world.quadrotor.max_tilt * 180.0 / M_PI;
  CLI::App app{"uavinspect-world: the world simulator of the distributed inspection (Fast DDS)"};
  app.add_option("--config", o.config_file, "scenario YAML (docs/config.md)")->required();
  runtime::add_transport_options(app, o.transport);
  app.add_option("--agents", o.agents, "override uavs.count (the first N start positions)")
      ->check(process::integer_in(1, kMaxUavs));
  app.add_option("--mode", mode, "clock: lockstep (deterministic) or realtime")
      ->capture_default_str()
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--rate", o.rate, "real time: simulated seconds per wall second")
      ->capture_default_str();
  app.add_option("--out", out, "results directory")->capture_default_str();
  add_timing_options(app, o);
  app.add_option("--dynamics", dynamics, "double-integrator (eq. 6) or quadrotor (eqs. 1-5)")
      ->capture_default_str()
      ->check(CLI::IsMember({"double-integrator", "quadrotor"}));
  app.add_option("--mass", o.world.quadrotor.mass, "quadrotor mass [kg]")->capture_default_str();
  app.add_option("--thrust-max", o.world.quadrotor.thrust_max, "quadrotor thrust limit [N]")
      ->capture_default_str();
  app.add_option("--thrust-min", o.world.quadrotor.thrust_min, "quadrotor minimum thrust [N]")
      ->capture_default_str();
  app.add_option("--max-tilt-deg", tilt_deg, "quadrotor tilt limit [deg]")->capture_default_str();
  app.add_option("--attitude-frequency", o.world.quadrotor.attitude_frequency,
                 "attitude loop natural frequency [rad/s]")
      ->capture_default_str();
  std::string clamp = "auto";
  app.add_option("--clamp", clamp,
                 "clamp every command to a_max: auto (for the laws that respect the limits), on, "
                 "off")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--command-validity", o.world.autopilot.command_validity_steps,
                 "real time: a command older than this many steps is not applied again; the UAV "
                 "brakes to a hover and holds")
      ->capture_default_str()
      ->check(process::integer_in(0, 1000000));
  app.add_option("--sensing-radius", o.world.sensing_radius,
                 "range of each UAV's proximity sensor [m]; 0 = none")
      ->capture_default_str()
      ->check(process::non_negative_number());
  std::string level = "info";
  process::add_log_level(app, level);
  if (const auto rc = process::parse(app, argc, argv, "uavinspect-world")) return *rc;
  o.out_dir = out;
  o.world.mode = mode == "realtime" ? runtime::ClockMode::kRealtime : runtime::ClockMode::kLockstep;
  o.world.dynamics = dynamics == "quadrotor" ? worldsim::Dynamics::kQuadrotor
                                             : worldsim::Dynamics::kDoubleIntegrator;
  o.world.quadrotor.max_tilt = tilt_deg * M_PI / 180.0;
  using Clamp = worldsim::AutopilotOptions::Clamp;
  o.world.autopilot.clamp = clamp == "on"    ? Clamp::kOn
                            : clamp == "off" ? Clamp::kOff
                                             : Clamp::kAuto;

  log::init("uavinspect-world", level);
  return process::run_app<worldsim::WorldApp>(o);
}
