#include "dds_agent.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <map>
#include <set>
#include <thread>

#include "uavinspect/dds/convert.hpp"
#include "uavinspect_msgsPubSubTypes.h"

namespace uavinspect::agent {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

namespace {
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
eprosima::fastrtps::Duration_t duration(double s) {
  const auto sec = static_cast<std::int32_t>(s);
  return {sec, static_cast<std::uint32_t>((s - sec) * 1e9)};
}
}  // namespace

struct AgentApp::Dds {
  explicit Dds(runtime::Wakeup& w) : wake(w) {}
  runtime::Wakeup& wake;  ///< owned by the app: stop() may notify it from the signal thread
  runtime::ReaderEvents state_ev{wake}, pos_ev{wake}, bits_ev{wake}, status_ev{wake}, hello_ev{wake},
      query_ev{wake}, reply_ev{wake};
  runtime::WriterEvents writer_ev{wake};
  std::unique_ptr<runtime::Participant> p;  // after the listeners: destroyed before them
  dds::DataWriter* hello_w = nullptr;
  dds::DataWriter* pos_w = nullptr;
  dds::DataWriter* bits_w = nullptr;
  dds::DataWriter* cmd_w = nullptr;
  dds::DataWriter* query_w = nullptr;
  dds::DataWriter* reply_w = nullptr;
  dds::DataReader* hello_r = nullptr;
  dds::DataReader* state_r = nullptr;
  dds::DataReader* pos_r = nullptr;
  dds::DataReader* bits_r = nullptr;
  dds::DataReader* status_r = nullptr;
  dds::DataReader* query_r = nullptr;
  dds::DataReader* reply_r = nullptr;
  dds::ContentFilteredTopic* pos_cft = nullptr;
  std::map<dds::InstanceHandle_t, int> pos_writer_sender;
  struct Hello {
    runtime::AgentHello h;
    dds::InstanceHandle_t writer;
    bool alive = true;
  };
  std::vector<Hello> hellos;
  // Serialized sizes (CDR payload bytes) of what this agent writes, for the traffic figures.
  msgs::PositionSamplePubSubType pos_type;
  msgs::BitsetSamplePubSubType bits_type;
  msgs::CommandPubSubType cmd_type;
  msgs::PositionQueryPubSubType query_type;
  msgs::PositionReplyPubSubType reply_type;
  std::function<std::uint32_t()> size_of(eprosima::fastdds::dds::TopicDataType& t, void* data) {
    return t.getSerializedSizeProvider(data);
  }
  std::function<std::uint32_t()> pos_size(void* p) { return size_of(pos_type, p); }
  std::function<std::uint32_t()> bits_size(void* p) { return size_of(bits_type, p); }
  std::function<std::uint32_t()> cmd_size(void* p) { return size_of(cmd_type, p); }
  std::function<std::uint32_t()> query_size(void* p) { return size_of(query_type, p); }
  std::function<std::uint32_t()> reply_size(void* p) { return size_of(reply_type, p); }
};

AgentApp::AgentApp(AgentOptions options) : opt_(std::move(options)) {
  start_ns_ = runtime::wall_ns();
  who_ = "uavinspect-agent " + std::to_string(opt_.id);
  const ScenarioConfig cfg = runtime::load_runtime_config(opt_.config_file, opt_.agents);
  if (opt_.id < 0 || opt_.id >= cfg.uav_count) {
    throw InputError("--id: value '" + std::to_string(opt_.id) + "': expected an integer in [0, " +
                     std::to_string(cfg.uav_count - 1) + "] (uavs.count is " +
                     std::to_string(cfg.uav_count) + " in " + opt_.config_file + ")");
  }
  world_ = Scenario::build(cfg);
  runtime::check_runtime_limits(*world_);
  node_ = std::make_unique<AgentNode>(world_, opt_.id);
  if (!opt_.debug_log.empty()) {
    debug_.open(opt_.debug_log);
    if (!debug_) {
      throw InputError("--debug-log: value '" + opt_.debug_log + "': expected a writable file");
    }
    node_->set_debug_log(&debug_);
  }
  opt_.transport.expected_participants = cfg.uav_count + 2;
  runtime::load_qos(opt_.transport);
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
  dds_.reset();  // delete_contained_entities(), then delete_participant()
  return rc;
}

void AgentApp::put(eprosima::fastdds::dds::DataWriter* w, void* sample, const char* what) {
  if (!runtime::write_sample(w, sample, who_.c_str(), what, std::chrono::duration<double>(opt_.ack_timeout),
                             write_refusals_)) {
    ++lost_writes_;
  }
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
  put(dds_->hello_w, &s, "agent status");
}

bool AgentApp::id_is_free(std::string& who) {
  Dds& d = *dds_;
  msgs::AgentStatus s;
  dds::SampleInfo info;
  while (d.hello_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    // Samples come only from writers that are matched; the instance is ALIVE while one of them
    // still asserts liveliness (this agent has not written its own hello yet at the first check).
    if (info.valid_data) {
      d.hellos.push_back({runtime::from_wire(s), info.publication_handle,
                          info.instance_state == dds::ALIVE_INSTANCE_STATE});
    }
  }
  const dds::InstanceHandle_t own = d.hello_w->get_instance_handle();
  for (const auto& [h, writer, alive] : d.hellos) {
    if (h.sender != opt_.id || writer == own) continue;
    if (!alive || h.phase == runtime::AgentPhase::kStopping) continue;
    // Two starting at once: the earlier start (then the lower pid) keeps the id.
    const bool mine_first = start_ns_ < h.start_ns ||
                            (start_ns_ == h.start_ns && ::getpid() < h.pid);
    if (h.phase == runtime::AgentPhase::kStarting && mine_first) continue;
    who = "pid " + std::to_string(h.pid) + " on host " + h.host;
    return false;
  }
  return true;
}

bool AgentApp::wait_ready() {
  Dds& d = *dds_;
  const std::size_t peers = static_cast<std::size_t>(world_->config.uav_count - 1);
  const auto t0 = Clock::now();
  std::uint64_t seen = 0;
  bool ready_sent = false;
  while (!stop_.load()) {
    pump();
    if (node_->last_step() >= 0 || mission_phase_ >= 2) return true;  // the world started
    // Discovery can take longer than the id check under load: keep checking until ready.
    if (!id_is_free(refused_by_)) return false;
    const bool world = runtime::matched_count(d.state_r) >= 1 &&
                       runtime::matched_count(d.cmd_w) >= 1;
    if (world) world_seen_ = true;
    // Own writer and reader of a topic match each other: N matched = every peer and itself.
    const std::size_t all =
        std::min({runtime::matched_count(d.pos_r), runtime::matched_count(d.pos_w),
                  runtime::matched_count(d.bits_r), runtime::matched_count(d.bits_w),
                  runtime::matched_count(d.query_r), runtime::matched_count(d.query_w),
                  runtime::matched_count(d.reply_r), runtime::matched_count(d.reply_w)});
    const std::size_t matched = all > 0 ? all - 1 : 0;
    std::size_t announced = 0;  // peers whose announcement arrived (not this agent's own)
    for (const auto& [handle, sender] : d.pos_writer_sender) {
      if (sender != opt_.id) ++announced;
    }
    if (world && matched >= peers && announced >= peers && !ready_sent) {
      publish_hello(runtime::AgentPhase::kReady, static_cast<std::uint32_t>(matched));
      ready_sent = true;
    }
    if (seconds_since(t0) > opt_.startup_timeout) {
      if (!world) return false;
      if (!ready_sent) {
        std::fprintf(stderr,
                     "uavinspect-agent %d: after %.0f s: %zu of %zu peers matched (position "
                     "reader %zu, writer %zu; bitset reader %zu, writer %zu), %zu announcements; "
                     "waiting for the world to start without the others\n",
                     opt_.id, opt_.startup_timeout, matched, peers, runtime::matched_count(d.pos_r),
                     runtime::matched_count(d.pos_w), runtime::matched_count(d.bits_r),
                     runtime::matched_count(d.bits_w), announced);
        publish_hello(runtime::AgentPhase::kReady, static_cast<std::uint32_t>(matched));
        ready_sent = true;
      }
    }
    d.wake.wait(seen, std::chrono::milliseconds(20));
  }
  return true;
}

void AgentApp::take_exchange() {
  Dds& d = *dds_;
  {
    msgs::PositionSample s;
    dds::SampleInfo info;
    while (d.pos_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      d.pos_writer_sender[info.publication_handle] = s.sender();
      node_->on_position(runtime::from_wire(s));
    }
  }
  {
    msgs::BitsetSample s;
    dds::SampleInfo info;
    while (d.bits_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) node_->on_bitset(runtime::from_wire(s), s.recipient());
    }
  }
  {
    // Peers' queries are answered at once, also while this agent waits for its own replies.
    msgs::PositionQuery s;
    dds::SampleInfo info;
    while (d.query_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (auto a = node_->answer(runtime::from_wire(s))) {
        a->stamp_ns = runtime::wall_ns();
        msgs::PositionReply w = runtime::to_wire(*a);
        put(d.reply_w, &w, "position reply");
        sent_samples_ += 1;
        sent_bytes_ += d.reply_size(&w)();
      }
    }
  }
  {
    msgs::PositionReply s;
    dds::SampleInfo info;
    while (d.reply_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) node_->on_reply(runtime::from_wire(s));
    }
  }
  {
    msgs::MissionStatus s;
    dds::SampleInfo info;
    while (d.status_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) mission_phase_ = s.phase();
    }
  }
  for (const auto& loss : d.pos_ev.take_lost()) {
    auto it = d.pos_writer_sender.find(loss.writer);
    if (it != d.pos_writer_sender.end()) node_->on_peer_lost(it->second);
  }
}

