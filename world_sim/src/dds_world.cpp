#include "dds_world.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "uavinspect/mission/results.hpp"
#include "uavinspect/dds/convert.hpp"
#include "uavinspect/dds/process.hpp"

namespace uavinspect::worldsim {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;
using runtime::Phase;

namespace {
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

struct WorldApp::Dds {
  explicit Dds(runtime::Wakeup& w) : wake(w) {}
  runtime::Wakeup& wake;  ///< owned by the app: stop() may notify it from the signal thread
  runtime::ReaderEvents cmd_ev{wake}, hello_ev{wake};
  runtime::WriterEvents writer_ev{wake};
  std::unique_ptr<runtime::Participant> p;
  dds::DataWriter* state_w = nullptr;
  dds::DataWriter* status_w = nullptr;
  dds::DataWriter* clock_w = nullptr;
  dds::DataReader* cmd_r = nullptr;
  dds::DataReader* hello_r = nullptr;
  std::map<dds::InstanceHandle_t, int> writer_uav;   ///< accepted agents' writers -> UAV id
  std::map<int, runtime::AgentHello> hello;          ///< accepted agent per id
  std::map<int, dds::InstanceHandle_t> hello_writer;
  Clock::time_point t0 = Clock::now();
  Clock::time_point last_status = Clock::now() - std::chrono::hours(1);
  bool started = false;
};

WorldApp::WorldApp(WorldAppOptions options) : opt_(std::move(options)) {
  const ScenarioConfig cfg = runtime::load_runtime_config(opt_.config_file, opt_.agents);
  world_ = Scenario::build(cfg);
  runtime::check_runtime_limits(*world_);
  if (opt_.world.dynamics == Dynamics::kQuadrotor) validate(opt_.world.quadrotor, "--quadrotor");
  if (!(opt_.rate > 0)) {
    throw InputError("--rate: value '" + std::to_string(opt_.rate) + "': expected a number > 0");
  }
  core_ = std::make_unique<WorldCore>(world_, opt_.world);
  opt_.transport.expected_participants = cfg.uav_count + 2;
  runtime::load_qos(opt_.transport);
}

WorldApp::~WorldApp() = default;

void WorldApp::stop() {
  stop_.store(true);
  wake_.notify();
}

int WorldApp::run() {
  dds_ = std::make_unique<Dds>(wake_);
  int rc = kExitInternal;
  try {
    rc = run_checked();
  } catch (...) {
    dds_.reset();
    throw;
  }
  dds_.reset();
  return rc;
}

void WorldApp::publish_status(Phase phase, const std::string& message, bool force) {
  Dds& d = *dds_;
  if (!force && seconds_since(d.last_status) < opt_.status_period) return;
  d.last_status = Clock::now();
  runtime::StatusMsg s = core_->status(phase, message);
  s.wall_elapsed = d.started ? seconds_since(d.t0) : 0.0;
  s.stamp_ns = runtime::wall_ns();
  msgs::MissionStatus w = runtime::to_wire(s);
  put(d.status_w, &w, "mission status");
  msgs::Clock c;
  c.sender(runtime::kWorldSender);
  c.step(core_->step());
  c.t(core_->time());
  c.dt(world_->config.dt);
  c.mode(static_cast<std::uint8_t>(opt_.world.mode));
  c.rate(opt_.rate);
  c.wall_elapsed(s.wall_elapsed);
  c.stamp_ns(s.stamp_ns);
  put(d.clock_w, &c, "clock");
}

void WorldApp::put(dds::DataWriter* w, void* sample, const char* what) {
  if (!runtime::write_sample(w, sample, "uavinspect-world", what,
                             std::chrono::duration<double>(0.5 * opt_.step_timeout), write_refusals_)) {
    ++lost_writes_;
  }
}

void WorldApp::pump() {
  Dds& d = *dds_;
  {
    msgs::AgentStatus s;
    dds::SampleInfo info;
    while (d.hello_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const runtime::AgentHello h = runtime::from_wire(s);
      if (h.sender < 0 || h.sender >= world_->config.uav_count) continue;
      if (h.phase != runtime::AgentPhase::kReady && h.phase != runtime::AgentPhase::kRunning) continue;
      // The first writer that became ready for an id is the agent; a refused duplicate never
      // gets here (it exits before it says ready).
      auto it = d.hello_writer.find(h.sender);
      if (it != d.hello_writer.end() && it->second != info.publication_handle) continue;
      d.hello_writer[h.sender] = info.publication_handle;
      d.hello[h.sender] = h;
      d.writer_uav[info.publication_handle] = h.sender;
    }
  }
  {
    msgs::Command s;
    dds::SampleInfo info;
    while (d.cmd_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const runtime::CommandMsg c = runtime::from_wire(s);
      auto it = d.hello.find(c.sender);
      if (it == d.hello.end()) continue;  // not an accepted agent
      d.writer_uav.emplace(info.publication_handle, c.sender);
      core_->on_command(c);
    }
  }
  process_losses();
}

void WorldApp::process_losses() {
  Dds& d = *dds_;
  std::vector<runtime::ReaderEvents::Loss> lost = d.cmd_ev.take_lost();
  for (const auto& h : d.hello_ev.take_lost()) lost.push_back(h);
  for (const auto& loss : lost) {
    auto it = d.writer_uav.find(loss.writer);
    if (it == d.writer_uav.end()) continue;
    const int uav = it->second;
    if (!d.started) {
      d.hello.erase(uav);
      d.hello_writer.erase(uav);
      continue;
    }
    if (core_->alive(uav)) {
      const char* why = loss.unmatched ? "its writer left (process ended or participant lease expired)"
                                       : "liveliness lost";
      core_->declare_dead(uav, why);
      std::fprintf(stderr, "uavinspect-world: agent %d declared dead at step %lld (t = %.2f s): %s\n",
                   uav, static_cast<long long>(core_->step()), core_->time(), why);
      publish_status(Phase::kRunning, "agent " + std::to_string(uav) + " dead", true);
    }
  }
}

void WorldApp::publish_states() {
  Dds& d = *dds_;
  const std::int64_t stamp = runtime::wall_ns();
  for (runtime::StateMsg& s : core_->states()) {
    s.stamp_ns = stamp;
    msgs::MeasuredState w = runtime::to_wire(s);
    put(d.state_w, &w, "measured state");
  }
}

int WorldApp::run_checked() {
  Dds& d = *dds_;
  const int n = world_->config.uav_count;
  const bool lockstep = opt_.world.mode == runtime::ClockMode::kLockstep;
  d.p = std::make_unique<runtime::Participant>(opt_.transport, "uavinspect-world");
  d.status_w = d.p->writer(d.p->topic(runtime::topic::kStatus), "uavinspect_mission_status_writer");
  d.clock_w = d.p->writer(d.p->topic(runtime::topic::kClock), "uavinspect_clock_writer");
  d.hello_r = d.p->reader(d.p->topic(runtime::topic::kAgent), "uavinspect_agent_status_reader",
                          &d.hello_ev);
  d.cmd_r = d.p->reader(d.p->topic(runtime::topic::kCommand), "uavinspect_command_reader",
                        &d.cmd_ev);
  d.state_w = d.p->writer(d.p->topic(runtime::topic::kState), "uavinspect_state_writer",
                          &d.writer_ev, static_cast<std::size_t>(n));
  std::fprintf(stderr,
               "uavinspect-world: %s, %d UAVs, %zu targets, law %s, %s, %s dynamics, domain %d; "
               "waiting for the agents\n",
               world_->config.source.c_str(), n, world_->targets.size(),
               to_string(world_->config.law), lockstep ? "lock-step" : "real time",
               opt_.world.dynamics == Dynamics::kQuadrotor ? "quadrotor" : "double-integrator",
               opt_.transport.domain);

  // 1. Wait until every agent is ready (or the start-up timeout passes).
  std::uint64_t seen = 0;
  const auto wait0 = Clock::now();
  while (!stop_.load()) {
    pump();
    publish_status(Phase::kWaiting, "", false);
    const bool matched = runtime::matched_count(d.state_w) >= static_cast<std::size_t>(n) &&
                         runtime::matched_count(d.cmd_r) >= static_cast<std::size_t>(n);
    if (static_cast<int>(d.hello.size()) == n && matched) break;
    if (seconds_since(wait0) > opt_.startup_timeout) {
      std::fprintf(stderr,
                   "uavinspect-world: start-up timeout: %zu of %d agents ready; matched %zu state "
                   "readers and %zu command writers\n",
                   d.hello.size(), n, runtime::matched_count(d.state_w),
                   runtime::matched_count(d.cmd_r));
      break;
    }
    d.wake.wait(seen, std::chrono::milliseconds(20));
  }
  std::string error;
  if (stop_.load()) error = "stopped by a signal before the start";
  for (int i = 0; i < n; ++i) {
    if (!d.hello.count(i)) {
      core_->declare_dead(i, "not ready within the start-up timeout");
      std::fprintf(stderr, "uavinspect-world: agent %d not ready after %.0f s; starting without it\n",
                   i, opt_.startup_timeout);
    }
  }
  d.started = true;
  d.t0 = Clock::now();

  // 2. The clock.
  std::int64_t overruns = 0;
  if (error.empty()) {
    for (;;) {
      if (stop_.load()) {
        error = "stopped by a signal at step " + std::to_string(core_->step());
        break;
      }
      if (core_->begin_step()) break;
      publish_states();
      publish_status(Phase::kRunning, "", false);
      const auto step0 = Clock::now();
      if (lockstep) {
        while (!stop_.load()) {
          pump();
          if (core_->all_answered()) break;
          if (seconds_since(step0) > opt_.step_timeout) {
            for (int uav : core_->unanswered()) {
              core_->declare_dead(uav, "no command within the lock-step timeout");
              std::fprintf(stderr,
                           "uavinspect-world: agent %d declared dead at step %lld (t = %.2f s): "
                           "no command within %.1f s\n",
                           uav, static_cast<long long>(core_->step()), core_->time(),
                           opt_.step_timeout);
            }
            publish_status(Phase::kRunning, "agent dead", true);
            break;
          }
          d.wake.wait(seen, std::chrono::milliseconds(5));
        }
        if (stop_.load()) continue;
      } else {
        const auto deadline =
            d.t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                       static_cast<double>(core_->step() + 1) * world_->config.dt / opt_.rate));
        if (Clock::now() > deadline) ++overruns;
        while (!stop_.load() && Clock::now() < deadline) {
          pump();
          const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
          if (left.count() > 0) d.wake.wait(seen, std::min(left, std::chrono::microseconds(5000)));
        }
        pump();
      }
      if (core_->end_step()) break;
    }
  }
  const double wall = seconds_since(d.t0);
  const MissionResult r = core_->finish();

