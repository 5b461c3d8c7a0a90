#include "dds_agent.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "uavinspect/dds/convert.hpp"
#include "uavinspect/dds/security.hpp"
#include "uavinspect/process/app.hpp"
#include "uavinspect_msgsPubSubTypes.h"

namespace uavinspect::agent {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

namespace {
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
double wall_seconds() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}
// A file that can be written later, without creating it now (the launcher reads a missing
// --stats file as "this agent wrote no counters").
bool writable_file(const std::string& file) {
  const std::filesystem::path p(file);
  if (std::filesystem::exists(p)) return ::access(p.c_str(), W_OK) == 0;
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : ".";
  return ::access(dir.c_str(), W_OK | X_OK) == 0;
}

// Per sender: {sender, positions_invalid, positions_jump, bitsets_malformed, ...}.
nlohmann::json plausibility_json(const Plausibility& p) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [sender, r] : p.rejections()) {
    out.push_back({{"sender", sender},
                   {"positions_invalid", r.positions_invalid},
                   {"positions_jump", r.positions_jump},
                   {"bitsets_malformed", r.bitsets_malformed},
                   {"bitsets_unexplained", r.bitsets_unexplained},
                   {"states_invalid", r.states_invalid}});
  }
  return out;
}
void sleep_for(double s, const std::atomic<bool>& stop) {
  const auto t0 = Clock::now();
  while (!stop.load() && seconds_since(t0) < s) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// A test hook's value STEP:X[:ID] from the environment (docs/runtime.md): false when it is unset
// or names another agent's id; InputError when it is not of that form.
bool test_hook(const char* name, int id, long long& step, double& x, const char* form) {
  const char* v = std::getenv(name);
  if (v == nullptr) return false;
  int only = -1;
  const int fields = std::sscanf(v, "%lld:%lf:%d", &step, &x, &only);
  if (fields < 2 || step < 0 || !std::isfinite(x)) {
    throw InputError(std::string(name) + ": value '" + v + "': expected " + form +
                     " (a test hook)");
  }
  return only < 0 || only == id;
}

}  // namespace

/// The participant and the agent-status topic (the id check and the ready handshake); the data
/// path is the DdsAgentLink.
struct AgentApp::Dds {
  explicit Dds(runtime::Wakeup& w) : hello_ev(w) {}
  runtime::ReaderEvents hello_ev;
  std::unique_ptr<runtime::Participant> p;  // after the listeners: destroyed before them
  dds::DataWriter* hello_w = nullptr;
  dds::DataReader* hello_r = nullptr;
  struct Hello {
    runtime::AgentHello h;
    dds::InstanceHandle_t writer;
    bool alive = true;
  };
  std::vector<Hello> hellos;
};

AgentApp::AgentApp(AgentOptions options) : opt_(std::move(options)) {
  start_ns_ = runtime::wall_ns();
  if (!test_hook("UAVINSPECT_TEST_HANG", opt_.id, hang_at_, hang_s_, "STEP:SECONDS[:ID]")) {
    hang_at_ = -1;
  } else if (hang_s_ < 0) {
    throw InputError("UAVINSPECT_TEST_HANG: value '" + std::to_string(hang_s_) +
                     "': expected SECONDS >= 0 (a test hook)");
  }
  if (!test_hook("UAVINSPECT_TEST_FORGE", opt_.id, forge_at_, forge_accel_,
                 "STEP:ACCELERATION[:ID]")) {
    forge_at_ = -1;
  }
  who_ = "uavinspect-agent " + std::to_string(opt_.id);
  // Every option before anything is built or started (building the scenario takes seconds).
  runtime::check_domain(opt_.transport.domain);
  if (!opt_.stats_file.empty() && !writable_file(opt_.stats_file)) {
    throw InputError("--stats: value '" + opt_.stats_file + "': expected a writable file");
  }
  opt_.transport.identity = runtime::uav_identity(opt_.id);  // --secure: uav-<id>'s files
  world_ = runtime::load_runtime_scenario(
      opt_.config_file, opt_.agents, opt_.transport, [this](const ScenarioConfig& cfg) {
        if (opt_.id < 0 || opt_.id >= cfg.uav_count) {
          throw InputError("--id: value '" + std::to_string(opt_.id) +
                           "': expected an integer in [0, " + std::to_string(cfg.uav_count - 1) +
                           "] (uavs.count is " + std::to_string(cfg.uav_count) + " in " +
                           opt_.config_file + ")");
        }
      });
  if (!opt_.debug_log.empty()) {
    debug_.open(opt_.debug_log);
    if (!debug_) {
      throw InputError("--debug-log: value '" + opt_.debug_log + "': expected a writable file");
    }
  }
}

