#include "uavinspect/launcher/run_options.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "uavinspect/base/types.hpp"
#include "uavinspect/process/app.hpp"

namespace uavinspect::launcher {

namespace fs = std::filesystem;

namespace {

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

void add_timing_options(CLI::App& r, RunOptions& o) {
  r.add_option("--rate", o.rate, "real time: simulated seconds per wall second")
      ->capture_default_str()
      ->check(process::positive_number());
  r.add_option("--step-timeout", o.step_timeout, "lock-step: an agent silent this long is dead [s]")
      ->capture_default_str()
      ->check(process::positive_number());
  r.add_option("--startup-timeout", o.startup_timeout,
               "wait this long for every process [s] (default: max(60, 4 per agent))")
      ->check(process::positive_number());
  r.add_option("--heartbeat-timeout", o.heartbeat_timeout,
               "the world declares an agent whose control loop went unheard this long dead [s] "
               "(default: max(1, 0.05 per agent))")
      ->check(process::positive_number());
  r.add_option("--stall-window", o.stall_window,
               "stop a settled run after this long without progress [s]; 0 = never")
      ->capture_default_str()
      ->check(process::non_negative_number());
  r.add_option("--kill-timeout", o.kill_timeout, "SIGKILL a child this long after SIGTERM [s]")
      ->capture_default_str()
      ->check(process::non_negative_number());
  r.add_option("--agent-grace", o.agent_grace,
               "after the world ended, wait this long for agents to leave [s]")
      ->capture_default_str()
      ->check(process::non_negative_number());
  r.add_option("--progress-interval", o.progress_interval,
               "without a terminal, print the progress line this often [s]")
      ->capture_default_str()
      ->check(process::positive_number());
  r.add_option("--restart", o.restart,
               "never, or on-failure: an agent that died while the world runs is started again "
               "with its id (docs/runtime.md, \"Rejoin\")")
      ->capture_default_str();
  r.add_option("--restart-limit", o.restart_limit, "restarts per agent id at most")
      ->capture_default_str()
      ->check(process::integer_at_least(0));
  r.add_option("--restart-delay", o.restart_delay,
               "wait this long before a restart (more than the 3 s participant lease) [s]")
      ->capture_default_str()
      ->check(process::non_negative_number());
}

void check_executable(const std::string& option, const std::string& file) {
  if (access(file.c_str(), X_OK) != 0) {
    throw InputError(option + ": value '" + file + "': expected an executable file (" +
                     std::strerror(errno) + ")");
  }
}

}  // namespace

void add_run_options(CLI::App& r, RunOptions& o, CLI::Option*& view_option) {
  if (o.world_bin.empty()) o.world_bin = UAVINSPECT_WORLD_BIN;
  if (o.agent_bin.empty()) o.agent_bin = UAVINSPECT_AGENT_BIN;
  r.add_option("config", o.config, "scenario YAML (docs/config.md)")->required();
  r.add_option("--agents", o.agents, "number of agents (default: uavs.count of the config)")
      ->check(process::integer_at_least(1));
  r.add_option("--mode", o.mode, "clock: lockstep or realtime")
      ->capture_default_str()
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  r.add_option("-o,--out", o.out, "results directory (logs in DIR/logs)")->capture_default_str();
  r.add_option("--domain", o.domain, "DDS domain id (default: a free one)")
      ->check(process::integer_at_least(0));
  r.add_option("--dynamics", o.dynamics, "double-integrator or quadrotor")
      ->capture_default_str()
      ->check(CLI::IsMember({"double-integrator", "quadrotor"}));
  add_timing_options(r, o);
  r.add_flag("--agent-debug", o.agent_debug,
             "agents write their cells and received bitsets to DIR/logs/agent-I.debug.csv");
  r.add_flag("!--no-exit-reports", o.exit_reports,
             "do not tell the world when an agent process exits: it then notices the death by the "
             "heartbeat alone (docs/runtime.md, \"Detection\")");
  r.add_option("--qos", o.qos,
               "Fast DDS XML profile file (default: the compiled-in config/qos.xml)");
  r.add_option("--profile", o.profile, "participant profile")->capture_default_str();
  r.add_option("--secure", o.secure,
               "run every process with DDS Security from this fleet directory (uavinspect keys "
               "init; docs/security.md)");
  r.add_option("--discovery", o.discovery,
               "simple, server (a Discovery Server on 127.0.0.1, run by the launcher) or auto "
               "(server from " +
                   std::to_string(kDiscoveryServerFrom) + " agents on)")
      ->capture_default_str()
      ->check(CLI::IsMember({"simple", "server", "auto"}));
  process::add_lockstep_delivery(r, o.lockstep_delivery);
  r.add_option("--world-bin", o.world_bin, "uavinspect-world executable")->capture_default_str();
  r.add_option("--agent-bin", o.agent_bin, "uavinspect-agent executable")->capture_default_str();
  r.add_option(
      "--world-arg", o.world_args,
      "extra argument for uavinspect-world (repeatable), e.g. --world-arg=--max-tilt-deg=30");
  view_option = r.add_option("--view", o.view_port,
                             "serve the live 3D view on http://127.0.0.1:PORT/ while the mission "
                             "runs (default PORT: a free one; docs/viewer.md)")
                    ->expected(0, 1)
                    ->check(CLI::Range(0, 65535));
  process::add_log_level(r, o.log_level);
}

RestartPolicy restart_policy(const RunOptions& o) {
  RestartPolicy p;
  p.on_failure = parse_restart_mode(o.restart);
  p.limit = o.restart_limit;
  p.delay_s = o.restart_delay;
  check_restart_policy(p);
  return p;
}

double resolve_startup_timeout(const RunOptions& o, int agents) {
  if (o.startup_timeout > 0.0) return o.startup_timeout;
  // Discovery grows with the square of the participants: on 2 cores 50 agent processes were
  // all ready after 41-153 s in three runs within an hour (2.5 s per agent lost 11 of them),
  // 100 did not match the world within 250 s (docs/runtime.md).
  return std::max(60.0, 4.0 * agents);
}

std::string resolve_discovery(const RunOptions& o, int agents) {
  const bool loopback =
      o.profile == "uavinspect_loopback" || o.profile == "uavinspect_loopback_udp";
  if (o.discovery == "server") {
    if (!o.secure.empty()) {
      throw InputError(
          "--discovery: value 'server': expected simple or auto with --secure (the Discovery "
          "Server is not set up for DDS Security here)");
    }
    if (!loopback) {
      throw InputError("--discovery: value 'server': expected simple or auto with --profile " +
                       o.profile + " (the Discovery Server listens on 127.0.0.1 only)");
    }
    return "server";
  }
  if (o.discovery == "auto" && agents >= kDiscoveryServerFrom && o.secure.empty() && loopback) {
    return "server";
  }
  return "simple";
}

void check_run_options(const RunOptions& o) {
  (void)restart_policy(o);
  (void)resolve_discovery(o, 1);
  check_executable("--world-bin", o.world_bin);
  check_executable("--agent-bin", o.agent_bin);
  // A missing file here, before Fast DDS would print its own three lines about it.
  if (!o.qos.empty() && access(o.qos.c_str(), R_OK) != 0) {
    throw InputError("--qos: value '" + o.qos +
                     "': expected a readable Fast DDS XML profile file (" + std::strerror(errno) +
                     ")");
  }
  const fs::path logs = fs::path(o.out) / "logs";
  const std::string expected = "': expected a writable directory (";
  std::error_code ec;
  fs::create_directories(logs, ec);
  if (ec) throw InputError("--out: value '" + o.out + expected + ec.message() + ")");
  const fs::path probe = logs / (".write-test-" + std::to_string(getpid()));
  {
    std::ofstream f(probe);
    f << "x\n";
    if (!f.flush()) {
      throw InputError("--out: value '" + o.out + expected + "cannot write " + probe.string() +
                       ")");
    }
  }
  fs::remove(probe, ec);
}

fs::path agent_stats_file(const RunOptions& o, int id) {
  return fs::path(o.out) / "logs" / ("agent-" + std::to_string(id) + ".stats.json");
}

namespace {
/// What the world and every agent are given alike.
std::vector<std::string> shared_arguments(const RunOptions& o, int domain) {
  std::vector<std::string> a = {"--config", o.config, "--domain", std::to_string(domain)};
  if (o.agents > 0) a.insert(a.end(), {"--agents", std::to_string(o.agents)});
  if (!o.qos.empty()) a.insert(a.end(), {"--qos", o.qos});
  a.insert(a.end(), {"--profile", o.profile, "--log-level", o.log_level});
  if (!o.secure.empty()) a.insert(a.end(), {"--secure", o.secure});
  if (!o.discovery_server.empty()) a.insert(a.end(), {"--discovery-server", o.discovery_server});
  return a;
}
}  // namespace

std::vector<std::string> world_command(const RunOptions& o, int domain) {
  std::vector<std::string> a = {o.world_bin};
  const std::vector<std::string> shared = shared_arguments(o, domain);
  a.insert(a.end(), shared.begin(), shared.end());
  a.insert(a.end(), {"--mode", o.mode, "--out", o.out, "--rate", number(o.rate), "--dynamics",
                     o.dynamics, "--step-timeout", number(o.step_timeout), "--startup-timeout",
                     number(o.startup_timeout), "--stall-window", number(o.stall_window)});
  if (o.heartbeat_timeout > 0) {
    a.insert(a.end(), {"--heartbeat-timeout", number(o.heartbeat_timeout)});
  }
  if (o.exit_reports) a.push_back("--exit-reports");
  a.insert(a.end(), o.world_args.begin(), o.world_args.end());
  return a;
}

std::vector<std::string> agent_command(const RunOptions& o, int domain, int id) {
  std::vector<std::string> a = {o.agent_bin};
  const std::vector<std::string> shared = shared_arguments(o, domain);
  a.insert(a.end(), shared.begin(), shared.end());
  a.insert(a.end(),
           {"--id", std::to_string(id), "--startup-timeout", number(o.startup_timeout), "--stats",
            agent_stats_file(o, id).string(), "--lockstep-delivery", o.lockstep_delivery});
  if (o.agent_debug) {
    const fs::path debug =
        fs::path(o.out) / "logs" / ("agent-" + std::to_string(id) + ".debug.csv");
    a.insert(a.end(), {"--debug-log", debug.string()});
  }
  return a;
}

}  // namespace uavinspect::launcher
