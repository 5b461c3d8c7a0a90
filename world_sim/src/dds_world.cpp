#include "dds_world.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "uavinspect/dds/security.hpp"
#include "uavinspect/process/signals.hpp"
#include "uavinspect/recorder/results.hpp"

namespace uavinspect::worldsim {

using Clock = std::chrono::steady_clock;
using runtime::Phase;

namespace {
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string ids_text(const std::vector<int>& ids) {
  std::string s;
  for (const int id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s;
}
}  // namespace

WorldApp::WorldApp(WorldAppOptions options) : opt_(std::move(options)) {
  // Every option before anything is built or started (building the scenario takes seconds).
  runtime::check_domain(opt_.transport.domain);
  check_out_dir(opt_.out_dir);
  opt_.transport.identity = runtime::kWorldIdentity;  // --secure: the world's files
  if (opt_.exit_reports) {                            // read at every pump, never waited for
    fcntl(STDIN_FILENO, F_SETFL, fcntl(STDIN_FILENO, F_GETFL) | O_NONBLOCK);
  }
  world_ = runtime::load_runtime_scenario(opt_.config_file, opt_.agents, opt_.transport);
  if (opt_.world.dynamics == Dynamics::kQuadrotor) validate(opt_.world.quadrotor, "--quadrotor");
  if (!(opt_.rate > 0)) {
    throw InputError("--rate: value '" + std::to_string(opt_.rate) + "': expected a number > 0");
  }
  if (!(opt_.heartbeat_timeout > 0)) {
    opt_.heartbeat_timeout = default_heartbeat_timeout(world_->config.uav_count);
  }
  core_ = std::make_unique<WorldCore>(world_, opt_.world);
  hold_watch_ = FleetHoldWatch(std::llround(1.0 / world_->config.dt));  // 1 s of steps
  // Test-only (docs/runtime.md): UAVINSPECT_TEST_MUTE=STEP:UAV stops sending UAV its states from
  // STEP on until it is declared dead, as a broken path from this participant to its one would.
  if (const char* v = std::getenv("UAVINSPECT_TEST_MUTE")) {
    if (std::sscanf(v, "%lld:%d", &mute_from_, &mute_uav_) != 2 || mute_from_ < 0 ||
        mute_uav_ < 0 || mute_uav_ >= world_->config.uav_count) {
      throw InputError(std::string("UAVINSPECT_TEST_MUTE: value '") + v +
                       "': expected STEP:UAV with a UAV id in [0, " +
                       std::to_string(world_->config.uav_count - 1) + "] (a test hook)");
    }
  }
}

void WorldApp::check_out_dir(const std::filesystem::path& dir) {
  // The results are written at the end: a directory that cannot take them is an error now.
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::filesystem::path probe = dir / ".uavinspect-write-test";
  std::ofstream f(probe);
  const bool ok = !ec && f.good();
  f.close();
  std::filesystem::remove(probe, ec);
  if (!ok) {
    throw InputError("--out: value '" + dir.string() + "': expected a writable directory");
  }
}

void WorldApp::declare_dead(int uav, const std::string& reason) {
  if (!core_->alive(uav)) return;
  death_wall_ns_[uav].push_back(runtime::wall_ns());
  core_->declare_dead(uav, reason);
  if (uav == mute_uav_) mute_uav_ = -1;  // the test hook's mute ends with the death
  link_->forget(uav);  // a later hello for this id may take it back (docs/runtime.md, "Rejoin")
  spdlog::warn("agent {} declared dead at step {} (t = {:.2f} s): {}", uav, core_->step(),
               core_->time(), reason);
  publish_status(Phase::kRunning, "agent " + std::to_string(uav) + " dead", true);
}

WorldApp::~WorldApp() = default;

void WorldApp::stop() {
  stop_.store(true);
  wake_.notify();
}

void WorldApp::stop(int signal) {
  signal_.store(signal);
  stop();
}

int WorldApp::run() {
  int rc = kExitInternal;
  try {
    rc = run_checked();
  } catch (...) {
    if (link_) link_->close();
    participant_.reset();
    link_.reset();
    throw;
  }
  // The link's sender thread first (it writes with the participant's writers), then the
  // participant (delete_contained_entities(), then delete_participant()), then the link: it
  // holds the listeners the readers call.
  const runtime::TeardownWatchdog watchdog(std::chrono::seconds(10), rc, "uavinspect-world");
  if (link_) link_->close();
  participant_.reset();
  link_.reset();
  return rc;
}

void WorldApp::publish_status(Phase phase, const std::string& message, bool force) {
  if (!force && seconds_since(last_status_) < opt_.status_period) return;
  last_status_ = Clock::now();
  runtime::StatusMsg s = core_->status(phase, message);
  s.wall_elapsed = started_ ? seconds_since(t0_) : 0.0;
  s.stamp_ns = runtime::wall_ns();
  link_->send(s);
  link_->send_clock(core_->step(), core_->time(), world_->config.dt, opt_.world.mode, opt_.rate,
                    s.wall_elapsed, s.stamp_ns);
  // The ground truth from the start of the clock on: while the world waits for the agents there
  // is nothing to see, and an observer is matched by then (it would miss the first samples).
  if (started_) publish_truth(s.wall_elapsed, s.stamp_ns);
}

void WorldApp::publish_truth(double wall_elapsed, std::int64_t stamp_ns) {
  runtime::TruthMsg m = core_->take_truth();
  m.wall_elapsed = wall_elapsed;
  m.stamp_ns = stamp_ns;
  link_->send_truth(m);
}

void WorldApp::read_exit_reports() {
  if (!opt_.exit_reports || !exit_input_open_) return;
  char buf[1024];
  for (;;) {
    const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
    if (n == 0) exit_input_open_ = false;  // the launcher closed it
    if (n <= 0) break;                     // EOF, EAGAIN or an error: again at the next pump
    exit_input_.append(buf, static_cast<std::size_t>(n));
  }
  std::size_t pos;
  while ((pos = exit_input_.find('\n')) != std::string::npos) {
    const std::string line = exit_input_.substr(0, pos);
    exit_input_.erase(0, pos + 1);
    std::string error;
    const std::optional<ExitReport> r = parse_exit_report(line, &error);
    if (!r) {
      spdlog::warn("stdin (--exit-reports): \"{}\": not an exit report, {}; ignored", line, error);
      continue;
    }
    declare_dead(r->uav, "its process exited (" + r->how + "), as the launcher saw");
  }
}

double WorldApp::stall_window() const {
  return std::min(worldsim::SilenceRule{}.stall_window, 0.5 * opt_.heartbeat_timeout);
}

double WorldApp::note_held_loop() {
  // This loop itself held (writing results, or the machine), or one of its writes blocked on
  // the sender thread (a stuck shared-memory port: every agent writing into it blocks too):
  // what it sees now piled up, or was held up, so it is judged as after a shared stall.
  const auto now = Clock::now();
  const double held = pumped_ ? std::chrono::duration<double>(now - last_pump_).count() : 0.0;
  const double blocked = link_->write_blocked_for();
  last_pump_ = now;
  pumped_ = true;
  if (!started_) return 0.0;
  if (held > stall_window()) {
    spdlog::warn(
        "the world's own loop was held {:.2f} s (writing results, or the machine): judged as "
        "after a shared stall",
        held);
  }
  const bool stuck = blocked > stall_window();
  if (stuck && !write_stuck_) {
    spdlog::warn(
        "a write of the world's has been blocked for {:.2f} s (a stuck shared-memory port?): "
        "judged as a shared stall until {:.1f} s after the last blocked write returns",
        blocked, opt_.heartbeat_timeout + stall_window());
  }
  if (!stuck && write_stuck_) spdlog::info("the world's writes go out again");
  write_stuck_ = stuck;
  if (stuck) write_stuck_at_ = now;
  if (held > stall_window()) {
    stall_ended_ = true;
    stall_t1_ = now;
  }
  return std::max(held, blocked);
}

double WorldApp::since_writes_stuck() const {
  // A stuck port blocks one write after another, each for Fast DDS's 1 s lock timeout, with
  // short gaps between them: its stall ends a heartbeat timeout after the last blocked write.
  if (!write_stuck_at_) return std::numeric_limits<double>::infinity();
  return seconds_since(*write_stuck_at_) - opt_.heartbeat_timeout;
}

void WorldApp::pump() {
  const double held = note_held_loop();
  read_exit_reports();
  runtime::WorldInbox in;
  link_->receive(in);
  for (const runtime::CommandMsg& c : in.commands) core_->on_command(c);
  for (const runtime::AgentLoss& loss : in.agents_lost) {
    // During a shared stall, just after this loop was held, or while its writes block, lost
    // liveliness is left to the heartbeat: it expires when nobody was heard (in the real-time
    // kill matrix, seed 5, two live agents were declared dead so). A writer that left is gone
    // even then: an agent whose loop a stuck port stopped for seconds reconnects with a new
    // participant, and the world must forget the old one before it can readmit the agent.
    const bool writes_held = since_writes_stuck() < stall_window();
    if (loss.liveliness && (stalled_ || held > stall_window() || writes_held)) {
      spdlog::info("agent {}: {} during a shared stall, left to its heartbeat", loss.id,
                   loss.reason);
      continue;
    }
    declare_dead(loss.id, loss.reason);
  }
  if (!started_) return;
  judge_silence();
  for (const runtime::AgentHello& h : in.hellos) {
    if (core_->alive(h.sender)) continue;
    core_->readmit(h.sender);  // alive again from the next step on, its UAV from the hold
    spdlog::info("agent {} (pid {} on {}) rejoins at step {}", h.sender, h.pid, h.host,
                 core_->step() + 1);
    publish_status(Phase::kRunning, "agent " + std::to_string(h.sender) + " rejoins", true);
  }
}

void WorldApp::judge_silence() {
  // Every agent silent at once is a shared stall, not every agent hanging at the same moment
  // (seen for about 1 s: Fast DDS's receive thread waiting for the discovery mutex while a new
  // participant was discovered; a port mutex held by an agent killed inside it). The rule and
  // its reasons: worldsim::silent_agents().
  worldsim::SilenceRule rule;
  rule.timeout = opt_.heartbeat_timeout;
  rule.stall_window = stall_window();
  // Longer than a dead participant's 3 s lease, which is how long a port it left locked stays
  // stuck (docs/reliability.md, "Killed holding a shared-memory lock").
  rule.stalled_timeout = 5.0 * opt_.heartbeat_timeout;
  const std::map<int, double> ages = link_->heartbeat_ages();
  for (const auto& [uav, age] : ages) {
    if (core_->alive(uav)) longest_silence_[uav] = std::max(longest_silence_[uav], age);
  }
  double since_stall =
      stall_ended_ ? seconds_since(stall_t1_) : std::numeric_limits<double>::infinity();
  since_stall = std::min(since_stall, since_writes_stuck());
  std::map<int, double> since_together;
  for (const auto& [uav, at] : together_at_) since_together[uav] = seconds_since(at);
  worldsim::SilenceVerdict v = worldsim::silent_agents(ages, rule, since_stall, since_together);
  if (stalled_ && !v.stalled) {
    v = worldsim::silent_agents(ages, rule, 0.0, since_together);  // it ends now
  }
  for (const int uav : v.together) together_at_[uav] = Clock::now();
  if (v.together != together_) {
    together_ = v.together;
    if (!together_.empty()) {
      spdlog::warn(
          "agents {} fell silent within {:.2f} s of each other at step {}: a shared cause; {:.0f} "
          "s of silence counts for them",
          ids_text(together_), rule.together, core_->step(), rule.stalled_timeout);
    }
  }
  if (v.stalled != stalled_) {  // said once each way, so a run's log shows every shared stall
    stalled_ = v.stalled;
    if (stalled_) {
      stall_t0_ = Clock::now();
      spdlog::warn(
          "every agent silent for {:.1f} s at step {}: a shared stall; {:.0f} s of silence "
          "counts until one is heard again",
          rule.stall_window, core_->step(), rule.stalled_timeout);
    } else {
      stall_t1_ = Clock::now();
      stall_ended_ = true;
      spdlog::warn("the shared stall ended after {:.2f} s", seconds_since(stall_t0_));
    }
  }
  for (std::size_t k = 0; k < v.dead.size(); ++k) {
    declare_dead(v.dead[k],
                 fmt::format("no heartbeat for {:.1f} s (its control loop is not running)",
                             v.dead_limit[k]));
  }
}

void WorldApp::publish_states() {
  const std::int64_t stamp = runtime::wall_ns();
  for (runtime::StateMsg& s : core_->states()) {
    if (s.uav == mute_uav_ && s.step >= mute_from_) continue;  // UAVINSPECT_TEST_MUTE
    s.stamp_ns = stamp;
    link_->send(s);
  }
}

int WorldApp::excuse_absent_agents() {
  int excused = 0;
  for (int i = 0; i < world_->config.uav_count; ++i) {
    if (link_->ready(i) || link_->present(i) || !core_->alive(i)) continue;
    death_wall_ns_[i].push_back(runtime::wall_ns());
    core_->declare_dead(i, "never started, or left before the start");
    link_->forget(i);
    spdlog::warn("agent {}: no hello after {:.0f} s (never started, or left); starting without it",
                 i, opt_.startup_timeout);
    ++excused;
  }
  // Still waiting: the agents that wait for an excused peer's announcement read it here.
  if (excused > 0) publish_status(Phase::kWaiting, "starting without absent agents", true);
  return excused;
}

bool WorldApp::wait_for_agents() {
  const int n = world_->config.uav_count;
  std::uint64_t seen = 0;
  const auto wait0 = Clock::now();
  bool excused = false;
  while (!stop_.load()) {
    pump();
    publish_status(Phase::kWaiting, "", false);
    int alive = 0, ready = 0;
    for (int i = 0; i < n; ++i) {
      alive += core_->alive(i) ? 1 : 0;
      ready += core_->alive(i) && link_->ready(i) ? 1 : 0;
    }
    if (ready == alive && link_->all_matched(static_cast<std::size_t>(alive))) break;
    const double waited = seconds_since(wait0);
    // At the start-up timeout, agents that never said hello (or left) are given up on, and the
    // others, which wait for every peer's announcement, are told; those still starting get the
    // grace (docs/runtime.md, "Start-up with a missing agent").
    if (!excused && waited > opt_.startup_timeout) {
      excused = true;
      if (excuse_absent_agents() > 0) continue;
    }
    if (waited > opt_.startup_timeout + opt_.startup_grace) {
      spdlog::warn("start-up timeout: {} of {} agents ready; {}", ready, alive,
                   link_->matched_summary());
      break;
    }
    wake_.wait(seen, std::chrono::milliseconds(20));
  }
  for (int i = 0; i < n; ++i) {
    if (core_->alive(i) && !link_->ready(i)) {
      death_wall_ns_[i].push_back(runtime::wall_ns());
      core_->declare_dead(i, "not ready within the start-up timeout");
      link_->forget(i);
      spdlog::warn("agent {} not ready after {:.0f} s; starting without it", i,
                   opt_.startup_timeout);
    }
  }
  return !stop_.load();
}

void WorldApp::await_commands() {
  std::uint64_t seen = 0;
  const auto step0 = Clock::now();
  while (!stop_.load()) {
    pump();
    if (core_->all_answered()) return;
    if (seconds_since(step0) > opt_.step_timeout) {
      for (int uav : core_->unanswered()) {
        declare_dead(uav, "no command within the lock-step timeout of " +
                              std::to_string(opt_.step_timeout) + " s");
      }
      return;
    }
    wake_.wait(seen, std::chrono::milliseconds(5));
  }
}

void WorldApp::await_tick(std::int64_t& overruns) {
  std::uint64_t seen = 0;
  const auto deadline =
      t0_ + paused_ +
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
          static_cast<double>(core_->step() + 1) * world_->config.dt / opt_.rate));
  if (Clock::now() > deadline) ++overruns;
  while (!stop_.load() && Clock::now() < deadline) {
    pump();
    const auto left =
        std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
    if (left.count() > 0) wake_.wait(seen, std::min(left, std::chrono::microseconds(5000)));
  }
  pump();
}

