// uavinspect: the launcher (docs/runtime.md).
//   uavinspect run CONFIG [--agents N] [--mode lockstep|realtime] [--out DIR] [--domain D] ...
// Picks a free DDS domain unless one is given, starts the world simulator and N agents, shows a
// progress line, prefixes and forwards every child's log, stops every child on Ctrl-C / SIGTERM
// (SIGKILL after a timeout), cleans stale shared-memory segments, and exits 0 only when the
// inspection completed.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "supervisor.hpp"
#include "uavinspect/dds/convert.hpp"
#include "uavinspect/dds/participant.hpp"
#include "uavinspect/launcher/report.hpp"
#include "uavinspect/launcher/restart.hpp"

namespace {

using namespace uavinspect;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

struct Options {
  std::string config;
  int agents = 0;
  std::string mode = "lockstep";
  std::string out = "results/run";
  int domain = -1;
  double rate = 1.0;
  std::string dynamics = "double-integrator";
  double step_timeout = 10.0;
  double startup_timeout = 60.0;
  double stall_window = 30.0;
  double kill_timeout = 5.0;
  double agent_grace = 10.0;
  double progress_interval = 5.0;
  bool agent_debug = false;
  std::string qos, profile = "uavinspect_loopback";
  std::string world_bin = UAVINSPECT_WORLD_BIN, agent_bin = UAVINSPECT_AGENT_BIN;
  std::vector<std::string> world_args;
  std::string restart = "never";
  launcher::RestartPolicy restart_policy;
};

std::string find_in_path(const std::string& prog) {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = p.find(':', start);
    const std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const fs::path cand = fs::path(dir.empty() ? "." : dir) / prog;
    if (access(cand.c_str(), X_OK) == 0) return cand.string();
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

class Progress {
 public:
  explicit Progress(bool tty) : tty_(tty) {}
  void clear() {
    if (tty_ && shown_) std::fprintf(stderr, "\r\033[K");
    shown_ = false;
  }
  void line(const std::string& s) {
    clear();
    std::fprintf(stderr, "%s\n", s.c_str());
  }
  void show(const std::string& s, bool periodic_line) {
    if (tty_) {
      std::fprintf(stderr, "\r\033[K%s", s.c_str());
      shown_ = true;
    } else if (periodic_line) {
      std::fprintf(stderr, "%s\n", s.c_str());
    }
  }

 private:
  bool tty_;
  bool shown_ = false;
};

int run(const Options& o) {
  // Validate the scenario first: a bad config is an error before anything starts.
  const ScenarioConfig cfg = runtime::load_runtime_config(o.config, o.agents);
  const auto world = Scenario::build(cfg);
  runtime::check_runtime_limits(*world);
  const int n = cfg.uav_count;
  if (o.domain >= 0) runtime::check_domain(o.domain);

  launcher::Supervisor sup;  // blocks the signals before any thread starts
  const int domain = o.domain >= 0 ? o.domain : runtime::pick_free_domain(static_cast<std::uint64_t>(getpid()));
  const fs::path out = o.out;
  const fs::path logs = out / "logs";
  std::error_code ec;
  fs::create_directories(logs, ec);
  if (ec) throw InputError("--out: value '" + o.out + "': expected a writable directory (" + ec.message() + ")");
  fs::remove(out / "summary.json", ec);
  const auto stats_file = [&](int i) { return logs / ("agent-" + std::to_string(i) + ".stats.json"); };

  runtime::TransportOptions t;
  t.domain = domain;
  t.qos_file = o.qos;
  t.profile = o.profile;
  t.expected_participants = n + 2;
  runtime::load_qos(t);

  Progress progress(isatty(STDERR_FILENO) != 0);
  progress.line("[launcher] " + cfg.source + ": " + std::to_string(n) + " agents, " + o.mode +
                ", DDS domain " + std::to_string(domain) + ", results in " + out.string());

  // Observer: mission status (the world's view of progress and of who is alive).
  runtime::Participant p(t, "uavinspect-launcher");
  auto* status_r = p.reader(p.topic(runtime::topic::kStatus), "uavinspect_mission_status_reader");

  std::vector<std::string> common = {"--config", o.config, "--domain", std::to_string(domain)};
  if (o.agents > 0) {
    common.push_back("--agents");
    common.push_back(std::to_string(o.agents));
  }
  if (!o.qos.empty()) {
    common.push_back("--qos");
    common.push_back(o.qos);
  }
  common.push_back("--profile");
  common.push_back(o.profile);
  std::vector<std::string> wargs = {o.world_bin};
  wargs.insert(wargs.end(), common.begin(), common.end());
  for (const std::string& a : std::vector<std::string>{
           "--mode", o.mode, "--out", out.string(), "--rate", fmt("%.17g", o.rate), "--dynamics",
           o.dynamics, "--step-timeout", fmt("%.17g", o.step_timeout), "--startup-timeout",
           fmt("%.17g", o.startup_timeout), "--stall-window", fmt("%.17g", o.stall_window)}) {
    wargs.push_back(a);
  }
  wargs.insert(wargs.end(), o.world_args.begin(), o.world_args.end());
  sup.start("world", wargs, (logs / "world.log").string());
  const auto agent_args = [&](int i) {
    std::vector<std::string> a = {o.agent_bin};
    a.insert(a.end(), common.begin(), common.end());
    a.push_back("--id");
    a.push_back(std::to_string(i));
    a.push_back("--startup-timeout");
    a.push_back(fmt("%.17g", o.startup_timeout));
    a.push_back("--stats");
    a.push_back(stats_file(i).string());
    if (o.agent_debug) {
      a.push_back("--debug-log");
      a.push_back((logs / ("agent-" + std::to_string(i) + ".debug.csv")).string());
    }
    return a;
  };
  for (int i = 0; i < n; ++i) {
    fs::remove(stats_file(i), ec);  // a stale file must not stand in for a crashed agent
    sup.start("agent " + std::to_string(i), agent_args(i),
              (logs / ("agent-" + std::to_string(i) + ".log")).string());
  }
  launcher::Restarts restarts(o.restart_policy, n);

  const auto sink = [&](const launcher::Child& c, const std::string& line) {
    progress.line("[" + c.name + "] " + line);
  };
  const auto t0 = Clock::now();
  auto last_line = Clock::now();
  std::vector<std::uint8_t> alive(static_cast<std::size_t>(n), 1);
  runtime::StatusMsg last{};
  bool have_status = false;
  int signal_received = 0;
  Clock::time_point stop_since{}, world_exit_at{};
  bool stopping = false, world_done = false;
  std::vector<bool> reported_exit;
  while (!sup.all_exited()) {
    reported_exit.resize(sup.children().size(), false);
    const int sig = sup.poll(std::chrono::milliseconds(100), sink);
    if (sig != 0 && !stopping) {
      signal_received = sig;
      stopping = true;
      stop_since = Clock::now();
      progress.line(std::string("[launcher] ") + strsignal(sig) + ": stopping every process");
      sup.terminate_all();
    }
    // Children that exited.
    std::size_t idx = 0;
    for (launcher::Child& c : sup.children()) {
      if (c.exited && !reported_exit[idx]) {
        reported_exit[idx] = true;
        progress.line("[launcher] " + c.name + " exited: " + launcher::describe_status(c.status));
        if (c.name == "world") {
          world_done = true;
          world_exit_at = Clock::now();
        } else {  // "agent I": --restart may start it again
          const std::string line = restarts.on_exit(std::stoi(c.name.substr(6)), c.status,
                                                    !world_done && !stopping, Clock::now());
          if (!line.empty()) progress.line("[launcher] " + line);
        }
      }
      ++idx;
    }
    for (const int i : restarts.due(Clock::now(), !world_done && !stopping)) {
      const std::string log =
          "agent-" + std::to_string(i) + ".restart-" + std::to_string(restarts.count(i)) + ".log";
      sup.start("agent " + std::to_string(i), agent_args(i), (logs / log).string());
      progress.line("[launcher] agent " + std::to_string(i) + " started again (logs/" + log + ")");
    }
    // The world's status.
    msgs::MissionStatus s;
    eprosima::fastdds::dds::SampleInfo info;
    bool fresh = false;
    while (status_r->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      last = runtime::from_wire(s);
      have_status = true;
      fresh = true;
    }
    if (fresh) {
      for (std::size_t j = 0; j < last.alive.size() && j < alive.size(); ++j) {
        if (alive[j] && !last.alive[j] && last.phase != runtime::Phase::kWaiting) {
          progress.line("[launcher] agent " + std::to_string(j) + " declared dead by the world at t = " +
                        fmt("%.2f", last.t) + " s");
        }
        if (last.phase != runtime::Phase::kWaiting) alive[j] = last.alive[j];
      }
    }
    if (have_status) {
      const int n_alive = static_cast<int>(std::count(alive.begin(), alive.end(), std::uint8_t{1}));
      const double rtf = last.wall_elapsed > 0 ? last.t / last.wall_elapsed : 0.0;
      const bool periodic =
          Clock::now() - last_line > std::chrono::duration<double>(o.progress_interval);
      if (periodic) last_line = Clock::now();
      progress.show("[launcher] t = " + fmt("%.2f", last.t) + " s | " +
                        fmt("%.1f", 100.0 * last.completeness) + " % inspected | agents alive " +
                        std::to_string(n_alive) + "/" + std::to_string(n) + " | real-time factor " +
                        fmt("%.2f", rtf) + "x",
                    periodic);
    }
    // Shutdown: after the world, the agents get a grace period to leave on their own.
    if (world_done && !stopping &&
        Clock::now() - world_exit_at > std::chrono::duration<double>(o.agent_grace)) {
      stopping = true;
      stop_since = Clock::now();
      progress.line("[launcher] agents still running after the world ended: stopping them");
      sup.terminate_all();
    }
    if (stopping && Clock::now() - stop_since > std::chrono::duration<double>(o.kill_timeout)) {
      sup.kill_all();
    }
  }
  progress.clear();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();

  // Stale shared-memory segments of processes that died (fastdds shm clean removes only those).
  const std::string fastdds = find_in_path("fastdds");
  if (!fastdds.empty()) {
    const int st = launcher::run_and_wait({fastdds, "shm", "clean"}, (logs / "shm-clean.log").string(),
                                          std::chrono::seconds(20));
    if (st != 0) progress.line("[launcher] fastdds shm clean: " + launcher::describe_status(st));
  }
  // What it leaves of this run's domain (port files of a killed process that another process of
  // the run still had open): every process of the run has exited, so they are all stale.
  std::size_t removed = 0;
  for (const std::string& f : runtime::shared_memory_files(domain)) {
    removed += fs::remove(f, ec) ? 1 : 0;
  }
  if (removed > 0) {
    progress.line("[launcher] removed " + std::to_string(removed) +
                  " stale shared-memory files of domain " + std::to_string(domain));
  }

  // Report.
  const launcher::Child* w = sup.find("world");
  const int world_status = w ? w->status : -1;
  bool complete = false;
  std::ifstream sf(out / "summary.json");
  if (sf) {
    try {
      const nlohmann::json j = nlohmann::json::parse(sf);
      complete = j.value("complete", false);
      progress.line("[launcher] " + std::string(complete ? "inspection complete" : "inspection incomplete") +
                    ": " + fmt("%.1f", j.value("completeness_percent", 0.0)) + " % inspected" +
                    (j["mission_time_s"].is_number() ? ", mission time " + fmt("%.2f", j["mission_time_s"].get<double>()) + " s" : "") +
                    ", wall " + fmt("%.1f", wall) + " s");
    } catch (const std::exception& e) {
      progress.line(std::string("[launcher] cannot read summary.json: ") + e.what());
    }
  } else {
    progress.line("[launcher] no results were written (" + (out / "summary.json").string() + ")");
  }
  std::ifstream rf(out / "runtime.json");
  if (rf) {
    try {
      nlohmann::json j = nlohmann::json::parse(rf);
      rf.close();
      for (const auto& d : j.at("dead_agents")) {
        progress.line("[launcher] dead agent: " + std::to_string(d.at("uav").get<int>()) + " at t = " +
                      fmt("%.2f", d.at("t_s").get<double>()) + " s (" + d.at("reason").get<std::string>() + ")");
      }
      // Every agent's end-of-run counters, and whether any message was lost (report.hpp).
      std::vector<nlohmann::json> agents;
      for (int i = 0; i < n; ++i) {
        nlohmann::json a;  // null: no file
        std::ifstream af(stats_file(i));
        if (af) {
          try {
            a = nlohmann::json::parse(af);
          } catch (const std::exception& e) {
            progress.line("[launcher] " + stats_file(i).string() + ": unreadable (" + e.what() + ")");
          }
        }
        agents.push_back(std::move(a));
      }
      j = launcher::merge_agent_stats(std::move(j), agents);
      j["launcher_restarts"] = restarts.total();
      if (!j["messages_complete"].get<bool>()) {
        progress.line(std::string("[launcher] warning: messages were lost") +
                      (o.mode == "lockstep" ? "; this lock-step run may differ from uavinspect-sim's:" : ":"));
        for (const auto& line : j["message_problems"]) progress.line("[launcher]   " + line.get<std::string>());
      }
      std::ofstream wf(out / "runtime.json");
      wf << j.dump(2) << "\n";
      if (!wf) progress.line("[launcher] cannot rewrite " + (out / "runtime.json").string());
    } catch (const std::exception& e) {
      progress.line(std::string("[launcher] cannot read runtime.json: ") + e.what());
    }
  }
  if (signal_received != 0) return 128 + signal_received;
  if (!WIFEXITED(world_status)) return 1;
  return complete && WEXITSTATUS(world_status) == 0 ? 0 : std::max(1, WEXITSTATUS(world_status));
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"uavinspect: run the distributed multi-UAV inspection (world simulator + N agents over Fast DDS)"};
  app.require_subcommand(1);
  CLI::App* r = app.add_subcommand("run", "start the world simulator and the agents, wait for the end");
  r->add_option("config", o.config, "scenario YAML (docs/config.md)")->required();
  r->add_option("--agents", o.agents, "number of agents (default: uavs.count of the config)");
  r->add_option("--mode", o.mode, "clock: lockstep or realtime")->capture_default_str()
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  r->add_option("-o,--out", o.out, "results directory (logs in DIR/logs)")->capture_default_str();
  r->add_option("--domain", o.domain, "DDS domain id (default: a free one)");
  r->add_option("--rate", o.rate, "real time: simulated seconds per wall second")->capture_default_str();
  r->add_option("--dynamics", o.dynamics, "double-integrator or quadrotor")->capture_default_str()
      ->check(CLI::IsMember({"double-integrator", "quadrotor"}));
  r->add_option("--step-timeout", o.step_timeout, "lock-step: an agent silent this long is dead [s]")->capture_default_str();
  r->add_option("--startup-timeout", o.startup_timeout, "wait this long for every process [s]")->capture_default_str();
  r->add_option("--stall-window", o.stall_window, "stop a settled run after this long without progress [s]; 0 = never")->capture_default_str();
  r->add_option("--kill-timeout", o.kill_timeout, "SIGKILL a child this long after SIGTERM [s]")->capture_default_str();
  r->add_option("--agent-grace", o.agent_grace, "after the world ended, wait this long for agents to leave [s]")->capture_default_str();
  r->add_option("--progress-interval", o.progress_interval,
                 "without a terminal, print the progress line this often [s]")->capture_default_str();
  r->add_flag("--agent-debug", o.agent_debug, "agents write their cells and received bitsets to DIR/logs/agent-I.debug.csv");
  r->add_option("--qos", o.qos, "Fast DDS XML profile file (default: the compiled-in config/qos.xml)");
  r->add_option("--profile", o.profile, "participant profile")->capture_default_str();
  r->add_option("--world-bin", o.world_bin, "uavinspect-world executable")->capture_default_str();
  r->add_option("--agent-bin", o.agent_bin, "uavinspect-agent executable")->capture_default_str();
  r->add_option("--world-arg", o.world_args, "extra argument for uavinspect-world (repeatable), e.g. --world-arg=--max-tilt-deg=30");
  r->add_option(
       "--restart", o.restart,
       "never, or on-failure: start an agent that died while the world runs again with its id")
      ->capture_default_str();
  r->add_option("--restart-limit", o.restart_policy.limit, "restarts per agent at most")
      ->capture_default_str();
  r->add_option("--restart-delay", o.restart_policy.delay_s,
                "wait this long before a restart (> the 3 s participant lease) [s]")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    o.restart_policy.on_failure = launcher::parse_restart_mode(o.restart);
    launcher::check_restart_policy(o.restart_policy);
    return run(o);
  } catch (const InputError& e) {
    std::fprintf(stderr, "uavinspect: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uavinspect: internal error: %s\n", e.what());
    return 1;
  }
}