AgentApp::~AgentApp() = default;

void AgentApp::stop() {
  stop_.store(true);
  wake_.notify();
}

int AgentApp::run() {
  dds_ = std::make_unique<Dds>(wake_);
  const int rc = run_checked();
  if (dds_->hello_w != nullptr) publish_hello(runtime::AgentPhase::kStopping, 0);
  // The participant first (delete_contained_entities(), then delete_participant()): the link
  // and dds_ hold the listeners its readers call.
  const runtime::TeardownWatchdog watchdog(std::chrono::seconds(10), rc, who_);
  dds_->p.reset();
  driver_.reset();
  link_.reset();
  dds_.reset();
  return rc;
}

void AgentApp::publish_hello(runtime::AgentPhase phase, std::uint32_t peers) {
  runtime::AgentHello h;
  h.sender = opt_.id;
  h.phase = phase;
  h.pid = static_cast<int>(::getpid());
  h.host = runtime::host_name();
  h.start_ns = start_ns_;
  h.peers_matched = peers;
  h.stamp_ns = runtime::wall_ns();
  msgs::AgentStatus s = runtime::to_wire(h);
  if (!runtime::write_sample(dds_->hello_w, &s, "agent status",
                             std::chrono::duration<double>(opt_.ack_timeout), hello_refusals_)) {
    ++hello_lost_;
  }
}

bool AgentApp::id_is_free(std::string& who) {
  Dds& d = *dds_;
  msgs::AgentStatus s;
  dds::SampleInfo info;
  while (d.hello_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    // Samples come only from writers that are matched; the instance is ALIVE while one of them
    // still asserts liveliness (this agent has not written its own hello yet at the first check).
    if (info.valid_data && d.p->senders().accept("agent", s.sender(), info.publication_handle)) {
      d.hellos.push_back({runtime::from_wire(s), info.publication_handle,
                          info.instance_state == dds::ALIVE_INSTANCE_STATE});
    }
  }
  const dds::InstanceHandle_t own = d.hello_w->get_instance_handle();
  for (const auto& [h, writer, alive] : d.hellos) {
    if (h.sender != opt_.id || writer == own) continue;
    if (!alive || h.phase == runtime::AgentPhase::kStopping) continue;
    // Two starting at once: the earlier start (then the lower pid) keeps the id.
    const bool mine_first =
        start_ns_ < h.start_ns || (start_ns_ == h.start_ns && ::getpid() < h.pid);
    if (h.phase == runtime::AgentPhase::kStarting && mine_first) continue;
    who = "pid " + std::to_string(h.pid) + " on host " + h.host;
    return false;
  }
  return true;
}

void AgentApp::create_status_entities() {
  Dds& d = *dds_;
  d.hello_r = d.p->reader(d.p->topic(runtime::topic::kAgent), "uavinspect_agent_status_reader",
                          &d.hello_ev);
  d.hello_w = d.p->writer(d.p->topic(runtime::topic::kAgent), "uavinspect_agent_status_writer");
}

bool AgentApp::claim_id() {
  create_status_entities();
  sleep_for(opt_.id_check_time, stop_);
  std::string who;
  if (!id_is_free(who)) {
    spdlog::error("agent id {} is already alive ({}) on domain {}; refusing to start a second one",
                  opt_.id, who, opt_.transport.domain);
    return false;
  }
  publish_hello(runtime::AgentPhase::kStarting, 0);
  sleep_for(0.3, stop_);
  if (!id_is_free(who)) {
    spdlog::error(
        "agent id {} was claimed at the same time by {} on domain {}, which started first; "
        "refusing to start a second one",
        opt_.id, who, opt_.transport.domain);
    return false;
  }
  return true;
}