void WorldApp::await_rejoin() {
  if (core_->alive_count() > 0 || core_->readmit_pending() || opt_.rejoin_grace <= 0.0) return;
  const auto w0 = Clock::now();
  std::uint64_t seen = 0;
  spdlog::warn("every agent is dead at step {}: waiting {:.1f} s for one to rejoin", core_->step(),
               opt_.rejoin_grace);
  while (!stop_.load() && !core_->readmit_pending() && seconds_since(w0) < opt_.rejoin_grace) {
    pump();
    publish_status(Phase::kRunning, "", false);
    wake_.wait(seen, std::chrono::milliseconds(20));
  }
  paused_ += Clock::now() - w0;
}

void WorldApp::watch_failsafe() {
  // Said once per streak, a simulated second into it: the mission then stands still while the
  // run goes on (measured: ten agents at rate 1 on two cores ended at 0 %, "stalled").
  if (hold_watch_.after_step(core_->alive_mask(), core_->autopilot())) {
    spdlog::warn(
        "every live UAV has been held by the failsafe for 1 s at step {}: their commands come "
        "more than {} steps late (the agents cannot keep up with --rate {} here; a lower --rate "
        "or --mode lockstep)",
        core_->step(), opt_.world.autopilot.command_validity_steps, opt_.rate);
  }
}