void AgentApp::pump() {
  Dds& d = *dds_;
  std::vector<runtime::StateMsg> states;
  {
    msgs::MeasuredState s;
    dds::SampleInfo info;
    while (d.state_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && s.uav() == opt_.id) states.push_back(runtime::from_wire(s));
    }
  }
  // Positions and bitsets after the states: everything of step k-1 was acknowledged before the
  // world wrote state k, so it is in the reader caches now.
  take_exchange();
  if (states.empty()) return;
  if (states.back().mode == runtime::ClockMode::kRealtime) {
    step_on(states.back());  // real time: the newest state only
  } else {
    for (const auto& s : states) step_on(s);
  }
}

void AgentApp::step_on(const runtime::StateMsg& state) {
  Dds& d = *dds_;
  auto wall = [] { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); };
  auto c0 = Clock::now();
  auto r = node_->step(state, wall());
  if (!r && node_->pending_query() != nullptr) {
    // Lock-step, request outside the box certainly in force: ask every live peer for its step
    // k-1 position inside the request, wait (bounded) for every answer, then step.
    const auto q0 = Clock::now();
    runtime::PositionQueryMsg q = *node_->pending_query();
    q.stamp_ns = runtime::wall_ns();
    msgs::PositionQuery w = runtime::to_wire(q);
    put(d.query_w, &w, "position query");
    sent_samples_ += 1;
    sent_bytes_ += d.query_size(&w)();
    std::uint64_t seen = 0;
    while (!node_->replies_complete() && !stop_.load() && seconds_since(q0) < opt_.ack_timeout) {
      take_exchange();
      if (node_->replies_complete()) break;
      d.wake.wait(seen, std::chrono::milliseconds(5));
    }
    if (!node_->replies_complete()) {
      std::string missing;
      for (int j : node_->awaited()) missing += " " + std::to_string(j);
      std::fprintf(stderr, "uavinspect-agent %d: step %lld: no position reply from%s within %.1f s\n",
                   opt_.id, static_cast<long long>(state.step), missing.c_str(), opt_.ack_timeout);
      node_->abandon_query();
    }
    query_s_ += seconds_since(q0);
    c0 = Clock::now();
    r = node_->step(state, wall());
  }
  if (!r) return;
  const auto c1 = Clock::now();
  compute_s_ += std::chrono::duration<double>(c1 - c0).count();
  if (r->new_box) {
    if (d.pos_cft->set_expression_parameters(runtime::box_parameters(*r->new_box)) !=
        ReturnCode_t::RETCODE_OK) {
      std::fprintf(stderr, "uavinspect-agent %d: could not update the position filter\n", opt_.id);
    }
  }
  const std::int64_t stamp = runtime::wall_ns();
  msgs::PositionSample ps = runtime::to_wire(r->out.position, stamp);
  put(d.pos_w, &ps, "position");
  sent_samples_ += 1;
  sent_bytes_ += d.pos_size(&ps)();
  if (r->out.bitset) {
    for (int rec : r->out.bitset->recipients) {
      msgs::BitsetSample bs =
          runtime::to_wire(*r->out.bitset, rec, world_->targets.size(), stamp);
      put(d.bits_w, &bs, "bitset");
      sent_samples_ += 1;
      sent_bytes_ += d.bits_size(&bs)();
    }
  }
  if (state.mode == runtime::ClockMode::kLockstep) {
    // Deterministic delivery: every step-k sample is in its readers' caches before the command
    // lets the world write state k+1.
    const auto a0 = Clock::now();
    const auto wait = duration(opt_.ack_timeout);
    if (d.pos_w->wait_for_acknowledgments(wait) != ReturnCode_t::RETCODE_OK) ++ack_timeouts_;
    if (r->out.bitset && d.bits_w->wait_for_acknowledgments(wait) != ReturnCode_t::RETCODE_OK) {
      ++ack_timeouts_;
    }
    ack_s_ += std::chrono::duration<double>(Clock::now() - a0).count();
  }
  r->command.stamp_ns = runtime::wall_ns();
  msgs::Command c = runtime::to_wire(r->command);
  put(d.cmd_w, &c, "command");
  sent_samples_ += 1;
  sent_bytes_ += d.cmd_size(&c)();
}