void AgentApp::create_data_path() {
  const int n = world_->config.uav_count;
  // The node's first box is the reader's creation filter; the driver's start() sets it again
  // (no change, so no parameter update) and announces.
  const BoxPolicy policy;
  const runtime::PositionRegion first(AgentNode(world_, opt_.id, policy).first_box());
  link_ = std::make_unique<runtime::DdsAgentLink>(*dds_->p, opt_.id, n, world_->targets.size(),
                                                  first, wake_,
                                                  std::chrono::duration<double>(opt_.ack_timeout));
  link_->set_delivery(runtime::parse_delivery(opt_.lockstep_delivery));
  if (forge_at_ >= 0) link_->forge_command(forge_at_, forge_accel_);
  driver_ = std::make_unique<AgentDriver>(world_, opt_.id, *link_, policy, wall_seconds);
  if (debug_.is_open()) driver_->node().set_debug_log(&debug_);
  // The driver asks the world to take this agent back after a gap (docs/runtime.md, "Rejoin").
  link_->set_hello_sender([this, n](const runtime::AgentHello& h) {
    spdlog::info("declared dead by the world; asking to rejoin");
    publish_hello(h.phase, static_cast<std::uint32_t>(n - 1));
    on_rejoin_request();
  });
  driver_->start();
}

void AgentApp::on_rejoin_request() {
  const auto now = Clock::now();
  // A new streak of requests after a second without one (the world readmitted this agent).
  if (now - rejoin_last_ > std::chrono::seconds(1)) rejoin_first_ = now;
  rejoin_last_ = now;
  if (now - rejoin_first_ > std::chrono::duration<double>(opt_.rejoin_reconnect)) {
    spdlog::warn("not readmitted {:.1f} s after asking to rejoin", opt_.rejoin_reconnect);
    reconnect_due_ = true;  // after the driver's pump: the link is in use now
    rejoin_first_ = now;
  }
}

void AgentApp::reconnect() {
  // Stopped (SIGSTOP) past the participant lease, this agent's participant was removed by the
  // others while it still knew them; then its hello did not always reach the world, or the
  // world's status did not reach it (seen under load). A new participant is discovered afresh by
  // every process.
  spdlog::warn("rejoining with a new participant");
  dds_->p.reset();  // deletes every entity of the old one (the link's and the status topic's)
  dds_->hello_w = nullptr;
  dds_->hello_r = nullptr;
  dds_->p = std::make_unique<runtime::Participant>(opt_.transport,
                                                   "uavinspect-agent-" + std::to_string(opt_.id));
  create_status_entities();
  link_->reconnect(*dds_->p);
  ++reconnects_;
}

void AgentApp::test_hang() {
  // Test-only (docs/runtime.md): UAVINSPECT_TEST_HANG=STEP:SECONDS stops this control loop for
  // SECONDS once it has stepped STEP, while Fast DDS's threads go on.
  if (hang_at_ < 0 || driver_->node().last_step() < hang_at_) return;
  spdlog::warn("test hook: the control loop hangs for {:.1f} s at step {}", hang_s_,
               driver_->node().last_step());
  hang_at_ = -1;
  hang_wall_ns_ = runtime::wall_ns();
  std::this_thread::sleep_for(std::chrono::duration<double>(hang_s_));
  spdlog::warn("test hook: the control loop runs again");
}

bool AgentApp::wait_ready() {
  const std::size_t peers = static_cast<std::size_t>(world_->config.uav_count - 1);
  const auto t0 = Clock::now();
  std::uint64_t seen = 0;
  bool ready_sent = false, world_wait_logged = false;
  while (!stop_.load()) {
    pump();
    if (driver_->node().last_step() >= 0 || driver_->mission_phase() >= 2) return true;
    // Discovery can take longer than the id check under load: keep checking until ready.
    if (!id_is_free(refused_by_)) return false;
    const bool world = link_->world_matched();
    if (world) world_seen_ = true;
    const std::size_t matched = link_->peers_matched();
    const std::size_t announced = driver_->node().peers_announced();
    // Peers the world gave up on before the start (never started, or left) are not waited for.
    const std::size_t absent = driver_->peers_absent();
    if (world && matched + absent >= peers && driver_->peers_accounted() >= peers && !ready_sent) {
      if (absent > 0) {
        spdlog::info("ready without {} peer(s) that the world started without", absent);
      }
      publish_hello(runtime::AgentPhase::kReady, static_cast<std::uint32_t>(matched));
      ready_sent = true;
      ready_s_ = seconds_since(created_);
    }
    if (seconds_since(t0) > opt_.startup_timeout) {
      // The world's own wait ends at the same time and it starts with the agents it has: one
      // that sees the world but not yet its data path keeps waiting (up to twice the time) and
      // joins late as a rejoin, instead of leaving (at 100 agent processes 72 left so).
      if (!world && !(link_->world_heard() && seconds_since(t0) < 2.0 * opt_.startup_timeout)) {
        return false;
      }
      if (!world) {
        if (!world_wait_logged) {
          spdlog::info(
              "after {:.0f} s: the world is there but its state and command endpoints "
              "are not matched yet ({}); waiting up to {:.0f} s more",
              opt_.startup_timeout, link_->matched_summary(), opt_.startup_timeout);
          world_wait_logged = true;
        }
        wake_.wait(seen, std::chrono::milliseconds(20));
        continue;
      }
      if (!ready_sent) {
        spdlog::info(
            "after {:.0f} s: {} of {} peers matched ({}), {} announcements; waiting for the world "
            "to start without the others",
            opt_.startup_timeout, matched, peers, link_->matched_summary(), announced);
        publish_hello(runtime::AgentPhase::kReady, static_cast<std::uint32_t>(matched));
        ready_sent = true;
        ready_s_ = seconds_since(created_);
      }
    }
    wake_.wait(seen, std::chrono::milliseconds(20));
  }
  return true;
}