std::string WorldApp::run_clock(std::int64_t& overruns) {
  const bool lockstep = opt_.world.mode == runtime::ClockMode::kLockstep;
  const auto stopped = [this] {
    return "stopped by a signal at step " + std::to_string(core_->step());
  };
  for (;;) {
    await_rejoin();
    if (core_->begin_step()) return "";
    // Step k ends the run as the time limit would (ground truth up to k), then the results.
    if (stop_.load()) return stopped();
    publish_states();
    publish_status(Phase::kRunning, "", false);
    if (lockstep) {
      await_commands();
      if (stop_.load()) return stopped();
    } else {
      await_tick(overruns);
    }
    if (core_->end_step()) return "";
    if (!lockstep) watch_failsafe();
    RunInfo info;
    info.runner = lockstep ? "distributed-lockstep" : "distributed-realtime";
    info.wall_seconds = seconds_since(t0_);
    partial_->maybe_write(
        *world_, [this] { return core_->snapshot(); }, info);
  }
}

void WorldApp::write_runtime_json(const MissionResult& r, double wall,
                                  std::int64_t overruns) const {
  const bool lockstep = opt_.world.mode == runtime::ClockMode::kLockstep;
  nlohmann::json j;
  j["mode"] = lockstep ? "lockstep" : "realtime";
  j["dynamics"] = opt_.world.dynamics == Dynamics::kQuadrotor ? "quadrotor" : "double-integrator";
  j["domain"] = opt_.transport.domain;
  j["rate"] = opt_.rate;
  j["wall_seconds"] = wall;
  j["simulated_seconds"] = r.end_time;
  j["wall_per_simulated_second"] = r.end_time > 0 ? wall / r.end_time : 0.0;
  j["realtime_overruns"] = overruns;
  // Real time: steps with every live UAV in the failsafe hold, and such streaks of 1 s or more.
  j["all_held_steps"] = hold_watch_.held_steps();
  j["all_held_streaks"] = hold_watch_.long_streaks();
  j["peak_tilt_rad"] = core_->peak_tilt();
  nlohmann::json deaths = nlohmann::json::array();
  std::map<int, std::size_t> nth;  // the how-many-th death of each UAV
  for (const Death& x : core_->deaths()) {
    deaths.push_back({{"uav", x.uav}, {"step", x.step}, {"t_s", x.t}, {"reason", x.reason}});
    const auto it = death_wall_ns_.find(x.uav);
    const std::size_t k = nth[x.uav]++;
    if (it != death_wall_ns_.end() && k < it->second.size()) {
      deaths.back()["wall_ns"] = it->second[k];
    }
  }
  j["dead_agents"] = deaths;
  nlohmann::json rejoins = nlohmann::json::array();
  for (const Rejoin& x : core_->rejoins()) {
    rejoins.push_back({{"uav", x.uav}, {"step", x.step}, {"t_s", x.t}});
  }
  j["rejoined_agents"] = rejoins;
  j["alive_at_end"] = core_->alive_count();
  j["autopilot"] = autopilot_json(*core_, opt_.world);
  j["command_links"] = command_links_json(core_->command_links());
  j["heartbeat_links"] = heartbeat_links_json(link_->heartbeat_links(), longest_silence_);
  j["injected_loss"] = {{"datagrams", runtime::injected_loss().datagrams},
                        {"dropped", runtime::injected_loss().dropped}};
  j["world_write_refusals"] = link_->write_refusals();
  j["world_lost_writes"] = link_->lost_writes();
  j["world_truth_refusals"] = link_->truth_refusals();
  j["sender_mismatches"] = participant_->senders().total();
  j["sender_mismatch_detail"] = participant_->senders().to_json();
  std::ofstream f(opt_.out_dir / "runtime.json");
  f << j.dump(2) << "\n";
}