  // 3. Results: the same directory as the in-process runner, plus runtime.json.
  RunInfo info;
  info.runner = lockstep ? "distributed-lockstep" : "distributed-realtime";
  info.wall_seconds = wall;
  info.error = error.empty() ? core_->alive_count() == 0 ? "every agent died" : "" : error;
  write_results(opt_.out_dir, *world_, r, info);
  {
    nlohmann::json j;
    j["mode"] = lockstep ? "lockstep" : "realtime";
    j["dynamics"] = opt_.world.dynamics == Dynamics::kQuadrotor ? "quadrotor" : "double-integrator";
    j["domain"] = opt_.transport.domain;
    j["rate"] = opt_.rate;
    j["wall_seconds"] = wall;
    j["simulated_seconds"] = r.end_time;
    j["wall_per_simulated_second"] = r.end_time > 0 ? wall / r.end_time : 0.0;
    j["realtime_overruns"] = overruns;
    j["peak_tilt_rad"] = core_->peak_tilt();
    nlohmann::json deaths = nlohmann::json::array();
    for (const Death& x : core_->deaths()) {
      deaths.push_back({{"uav", x.uav}, {"step", x.step}, {"t_s", x.t}, {"reason", x.reason}});
    }
    j["dead_agents"] = deaths;
    j["alive_at_end"] = core_->alive_count();
    j["world_write_refusals"] = write_refusals_;
    j["world_lost_writes"] = lost_writes_;
    std::ofstream f(opt_.out_dir / "runtime.json");
    f << j.dump(2) << "\n";
  }
  const Phase phase = !error.empty() ? Phase::kAborted
                      : r.complete   ? Phase::kComplete
                      : core_->alive_count() == 0 ? Phase::kAborted
                                                  : Phase::kEnded;
  std::string message = r.complete ? "complete" : r.stalled ? "stalled" : r.diverged ? "diverged"
                                                                          : "time limit";
  if (!info.error.empty()) message = info.error;
  publish_status(phase, message, true);
  d.status_w->wait_for_acknowledgments({1, 0});
  std::fprintf(stderr,
               "uavinspect-world: %s: %.1f %% inspected, mission time %.2f s, end %.2f s, %lld "
               "steps, wall %.2f s (%.3f wall s per simulated s), %d of %d agents alive, write "
               "refusals %lld, lost writes %lld -> %s\n",
               message.c_str(), 100.0 * r.completeness, r.mission_time, r.end_time,
               static_cast<long long>(r.steps), wall, r.end_time > 0 ? wall / r.end_time : 0.0,
               core_->alive_count(), n, static_cast<long long>(write_refusals_),
               static_cast<long long>(lost_writes_), opt_.out_dir.c_str());
  if (!error.empty()) return kExitInternal;
  if (core_->alive_count() == 0) return kExitNoAgents;
  return r.complete ? kExitComplete : kExitIncomplete;
}

}  // namespace uavinspect::worldsim