void AgentApp::pump() {
  test_hang();
  link_->keepalive();
  driver_->pump();
  // Lock-step, a position query pending: wait (bounded) for every live peer's answer.
  if (!driver_->waiting_for_replies()) return;
  const auto q0 = Clock::now();
  std::uint64_t seen = 0;
  while (driver_->waiting_for_replies() && !driver_->node().replies_complete() && !stop_.load() &&
         seconds_since(q0) < opt_.ack_timeout) {
    wake_.wait(seen, std::chrono::milliseconds(5));
    link_->keepalive();
    driver_->pump();
  }
  if (driver_->waiting_for_replies() && !driver_->node().replies_complete()) {
    std::string missing;
    for (int j : driver_->node().awaited()) missing += " " + std::to_string(j);
    spdlog::warn("step {}: no position reply from{} within {:.1f} s",
                 driver_->node().last_step() + 1, missing, opt_.ack_timeout);
    driver_->abandon_query();
  }
  if (driver_->waiting_for_replies()) driver_->pump();  // step on the replies (or without them)
}

void AgentApp::watch_state_silence() {
  const std::int64_t states = driver_->counters().states.received;
  const auto now = Clock::now();
  if (states != states_seen_ || !link_->world_present() || !driver_->alive_in_world() ||
      driver_->node().last_step() < 0 || driver_->mission_phase() >= 2) {
    states_seen_ = states;
    states_at_ = now;
    return;
  }
  const bool realtime = driver_->clock_mode() == runtime::ClockMode::kRealtime;
  const double limit = (realtime ? 1.0 : 4.0) * opt_.state_silence_reconnect;
  if (std::chrono::duration<double>(now - states_at_).count() <= limit) return;
  // Seen after a process died holding a shared-memory port's lock: a live agent that had
  // reconnected, matched with the world and heard by it, received no state for 80 s.
  spdlog::warn("no state from the world for {:.1f} s at step {} while matched with it", limit,
               driver_->node().last_step());
  reconnect_due_ = true;
  states_at_ = now;
}

int AgentApp::run_mission_loop() {
  std::uint64_t seen = 0;
  auto world_missing_since = Clock::now();
  bool world_missing = false;
  bool world_reconnected = false;       // during this absence of the world
  (void)link_->take_longest_silence();  // the start-up's pauses are no freeze
  while (!stop_.load()) {
    pump();
    // Frozen past the participant lease (SIGSTOP, a hang): the others removed this participant
    // and may not take it back (docs/runtime.md, "Rejoin").
    const double frozen = link_->take_longest_silence().count();
    if (frozen > opt_.frozen_reconnect) {
      spdlog::warn("the control loop was stopped for {:.1f} s", frozen);
      reconnect_due_ = true;
    }
    watch_state_silence();
    if (reconnect_due_) {
      reconnect_due_ = false;
      reconnect();
    }
    if (driver_->mission_phase() >= 2) break;
    if (link_->world_present()) {
      world_seen_ = true;
      world_missing = false;
    } else if (!world_missing) {
      world_missing = true;
      world_reconnected = false;
      world_missing_since = Clock::now();
    } else if (!world_reconnected && seconds_since(world_missing_since) > opt_.world_reconnect) {
      // The world's participant removed this one while a stuck shared-memory port blocked it,
      // and neither found the other again (docs/runtime.md, "Rejoin"): once, a new participant;
      // the world lost timeout counts from there.
      spdlog::warn("no world simulator matched for {:.1f} s at step {}", opt_.world_reconnect,
                   driver_->node().last_step());
      reconnect_due_ = true;
      world_reconnected = true;
      world_missing_since = Clock::now();
    } else if (world_reconnected && seconds_since(world_missing_since) > opt_.world_lost_timeout) {
      spdlog::error("the world simulator disappeared at step {}", driver_->node().last_step());
      flush_debug_log();
      write_stats("world lost");
      return kExitWorldLost;
    }
    wake_.wait(seen, std::chrono::milliseconds(20));
  }
  return kExitOk;
}