nlohmann::json heartbeat_links_json(
    const std::map<int, runtime::DdsWorldLink::HeartbeatLink>& links,
    const std::map<int, double>& longest_silence) {
  nlohmann::json per = nlohmann::json::object();
  std::int64_t received = 0, expected = 0;
  double longest = 0.0;
  for (const auto& [id, l] : links) {
    per[std::to_string(id)] = {{"received", l.received()}, {"expected", l.expected()}};
    const auto it = longest_silence.find(id);
    if (it != longest_silence.end()) {
      per[std::to_string(id)]["longest_silence_s"] = it->second;
      longest = std::max(longest, it->second);
    }
    received += l.received();
    expected += l.expected();
  }
  // The measured datagram loss from the agents to the world (docs/reliability.md), and how close
  // the slowest control loop came to the heartbeat rule's timeout.
  return {{"agents", per},
          {"received", received},
          {"expected", expected},
          {"longest_silence_s", longest},
          {"loss_percent", expected > 0 ? 100.0 * static_cast<double>(expected - received) /
                                              static_cast<double>(expected)
                                        : 0.0}};
}

nlohmann::json autopilot_json(const WorldCore& core, const WorldOptions& options) {
  nlohmann::json per = nlohmann::json::array();
  AutopilotCounters sum;
  for (std::size_t i = 0; i < core.autopilot().size(); ++i) {
    const AutopilotCounters& a = core.autopilot()[i];
    per.push_back({{"uav", i},
                   {"clamped", a.clamped},
                   {"rejected", a.rejected},
                   {"held_steps", a.held_steps},
                   {"stale_steps", a.stale_steps},
                   {"failsafe_steps", a.failsafe_steps}});
    sum.clamped += a.clamped;
    sum.rejected += a.rejected;
    sum.held_steps += a.held_steps;
    sum.stale_steps += a.stale_steps;
    sum.failsafe_steps += a.failsafe_steps;
  }
  return {{"clamp", core.clamps()},
          {"command_validity_steps", options.autopilot.command_validity_steps},
          {"sensing_radius_m", options.sensing_radius},
          {"clamped", sum.clamped},
          {"rejected", sum.rejected},
          {"held_steps", sum.held_steps},
          {"stale_steps", sum.stale_steps},
          {"failsafe_steps", sum.failsafe_steps},
          {"uavs", per}};
}