int AgentApp::run_checked() {
  Dds& d = *dds_;
  const int id = opt_.id;
  const int n = world_->config.uav_count;
  d.p = std::make_unique<runtime::Participant>(opt_.transport, "uavinspect-agent-" + std::to_string(id));

  // 1. Hello: is the id free?
  d.hello_r = d.p->reader(d.p->topic(runtime::topic::kAgent), "uavinspect_agent_status_reader",
                          &d.hello_ev);
  d.hello_w = d.p->writer(d.p->topic(runtime::topic::kAgent), "uavinspect_agent_status_writer");
  d.status_r = d.p->reader(d.p->topic(runtime::topic::kStatus), "uavinspect_mission_status_reader",
                           &d.status_ev);
  {
    const auto t0 = Clock::now();
    while (!stop_.load() && seconds_since(t0) < opt_.id_check_time) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::string who;
    if (!id_is_free(who)) {
      std::fprintf(stderr,
                   "uavinspect-agent: error: agent id %d is already alive (%s) on domain %d; "
                   "refusing to start a second one\n",
                   id, who.c_str(), opt_.transport.domain);
      return kExitRefused;
    }
    publish_hello(runtime::AgentPhase::kStarting, 0);
    const auto t1 = Clock::now();
    while (!stop_.load() && seconds_since(t1) < 0.3) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!id_is_free(who)) {
      std::fprintf(stderr,
                   "uavinspect-agent: error: agent id %d was claimed at the same time by %s on "
                   "domain %d, which started first; refusing to start a second one\n",
                   id, who.c_str(), opt_.transport.domain);
      return kExitRefused;
    }
  }

  // 2. The data path.
  const std::string sid = std::to_string(id);
  auto* state_t = d.p->filtered("uavinspect/state/" + sid, d.p->topic(runtime::topic::kState),
                                "uav = %0", {sid});
  d.state_r = d.p->reader(state_t, "uavinspect_state_reader", &d.state_ev);
  d.cmd_w = d.p->writer(d.p->topic(runtime::topic::kCommand), "uavinspect_command_writer",
                        &d.writer_ev);
  const PositionMsg announcement = node_->announce();
  d.pos_cft = d.p->filtered("uavinspect/position/" + sid, d.p->topic(runtime::topic::kPosition),
                            runtime::kPositionFilter, runtime::box_parameters(node_->box()));
  d.pos_r = d.p->reader(d.pos_cft, "uavinspect_position_reader", &d.pos_ev);
  d.pos_w = d.p->writer(d.p->topic(runtime::topic::kPosition), "uavinspect_position_writer",
                        &d.writer_ev, static_cast<std::size_t>(n));
  auto* bits_t = d.p->filtered("uavinspect/bitset/" + sid, d.p->topic(runtime::topic::kBitset),
                               "recipient = %0", {sid});
  d.bits_r = d.p->reader(bits_t, "uavinspect_bitset_reader", &d.bits_ev);
  d.bits_w = d.p->writer(d.p->topic(runtime::topic::kBitset), "uavinspect_bitset_writer",
                         &d.writer_ev, static_cast<std::size_t>(n));
  d.query_r = d.p->reader(d.p->topic(runtime::topic::kPositionQuery),
                          "uavinspect_position_query_reader", &d.query_ev);
  d.query_w = d.p->writer(d.p->topic(runtime::topic::kPositionQuery),
                          "uavinspect_position_query_writer", &d.writer_ev);
  auto* reply_t = d.p->filtered("uavinspect/position_reply/" + sid,
                                d.p->topic(runtime::topic::kPositionReply), "recipient = %0", {sid});
  d.reply_r = d.p->reader(reply_t, "uavinspect_position_reply_reader", &d.reply_ev);
  d.reply_w = d.p->writer(d.p->topic(runtime::topic::kPositionReply),
                          "uavinspect_position_reply_writer", &d.writer_ev,
                          static_cast<std::size_t>(n));
  msgs::PositionSample a = runtime::to_wire(announcement, runtime::wall_ns());
  put(d.pos_w, &a, "announcement");

  // 3. Ready when matched with the world and every peer.
  if (!wait_ready()) {
    if (!refused_by_.empty()) {
      std::fprintf(stderr,
                   "uavinspect-agent: error: agent id %d is already alive (%s) on domain %d; "
                   "refusing to start a second one\n",
                   id, refused_by_.c_str(), opt_.transport.domain);
      return kExitRefused;
    }
    std::fprintf(stderr, "uavinspect-agent %d: error: no world simulator on domain %d after %.0f s\n",
                 id, opt_.transport.domain, opt_.startup_timeout);
    return kExitWorldLost;
  }
  publish_hello(runtime::AgentPhase::kRunning, static_cast<std::uint32_t>(n - 1));

  // 4. Step on every state until the world ends the mission.
  const auto run0 = Clock::now();
  std::uint64_t seen = 0;
  auto world_missing_since = Clock::now();
  bool world_missing = false;
  while (!stop_.load()) {
    pump();
    if (mission_phase_ >= 2) break;
    const bool world = runtime::matched_count(d.state_r) >= 1;
    if (world) {
      world_seen_ = true;
      world_missing = false;
    } else if (!world_missing) {
      world_missing = true;
      world_missing_since = Clock::now();
    } else if (seconds_since(world_missing_since) > opt_.world_lost_timeout) {
      std::fprintf(stderr, "uavinspect-agent %d: error: the world simulator disappeared at step %lld\n",
                   id, static_cast<long long>(node_->last_step()));
      write_stats("world lost");
      return kExitWorldLost;
    }
    d.wake.wait(seen, std::chrono::milliseconds(20));
  }
  const NodeCounters& c = node_->counters();
  std::fprintf(stderr,
               "uavinspect-agent %d: wall %.3f s stepping (%.3f ms per step: core %.3f ms, "
               "waiting for acknowledgements %.3f ms, for position replies %.3f ms); sent %lld "
               "samples, %lld bytes\n",
               id, seconds_since(run0), 1e3 * seconds_since(run0) / std::max<double>(1, c.steps),
               1e3 * compute_s_ / std::max<double>(1, c.steps),
               1e3 * ack_s_ / std::max<double>(1, c.steps),
               1e3 * query_s_ / std::max<double>(1, c.steps), static_cast<long long>(sent_samples_),
               static_cast<long long>(sent_bytes_));
  std::fprintf(stderr,
               "uavinspect-agent %d: %lld steps; positions received %lld, used %lld; bitsets "
               "received %lld, used %lld; box changes %lld, box uncovered %lld, radius misses "
               "%lld, ack timeouts %lld, write refusals %lld, lost writes %lld, dropped peers %zu\n",
               id, static_cast<long long>(c.steps), static_cast<long long>(c.positions_received),
               static_cast<long long>(c.positions_used), static_cast<long long>(c.bitsets_received),
               static_cast<long long>(c.bitsets_used), static_cast<long long>(c.box_changes),
               static_cast<long long>(c.box_uncovered), static_cast<long long>(c.radius_misses),
               static_cast<long long>(ack_timeouts_), static_cast<long long>(write_refusals_),
               static_cast<long long>(lost_writes_), node_->dropped().size());
  std::fprintf(stderr,
               "uavinspect-agent %d: position queries %lld, replies received %lld (with a position "
               "%lld), replies sent %lld, query timeouts %lld, unverified steps %lld, certain-box "
               "misses %lld\n",
               id, static_cast<long long>(c.queries), static_cast<long long>(c.replies_received),
               static_cast<long long>(c.reply_positions), static_cast<long long>(c.replies_sent),
               static_cast<long long>(c.query_timeouts), static_cast<long long>(c.unverified_steps),
               static_cast<long long>(c.certain_box_misses));
  write_stats(stop_.load() ? "stopped" : "mission ended");
  return kExitOk;
}