int AgentApp::run_checked() {
  Dds& d = *dds_;
  const int n = world_->config.uav_count;
  d.p = std::make_unique<runtime::Participant>(opt_.transport,
                                               "uavinspect-agent-" + std::to_string(opt_.id));
  // 1. Hello: is the id free?
  if (!claim_id()) return kExitRefused;
  // 2. The data path, and the announcement.
  create_data_path();
  // 3. Ready when matched with the world and every peer.
  if (!wait_ready()) {
    if (!refused_by_.empty()) {
      spdlog::error(
          "agent id {} is already alive ({}) on domain {}; refusing to start a second one", opt_.id,
          refused_by_, opt_.transport.domain);
      return kExitRefused;
    }
    if (link_->world_heard()) {
      spdlog::error(
          "the world simulator on domain {} had not matched this agent's state and command "
          "endpoints after {:.0f} s ({})",
          opt_.transport.domain, 2.0 * opt_.startup_timeout, link_->matched_summary());
    } else {
      spdlog::error("no world simulator on domain {} after {:.0f} s", opt_.transport.domain,
                    opt_.startup_timeout);
    }
    return kExitWorldLost;
  }
  publish_hello(runtime::AgentPhase::kRunning, static_cast<std::uint32_t>(n - 1));
  runtime::arm_injected_loss();
  // 4. Step on every state until the world ends the mission.
  const auto run0 = Clock::now();
  const int rc = run_mission_loop();
  if (rc != kExitOk) return rc;
  print_figures(seconds_since(run0));
  flush_debug_log();
  write_stats(stop_.load() ? "stopped" : "mission ended");
  return kExitOk;
}

void AgentApp::print_figures(double stepping_s) const {
  const NodeCounters& c = driver_->node().counters();
  const DriverCounters& dc = driver_->counters();
  const runtime::DdsLinkCounters& lc = link_->counters();
  const double steps = std::max<double>(1, static_cast<double>(c.steps));
  spdlog::info(
      "wall {:.3f} s stepping ({:.3f} ms per step: core {:.3f} ms, waiting for acknowledgements "
      "{:.3f} ms, for position replies {:.3f} ms); sent {} samples, {} bytes",
      stepping_s, 1e3 * stepping_s / steps, 1e3 * dc.compute_s / steps, 1e3 * lc.ack_s / steps,
      1e3 * dc.query_s / steps, lc.sent_samples, lc.sent_bytes);
  spdlog::info(
      "{} steps; positions received {}, used {} (per step {:.2f} and {:.2f}, mean Voronoi degree "
      "{:.2f}); bitsets received {}, used {}; box changes {}, box uncovered {}, radius misses {}, "
      "ack timeouts {}, write refusals {}, lost writes {}, dropped peers {}",
      c.steps, c.positions_received, c.positions_used,
      static_cast<double>(c.positions_received) / steps,
      static_cast<double>(c.positions_used) / steps, static_cast<double>(c.voronoi_degree) / steps,
      c.bitsets_received, c.bitsets_used, c.box_changes, c.box_uncovered, c.radius_misses,
      lc.ack_timeouts, lc.write_refusals + hello_refusals_, lc.lost_writes + hello_lost_,
      driver_->node().dropped().size());
  spdlog::info(
      "position queries {}, replies received {} (with a position {}), replies sent {}, query "
      "timeouts {}, unverified steps {}, certain-box misses {}, late samples {} ({} delivery)",
      c.queries, c.replies_received, c.reply_positions, c.replies_sent, c.query_timeouts,
      c.unverified_steps, c.certain_box_misses, c.late_samples,
      runtime::to_string(link_->delivery()));
  spdlog::info(
      "samples dropped: {} whose sender was not the identity they came through, {} implausible",
      dds_->p->senders().total(), driver_->node().plausibility().total());
}