nlohmann::json command_links_json(const runtime::LinkTable& links) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [uav, c] : links) {
    j[std::to_string(uav)] = {
        {"received", c.received}, {"gaps", c.gaps}, {"late", c.late}, {"duplicates", c.duplicates}};
  }
  return j;
}

int WorldApp::run_checked() {
  const int n = world_->config.uav_count;
  const bool lockstep = opt_.world.mode == runtime::ClockMode::kLockstep;
  participant_ = std::make_unique<runtime::Participant>(opt_.transport, "uavinspect-world");
  link_ = std::make_unique<runtime::DdsWorldLink>(
      *participant_, n, wake_, std::chrono::duration<double>(0.5 * opt_.step_timeout));
  spdlog::info(
      "{}, {} UAVs, {} targets, law {}, {}, {} dynamics, domain {}; waiting for the agents",
      world_->config.source, n, world_->targets.size(), to_string(world_->config.law),
      lockstep ? "lock-step" : "real time",
      opt_.world.dynamics == Dynamics::kQuadrotor ? "quadrotor" : "double-integrator",
      opt_.transport.domain);

  // 1. Wait until every agent is ready (or the start-up timeout passes); 2. the clock.
  std::string error;
  const bool ready = wait_for_agents();
  if (!ready) error = "stopped by a signal before the start";
  started_ = true;
  link_->start();
  runtime::arm_injected_loss();
  t0_ = Clock::now();
  partial_ = std::make_unique<PartialResults>(opt_.out_dir, opt_.flush_period,
                                              [this] { return seconds_since(t0_); });
  std::int64_t overruns = 0;
  if (error.empty()) error = run_clock(overruns);
  const double wall = seconds_since(t0_);
  const MissionResult r = core_->finish();

  // 3. Results: the same directory as the in-process runner, plus runtime.json.
  RunInfo info;
  info.runner = lockstep ? "distributed-lockstep" : "distributed-realtime";
  info.wall_seconds = wall;
  info.error = error.empty() ? core_->alive_count() == 0 ? "every agent died" : "" : error;
  if (signal_.load() != 0) info.ended = runtime::ended_by_signal(signal_.load());
  write_results(opt_.out_dir, *world_, r, info);
  write_runtime_json(r, wall, overruns);
  const Phase phase = !error.empty()              ? Phase::kAborted
                      : r.complete                ? Phase::kComplete
                      : core_->alive_count() == 0 ? Phase::kAborted
                                                  : Phase::kEnded;
  std::string message = r.complete   ? "complete"
                        : r.stalled  ? "stalled"
                        : r.diverged ? "diverged"
                                     : "time limit";
  if (!info.error.empty()) message = info.error;
  publish_status(phase, message, true);
  while (core_->truth_pending()) publish_truth(seconds_since(t0_), runtime::wall_ns());
  link_->flush_status(std::chrono::seconds(5));
  spdlog::info(
      "{}: {:.1f} % inspected, mission time {:.2f} s, end {:.2f} s, {} steps, wall {:.2f} s "
      "({:.3f} wall s per simulated s), {} of {} agents alive, write refusals {}, lost writes {} "
      "-> {}",
      message, 100.0 * r.completeness, r.mission_time, r.end_time, r.steps, wall,
      r.end_time > 0 ? wall / r.end_time : 0.0, core_->alive_count(), n, link_->write_refusals(),
      link_->lost_writes(), opt_.out_dir.string());
  if (!error.empty()) return kExitInternal;
  if (core_->alive_count() == 0) return kExitNoAgents;
  return r.complete ? kExitComplete : kExitIncomplete;
}

}  // namespace uavinspect::worldsim
