#pragma once
/// @file run_options.hpp The command line of `uavinspect run` (docs/runtime.md) and what the
/// launcher derives from it without DDS: the checks made before anything starts, and the command
/// lines of the world simulator and of each agent. Tested on its own (tests/launcher).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "uavinspect/launcher/restart.hpp"

namespace uavinspect::launcher {

struct RunOptions {
  std::string config;
  int agents = 0;  ///< > 0 overrides uavs.count; 0: the config's
  std::string mode = "lockstep";
  std::string out = "results/run";
  int domain = -1;  ///< -1: a free one
  double rate = 1.0;
  std::string dynamics = "double-integrator";
  double step_timeout = 10.0;
  /// [s] wall; 0 (the default): resolve_startup_timeout() from the number of agents.
  double startup_timeout = 0.0;
  /// [s] wall, given to the world when > 0; 0 (the default): the world's own default,
  /// worldsim::default_heartbeat_timeout() of the number of agents.
  double heartbeat_timeout = 0.0;
  double stall_window = 30.0;
  double kill_timeout = 5.0;
  double agent_grace = 10.0;
  double progress_interval = 5.0;
  bool agent_debug = false;
  /// Tell the world at once when an agent process exits (its stdin; docs/runtime.md, "Detection").
  bool exit_reports = true;
  std::string qos, profile = "uavinspect_loopback";
  std::string secure;  ///< empty: unsecured; else the fleet directory (docs/security.md)
  std::string world_bin, agent_bin;
  std::vector<std::string> world_args;
  bool view = false;  ///< --view given: serve the live page (docs/viewer.md, "Live")
  int view_port = 0;  ///< its port; 0: a free one
  std::string log_level = "info";
  /// --discovery: simple, server (a Discovery Server the launcher runs on 127.0.0.1) or auto
  /// (server from kDiscoveryServerFrom agents on, unless --secure or a multi-host profile).
  std::string discovery = "auto";
  /// --lockstep-delivery, given to every agent: acknowledged or ordered.
  std::string lockstep_delivery = "acknowledged";
  /// The server's "127.0.0.1:PORT" once the launcher started it (given to every child); empty:
  /// simple discovery.
  std::string discovery_server;
  std::string restart = "never";  ///< --restart: never or on-failure (restart.hpp)
  int restart_limit = 3;
  double restart_delay = 4.0;  ///< [s]
};

/// --discovery auto chooses the Discovery Server from this many agents on (docs/runtime.md,
/// "Many processes").
inline constexpr int kDiscoveryServerFrom = 12;

/// "simple" or "server": what --discovery means for `agents` agents (auto resolved). InputError
/// for server with --secure or with a profile other than the loopback ones.
std::string resolve_discovery(const RunOptions& o, int agents);
/// --startup-timeout, or without it max(60 s, 4 s per agent): how long the world and the agents
/// wait for each other at the start (wall seconds).
double resolve_startup_timeout(const RunOptions& o, int agents);

/// Adds run's options to `app` (the `run` subcommand); `o` holds the defaults and receives the
/// values. `--view` is read through `view_option` (its count tells whether it was given).
void add_run_options(CLI::App& app, RunOptions& o, CLI::Option*& view_option);

/// The checks that need neither the config nor DDS, made before anything starts; throws
/// InputError naming the option, the value and what was expected. The results directory and its
/// logs/ folder are created (and a file written and removed there) so that an unwritable --out is
/// found now, not after the mission.
void check_run_options(const RunOptions& o);

/// The --restart options as a policy; InputError naming the option when one is bad.
RestartPolicy restart_policy(const RunOptions& o);

/// Where each child writes its end-of-run counters (uavinspect-agent --stats).
std::filesystem::path agent_stats_file(const RunOptions& o, int id);

/// The world simulator's command line for a run on `domain`.
std::vector<std::string> world_command(const RunOptions& o, int domain);
/// Agent `id`'s command line for a run on `domain`.
std::vector<std::string> agent_command(const RunOptions& o, int domain, int id);

}  // namespace uavinspect::launcher