void AgentApp::write_stats(const char* outcome) const {
  if (opt_.stats_file.empty()) return;
  const NodeCounters& c = node_->counters();
  const nlohmann::json j = {
      {"id", opt_.id},
      {"outcome", outcome},
      {"steps", c.steps},
      {"positions_received", c.positions_received},
      {"positions_used", c.positions_used},
      {"bitsets_received", c.bitsets_received},
      {"bitsets_used", c.bitsets_used},
      {"box_changes", c.box_changes},
      {"queries", c.queries},
      {"query_timeouts", c.query_timeouts},
      {"unverified_steps", c.unverified_steps},
      {"certain_box_misses", c.certain_box_misses},
      {"radius_misses", c.radius_misses},
      {"ack_timeouts", ack_timeouts_},
      {"write_refusals", write_refusals_},
      {"lost_writes", lost_writes_},
      {"dropped_peers", node_->dropped().size()},
      {"sent_samples", sent_samples_},
      {"sent_bytes", sent_bytes_},
  };
  std::ofstream f(opt_.stats_file);
  f << j.dump(2) << "\n";
  if (!f) {
    std::fprintf(stderr, "uavinspect-agent %d: warning: --stats: cannot write '%s'\n", opt_.id,
                 opt_.stats_file.c_str());
  }
}

}  // namespace uavinspect::agent
