#include "launch.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "live_view.hpp"
#include "observer.hpp"
#include "uavinspect/dds/discovery_server.hpp"
#include "uavinspect/dds/participant.hpp"
#include "uavinspect/dds/security.hpp"
#include "uavinspect/launcher/report.hpp"

namespace uavinspect::launcher {

namespace fs = std::filesystem;

namespace {

std::string find_in_path(const std::string& prog) {
  const char* path = std::getenv("PATH");
  const std::string p = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = p.find(':', start);
    const std::string dir =
        p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const fs::path cand = fs::path(dir.empty() ? "." : dir) / prog;
    if (access(cand.c_str(), X_OK) == 0) return cand.string();
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

double seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

std::optional<UdpDrops> read_udp_drops() {
  std::ifstream f("/proc/net/snmp");
  if (!f) return std::nullopt;
  std::ostringstream text;
  text << f.rdbuf();
  return parse_udp_snmp(text.str());
}

}  // namespace

Launch::Launch(RunOptions options)
    : o_(std::move(options)), out_(isatty(STDERR_FILENO) != 0), watch_(0) {
  // Every check before anything starts: the options, the config, the domain, the QoS file.
  check_run_options(o_);
  const ScenarioConfig cfg = runtime::load_runtime_config(o_.config, o_.agents);
  world_ = Scenario::build(cfg);
  runtime::check_runtime_limits(*world_);
  n_ = cfg.uav_count;
  o_.startup_timeout = resolve_startup_timeout(o_, n_);
  watch_ = MissionWatch(n_);
  if (o_.domain >= 0) runtime::check_domain(o_.domain);
  runtime::TransportOptions t;
  t.qos_file = o_.qos;
  t.profile = o_.profile;
  t.identity = runtime::kLauncherIdentity;
  t.secure_dir = o_.secure;
  runtime::load_qos(t);
  // --secure: every identity of the run is checked before anything starts (bad ones exit 2).
  if (!o_.secure.empty()) runtime::check_fleet(o_.secure, n_);
}

Launch::~Launch() = default;

int Launch::run() {
  sup_ = std::make_unique<Supervisor>();  // blocks the signals before any thread starts
  domain_ =
      o_.domain >= 0 ? o_.domain : runtime::pick_free_domain(static_cast<std::uint64_t>(getpid()));
  std::error_code ec;
  fs::remove(fs::path(o_.out) / "summary.json", ec);
  if (o_.view) live_ = std::make_unique<LiveView>(world_, o_);  // binds its port, or exit 2
  out_.info(world_->config.source + ": " + std::to_string(n_) + " agents, " + o_.mode +
            ", DDS domain " + std::to_string(domain_) + ", results in " + o_.out);
  if (live_) out_.info("live view: " + live_->url());
  udp_at_start_ = read_udp_drops();
  start_discovery();
  observer_ = std::make_unique<Observer>(o_, domain_, n_);
  start_children();
  const auto t0 = Clock::now();
  supervise();
  out_.clear();
  const double wall = seconds(Clock::now() - t0);
  // The reports first: they read the children's files only. Fast DDS once aborted the launcher
  // after the world's end of a loaded 50-agent run (an assertion in PDP.cpp, in one of the
  // launcher's own participants; where exactly is not known), which lost runtime.json's merge
  // of the agents' counters: their teardown no longer comes before it.
  const bool complete = report_summary(wall);
  report_runtime();
  if (live_) live_->finish(fs::path(o_.out) / "summary.json");
  observer_.reset();  // the launcher's own participant: its files are this domain's too
  discovery_.reset();
  clean_shared_memory();
  return exit_code(complete);
}

void Launch::start_discovery() {
  if (resolve_discovery(o_, n_) != "server") return;
  runtime::TransportOptions t;
  t.domain = domain_;
  t.qos_file = o_.qos;
  t.profile = o_.profile;
  discovery_ = std::make_unique<runtime::DiscoveryServer>(t, runtime::free_loopback_port());
  o_.discovery_server = discovery_->address();
  out_.info("discovery: the launcher's Discovery Server on " + o_.discovery_server);
}

void Launch::start_children() {
  sup_->start("world", world_command(o_, domain_),
              (fs::path(o_.out) / "logs" / "world.log").string(), o_.exit_reports);
  for (int i = 0; i < n_; ++i) {
    std::error_code ec;
    fs::remove(agent_stats_file(o_, i), ec);  // a stale file must not stand in for a crashed agent
    const fs::path log = fs::path(o_.out) / "logs" / ("agent-" + std::to_string(i) + ".log");
    sup_->start("agent " + std::to_string(i), agent_command(o_, domain_, i), log.string());
  }
  reported_exit_.assign(static_cast<std::size_t>(n_) + 1, false);
  restarts_ = std::make_unique<Restarts>(restart_policy(o_), n_);
  last_line_ = Clock::now();
}

void Launch::supervise() {
  const auto sink = [this](const Child& c, const std::string& line) { out_.child(c.name, line); };
  while (!sup_->all_exited()) {
    const int sig = sup_->poll(std::chrono::milliseconds(100), sink);
    if (sig != 0) on_signal(sig);
    report_exits();
    restart_when_due();
    take_observations();
    show_progress();
    stop_when_due();
  }
}

void Launch::on_signal(int sig) {
  if (stopping_) return;
  signal_received_ = sig;
  stop_all(std::string(strsignal(sig)) + ": stopping every process");
}

void Launch::stop_all(const std::string& why) {
  stopping_ = true;
  stop_since_ = Clock::now();
  out_.info(why);
  sup_->terminate_all();
}

void Launch::report_exits() {
  reported_exit_.resize(sup_->children().size(), false);  // restarted agents are new children
  std::size_t idx = 0;
  for (Child& c : sup_->children()) {
    if (c.exited && !reported_exit_[idx]) {
      reported_exit_[idx] = true;
      out_.info(c.name + " exited: " + describe_status(c.status));
      if (c.name == "world") {
        world_done_ = true;
        world_exit_at_ = Clock::now();
      } else {  // "agent I"
        const int id = std::stoi(c.name.substr(6));
        tell_world_exit(id, c.status);
        const std::string line =
            restarts_->on_exit(id, c.status, !world_done_ && !stopping_, Clock::now());
        if (!line.empty()) out_.info(line);
      }
    }
    ++idx;
  }
}

void Launch::tell_world_exit(int id, int status) {
  // While the world runs, an agent's exit is a death the world should not have to wait a
  // heartbeat timeout for: on one host the launcher sees it at once (docs/runtime.md,
  // "Detection"). The line's form: worldsim::parse_exit_report().
  if (!o_.exit_reports || world_done_ || stopping_) return;
  for (Child& w : sup_->children()) {
    if (w.name != "world") continue;
    if (!sup_->tell(w, "exited " + std::to_string(id) + " " + describe_status(status))) {
      out_.info("could not tell the world that agent " + std::to_string(id) +
                " exited; it will notice by the heartbeat");
    }
  }
}

void Launch::restart_when_due() {
  for (const int i : restarts_->due(Clock::now(), !world_done_ && !stopping_)) {
    const std::string log =
        "agent-" + std::to_string(i) + ".restart-" + std::to_string(restarts_->count(i)) + ".log";
    sup_->start("agent " + std::to_string(i), agent_command(o_, domain_, i),
                (fs::path(o_.out) / "logs" / log).string());
    out_.info("agent " + std::to_string(i) + " started again (logs/" + log + ")");
  }
}

void Launch::take_observations() {
  std::vector<runtime::StatusMsg> status;
  std::vector<runtime::TruthMsg> truth;
  observer_->take(status, truth);
  for (const runtime::StatusMsg& s : status) {
    for (const std::string& line : watch_.on_status(s)) out_.info(line);
  }
  if (live_) {
    for (const runtime::TruthMsg& m : truth) live_->on_truth(m);
  }
}

void Launch::show_progress() {
  if (!watch_.has_status()) return;
  const bool periodic = seconds(Clock::now() - last_line_) > o_.progress_interval;
  if (periodic) last_line_ = Clock::now();
  out_.progress(watch_.progress_line(), periodic);
}

void Launch::stop_when_due() {
  // After the world, the agents get a grace period to leave on their own.
  if (world_done_ && !stopping_ && seconds(Clock::now() - world_exit_at_) > o_.agent_grace) {
    stop_all("agents still running after the world ended: stopping them");
  }
  if (stopping_ && seconds(Clock::now() - stop_since_) > o_.kill_timeout) sup_->kill_all();
}

void Launch::clean_shared_memory() {
  // Stale shared-memory segments of processes that died (fastdds shm clean removes only those).
  const std::string fastdds = find_in_path("fastdds");
  if (!fastdds.empty()) {
    const fs::path log = fs::path(o_.out) / "logs" / "shm-clean.log";
    const int st = run_and_wait({fastdds, "shm", "clean"}, log.string(), std::chrono::seconds(20));
    if (st != 0) out_.warn("fastdds shm clean: " + describe_status(st));
  }
  // What it leaves of this run's domain (port files of a killed process that another process of
  // the run still had open): every process of the run has exited, so they are all stale.
  std::size_t removed = 0;
  std::error_code ec;
  for (const std::string& f : runtime::shared_memory_files(domain_)) {
    removed += fs::remove(f, ec) ? 1 : 0;
  }
  if (removed > 0) {
    out_.info("removed " + std::to_string(removed) + " stale shared-memory files of domain " +
              std::to_string(domain_));
  }
}

bool Launch::report_summary(double wall_s) {
  const fs::path file = fs::path(o_.out) / "summary.json";
  std::ifstream sf(file);
  if (!sf) {
    out_.warn("no results were written (" + file.string() + ")");
    return false;
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(sf);
    out_.info(summary_line(j, wall_s));
    return j.value("complete", false);
  } catch (const std::exception& e) {
    out_.warn(std::string("cannot read summary.json: ") + e.what());
    return false;
  }
}

void Launch::report_runtime() {
  const fs::path file = fs::path(o_.out) / "runtime.json";
  std::ifstream rf(file);
  if (!rf) return;
  try {
    nlohmann::json j = nlohmann::json::parse(rf);
    rf.close();
    for (const std::string& line : dead_agent_lines(j)) out_.info(line);
    // Every agent's end-of-run counters, and whether any message was lost (report.hpp).
    std::vector<nlohmann::json> agents;
    for (int i = 0; i < n_; ++i) {
      nlohmann::json a;  // null: no file
      std::ifstream af(agent_stats_file(o_, i));
      try {
        if (af) a = nlohmann::json::parse(af);
      } catch (const std::exception& e) {
        out_.warn(agent_stats_file(o_, i).string() + ": unreadable (" + e.what() + ")");
      }
      agents.push_back(std::move(a));
    }
    j = merge_agent_stats(std::move(j), agents);
    j["launcher_restarts"] = restarts_->total();
    j["discovery"] = {{"mode", o_.discovery_server.empty() ? "simple" : "server"},
                      {"server", o_.discovery_server}};
    j["agent_processes"] = agent_process_summary(agents);
    j["host_udp_drops"] = udp_drops_json(udp_at_start_, read_udp_drops());
    if (j["host_udp_drops"].is_object() && j["host_udp_drops"]["rcvbuf_errors"] > 0) {
      out_.warn("warning: the host dropped " +
                std::to_string(j["host_udp_drops"]["rcvbuf_errors"].get<long long>()) +
                " UDP datagrams on full receive buffers during the run (reliable topics repair "
                "them; many are a sign of overload: docs/runtime.md, \"UDP socket buffers\")");
    }
    if (!j["messages_complete"].get<bool>()) {
      out_.warn(
          std::string("warning: messages were lost") +
          (o_.mode == "lockstep" ? "; this lock-step run may differ from uavinspect sim's:" : ":"));
      for (const auto& line : j["message_problems"]) out_.warn("  " + line.get<std::string>());
    }
    if (!j["security_warnings"].empty()) {
      out_.warn("warning: samples were dropped (forged sender or implausible):");
      for (const auto& line : j["security_warnings"]) out_.warn("  " + line.get<std::string>());
    }
    std::ofstream wf(file);
    wf << j.dump(2) << "\n";
    if (!wf) out_.warn("cannot rewrite " + file.string());
  } catch (const std::exception& e) {
    out_.warn(std::string("cannot read runtime.json: ") + e.what());
  }
}

int Launch::exit_code(bool complete) const {
  if (signal_received_ != 0) return 128 + signal_received_;
  const Child* w = sup_->find("world");
  const int status = w ? w->status : -1;
  if (!WIFEXITED(status)) return 1;
  return complete && WEXITSTATUS(status) == 0 ? 0 : std::max(1, WEXITSTATUS(status));
}

}  // namespace uavinspect::launcher
