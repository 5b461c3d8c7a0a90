// uavinspect-world: the world simulator process (docs/runtime.md).
//   uavinspect-world --config FILE [--domain D] [--mode lockstep|realtime] [--out DIR] ...
// Integrates every UAV, publishes each one's measured state, evaluates ground-truth inspection,
// ends the mission at 100 % or the time limit and writes the results directory.
#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>

#include "dds_world.hpp"
#include "uavinspect/dds/process.hpp"

int main(int argc, char** argv) {
  using namespace uavinspect;
  worldsim::WorldAppOptions o;
  std::string mode = "lockstep", dynamics = "double-integrator", out = "results/run";
  double tilt_deg = o.world.quadrotor.max_tilt * 180.0 / M_PI;
  CLI::App app{"uavinspect-world: the world simulator of the distributed inspection (Fast DDS)"};
  app.add_option("--config", o.config_file, "scenario YAML (docs/config.md)")->required();
  app.add_option("--domain", o.transport.domain, "DDS domain id")->capture_default_str();
  app.add_option("--agents", o.agents, "override uavs.count (the first N start positions)");
  app.add_option("--mode", mode, "clock: lockstep (deterministic) or realtime")
      ->capture_default_str()->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--rate", o.rate, "real time: simulated seconds per wall second")->capture_default_str();
  app.add_option("--out", out, "results directory")->capture_default_str();
  app.add_option("--step-timeout", o.step_timeout, "lock-step: an agent silent this long is dead [s]")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--startup-timeout", o.startup_timeout, "wait this long for the agents [s]")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--stall-window", o.world.mission.stall_window,
                 "stop when nothing new was inspected for this long and every UAV is slow [s]; 0 = never")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--dynamics", dynamics, "double-integrator (eq. 6) or quadrotor (eqs. 1-5)")
      ->capture_default_str()->check(CLI::IsMember({"double-integrator", "quadrotor"}));
  app.add_option("--mass", o.world.quadrotor.mass, "quadrotor mass [kg]")->capture_default_str();
  app.add_option("--thrust-max", o.world.quadrotor.thrust_max, "quadrotor thrust limit [N]")->capture_default_str();
  app.add_option("--thrust-min", o.world.quadrotor.thrust_min, "quadrotor minimum thrust [N]")->capture_default_str();
  app.add_option("--max-tilt-deg", tilt_deg, "quadrotor tilt limit [deg]")->capture_default_str();
  app.add_option("--attitude-frequency", o.world.quadrotor.attitude_frequency,
                 "attitude loop natural frequency [rad/s]")->capture_default_str();
  app.add_option("--qos", o.transport.qos_file, "Fast DDS XML profile file (default: the compiled-in config/qos.xml)");
  app.add_option("--profile", o.transport.profile, "participant profile")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  o.out_dir = out;
  o.world.mode = mode == "realtime" ? runtime::ClockMode::kRealtime : runtime::ClockMode::kLockstep;
  o.world.dynamics = dynamics == "quadrotor" ? worldsim::Dynamics::kQuadrotor
                                             : worldsim::Dynamics::kDoubleIntegrator;
  o.world.quadrotor.max_tilt = tilt_deg * M_PI / 180.0;

  std::unique_ptr<worldsim::WorldApp> w;
  std::atomic<worldsim::WorldApp*> running{nullptr};  // what the signal thread may stop
  runtime::SignalWatcher signals([&running](int) {
    if (auto* p = running.load()) p->stop();
  });
  try {
    w = std::make_unique<worldsim::WorldApp>(o);
    running.store(w.get());
    if (signals.received() != 0) w->stop();  // a signal during start-up
    const int rc = w->run();
    running.store(nullptr);
    if (signals.received() != 0) return 128 + signals.received();
    return rc;
  } catch (const InputError& e) {
    std::fprintf(stderr, "uavinspect-world: error: %s\n", e.what());
    return worldsim::kExitInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uavinspect-world: internal error: %s\n", e.what());
    return worldsim::kExitInternal;
  }
}