nlohmann::json link_json(const runtime::LinkCounters& c) {
  return {{"received", c.received},
          {"gaps", c.gaps},
          {"late", c.late},
          {"duplicates", c.duplicates},
          {"filtered", c.filtered}};
}

nlohmann::json link_json(const DriverCounters& d) {
  nlohmann::json j;
  j["states"] = link_json(d.states);
  for (const auto* table : {&d.positions, &d.bitsets}) {
    nlohmann::json per = nlohmann::json::object();
    for (const auto& [peer, c] : *table) per[std::to_string(peer)] = link_json(c);
    j[table == &d.positions ? "positions" : "bitsets"] = per;
  }
  j["positions_total"] = link_json(runtime::total(d.positions));
  j["bitsets_total"] = link_json(runtime::total(d.bitsets));
  return j;
}

void AgentApp::flush_debug_log() {
  // Before the counters, which say the run is over: a process killed while its participant is
  // torn down (slow on a loaded machine; the launcher kills after --agent-grace) keeps its
  // --debug-log whole (Runtime.TwentyAgentProcesses... once found one agent's cells missing).
  if (debug_.is_open()) debug_.flush();
}

void AgentApp::write_stats(const char* outcome) const {
  if (opt_.stats_file.empty() || !driver_) return;
  const NodeCounters& c = driver_->node().counters();
  const runtime::DdsLinkCounters& lc = link_->counters();
  const auto per_step = [&c](std::int64_t n) {
    return c.steps > 0 ? static_cast<double>(n) / static_cast<double>(c.steps) : 0.0;
  };
  nlohmann::json j = {
      {"id", opt_.id},
      {"outcome", outcome},
      {"steps", c.steps},
      {"positions_received", c.positions_received},
      {"positions_used", c.positions_used},
      {"voronoi_degree", c.voronoi_degree},
      {"positions_received_per_step", per_step(c.positions_received)},
      {"positions_used_per_step", per_step(c.positions_used)},
      {"voronoi_degree_mean", per_step(c.voronoi_degree)},
      {"bitsets_received", c.bitsets_received},
      {"bitsets_used", c.bitsets_used},
      {"box_changes", c.box_changes},
      {"queries", c.queries},
      {"query_timeouts", c.query_timeouts},
      {"unverified_steps", c.unverified_steps},
      {"certain_box_misses", c.certain_box_misses},
      {"late_samples", c.late_samples},
      {"lockstep_delivery", runtime::to_string(link_->delivery())},
      {"radius_misses", c.radius_misses},
      {"ack_timeouts", lc.ack_timeouts},
      {"write_refusals", lc.write_refusals + hello_refusals_},
      {"lost_writes", lc.lost_writes + hello_lost_},
      {"dropped_peers", driver_->node().dropped().size()},
      {"sent_samples", lc.sent_samples},
      {"sent_bytes", lc.sent_bytes},
      {"stale_positions", c.stale_positions},
      {"late_bitsets", c.late_bitsets},
      {"sensed_used", c.sensed_used},
      {"lost_used", c.lost_used},
      {"readmitted_peers", c.readmitted_peers},
      {"rejoin_requests", driver_->counters().rejoin_requests},
      {"states_before_death", driver_->counters().states_before_death},
      {"reconnects", reconnects_},
      {"links", link_json(driver_->counters())},
      {"injected_loss",
       {{"datagrams", runtime::injected_loss().datagrams},
        {"dropped", runtime::injected_loss().dropped}}},
      {"sender_mismatches", dds_->p->senders().total()},
      {"sender_mismatch_detail", dds_->p->senders().to_json()},
      {"plausibility_rejections", driver_->node().plausibility().total()},
      {"plausibility_detail", plausibility_json(driver_->node().plausibility())},
      {"ready_s", ready_s_},
      {"peak_rss_kib", uavinspect::process::peak_rss_kib()},
      {"discovery", opt_.transport.discovery_server.empty() ? "simple" : "server"},
  };
  if (hang_wall_ns_ > 0) j["test_hang_wall_ns"] = hang_wall_ns_;  // when the hook's hang began
  std::ofstream f(opt_.stats_file);
  f << j.dump(2) << "\n";
  if (!f) {
    spdlog::warn("--stats: cannot write '{}'", opt_.stats_file);
  }
}

}  // namespace uavinspect::agent
