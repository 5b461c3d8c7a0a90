#include "uavinspect/dds/agent_link.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>

#include "uavinspect/dds/convert.hpp"
#include "uavinspect_msgsPubSubTypes.h"

namespace uavinspect::runtime {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

/// Takes every valid sample of `r` and hands it to `f(sample, info)`. The sample object is kept
/// per thread and type: the agent's loop calls this for six readers at every wake-up, mostly
/// finding nothing, and constructing the wire types (bounded sequences) each time was 5 % of an
/// agent's CPU at 16 agents (perf).
template <class Sample, class F>
void take_all(dds::DataReader* r, F&& f) {
  thread_local Sample s;
  dds::SampleInfo info;
  while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) f(s, info);
  }
}

template <class PubSub, class Sample>
std::uint32_t serialized_size(Sample& s) {
  static PubSub type;
  return type.getSerializedSizeProvider(&s)();
}

}  // namespace

struct DdsAgentLink::Entities {
  explicit Entities(Wakeup& w)
      : state_ev(w), pos_ev(w), bits_ev(w), status_ev(w), query_ev(w), reply_ev(w), writer_ev(w) {}
  ReaderEvents state_ev, pos_ev, bits_ev, status_ev, query_ev, reply_ev;
  WriterEvents writer_ev;
  dds::DataWriter* pos_w = nullptr;
  dds::DataWriter* bits_w = nullptr;
  dds::DataWriter* cmd_w = nullptr;
  dds::DataWriter* query_w = nullptr;
  dds::DataWriter* reply_w = nullptr;
  dds::DataWriter* heartbeat_w = nullptr;
  dds::DataReader* state_r = nullptr;
  dds::DataReader* pos_r = nullptr;
  dds::DataReader* bits_r = nullptr;
  dds::DataReader* status_r = nullptr;
  dds::DataReader* query_r = nullptr;
  dds::DataReader* reply_r = nullptr;
  dds::ContentFilteredTopic* pos_cft = nullptr;
  std::map<dds::InstanceHandle_t, int> pos_writer_sender;  ///< who wrote the positions seen
};

DdsAgentLink::DdsAgentLink(Participant& p, int id, int agents, std::size_t target_count,
                           const PositionRegion& region, Wakeup& wake,
                           std::chrono::duration<double> retry)
    : id_(id), agents_(agents), target_count_(target_count), retry_(retry), wake_(wake) {
  box_params_ = region_parameters(region);
  create(p);
}

void DdsAgentLink::reconnect(Participant& p) {
  e_.reset();  // its listeners: the old participant, which called them, is gone
  create(p);
}

void DdsAgentLink::create(Participant& p) {
  p_ = &p;
  e_ = std::make_unique<Entities>(wake_);
  Entities& d = *e_;
  const auto n = static_cast<std::size_t>(agents_);
  const std::string sid = std::to_string(id_);
  auto* state_t = p.filtered("uavinspect/state/" + sid, p.topic(topic::kState), "uav = %0", {sid});
  d.state_r = p.reader(state_t, "uavinspect_state_reader", &d.state_ev);
  d.cmd_w = p.writer(p.topic(topic::kCommand), "uavinspect_command_writer", &d.writer_ev);
  d.status_r = p.reader(p.topic(topic::kStatus), "uavinspect_mission_status_reader", &d.status_ev);
  d.pos_cft = p.filtered("uavinspect/position/" + sid, p.topic(topic::kPosition), kPositionFilter,
                         box_params_);
  d.pos_r = p.reader(d.pos_cft, "uavinspect_position_reader", &d.pos_ev);
  d.pos_w = p.writer(p.topic(topic::kPosition), "uavinspect_position_writer", &d.writer_ev, n);
  auto* bits_t =
      p.filtered("uavinspect/bitset/" + sid, p.topic(topic::kBitset), "recipient = %0", {sid});
  d.bits_r = p.reader(bits_t, "uavinspect_bitset_reader", &d.bits_ev);
  d.bits_w = p.writer(p.topic(topic::kBitset), "uavinspect_bitset_writer", &d.writer_ev, n);
  d.query_r =
      p.reader(p.topic(topic::kPositionQuery), "uavinspect_position_query_reader", &d.query_ev);
  d.query_w =
      p.writer(p.topic(topic::kPositionQuery), "uavinspect_position_query_writer", &d.writer_ev);
  auto* reply_t = p.filtered("uavinspect/position_reply/" + sid, p.topic(topic::kPositionReply),
                             "recipient = %0", {sid});
  d.reply_r = p.reader(reply_t, "uavinspect_position_reply_reader", &d.reply_ev);
  d.reply_w =
      p.writer(p.topic(topic::kPositionReply), "uavinspect_position_reply_writer", &d.writer_ev, n);
  d.heartbeat_w = p.writer(p.topic(topic::kHeartbeat), "uavinspect_heartbeat_writer");
}

DdsAgentLink::~DdsAgentLink() = default;

void DdsAgentLink::put(dds::DataWriter* w, void* sample, const char* what, std::uint32_t bytes) {
  if (!write_sample(w, sample, what, retry_, counters_.write_refusals, [this] { keepalive(); })) {
    ++counters_.lost_writes;
  }
  counters_.sent_samples += 1;
  counters_.sent_bytes += bytes;
}

void DdsAgentLink::send(const PositionMsg& m) {
  step_ = std::max(step_, m.step);
  msgs::PositionSample s = to_wire(m, wall_ns());
  put(e_->pos_w, &s, m.step < 0 ? "announcement" : "position",
      serialized_size<msgs::PositionSamplePubSubType>(s));
}

void DdsAgentLink::send(const BitsetMsg& m) {
  const std::int64_t stamp = wall_ns();
  for (const int rec : m.recipients) {
    msgs::BitsetSample s = to_wire(m, rec, target_count_, stamp);
    put(e_->bits_w, &s, "bitset", serialized_size<msgs::BitsetSamplePubSubType>(s));
    bits_unflushed_ = true;
  }
}

void DdsAgentLink::send(const PositionQueryMsg& m) {
  PositionQueryMsg q = m;
  q.stamp_ns = wall_ns();
  msgs::PositionQuery s = to_wire(q);
  put(e_->query_w, &s, "position query", serialized_size<msgs::PositionQueryPubSubType>(s));
}

void DdsAgentLink::send(const PositionReplyMsg& m) {
  PositionReplyMsg r = m;
  r.stamp_ns = wall_ns();
  msgs::PositionReply s = to_wire(r);
  put(e_->reply_w, &s, "position reply", serialized_size<msgs::PositionReplyPubSubType>(s));
}

void DdsAgentLink::send(const CommandMsg& m) {
  CommandMsg c = m;
  if (c.step == forge_step_) c.u = Vec3(forge_accel_, 0.0, 0.0);
  c.stamp_ns = wall_ns();
  c.problems += static_cast<std::uint32_t>(counters_.lost_writes + counters_.ack_timeouts);
  msgs::Command s = to_wire(c);
  put(e_->cmd_w, &s, "command", serialized_size<msgs::CommandPubSubType>(s));
}

void DdsAgentLink::send(const AgentHello& m) {
  if (hello_) hello_(m);
}

void DdsAgentLink::set_position_region(const PositionRegion& region) {
  std::vector<std::string> params = region_parameters(region);
  if (params == box_params_) return;  // no change: no parameter update to the writers
  box_params_ = params;
  if (e_->pos_cft->set_expression_parameters(params) != ReturnCode_t::RETCODE_OK) {
    spdlog::error("could not update the position filter");
  }
}

void DdsAgentLink::keepalive() {
  const auto now = std::chrono::steady_clock::now();
  if (now - asserted_ < std::chrono::milliseconds(50)) return;
  longest_silence_ = std::max(longest_silence_, std::chrono::duration<double>(now - asserted_));
  asserted_ = now;
  msgs::Heartbeat h;
  h.sender(id_);
  h.step(step_);
  h.seq(++heartbeat_seq_);
  h.stamp_ns(wall_ns());
  // Not retried: the next one follows in 50 ms, and a retry must not hold the loop up.
  if (!e_->heartbeat_w->write(&h)) ++counters_.write_refusals;
}

bool DdsAgentLink::acknowledged(dds::DataWriter* w) {
  // In slices of 50 ms with a heartbeat between them: a wait for a dead reader (up to its
  // participant's 3 s lease) must not make this agent look dead too.
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    keepalive();
    const double left =
        retry_.count() -
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (left <= 0.0) return false;
    if (w->wait_for_acknowledgments(dds_duration(std::min(0.05, left))) ==
        ReturnCode_t::RETCODE_OK) {
      return true;
    }
  }
}

LockstepDelivery parse_delivery(const std::string& value) {
  if (value == "ordered") return LockstepDelivery::kOrdered;
  if (value == "acknowledged") return LockstepDelivery::kAcknowledged;
  throw InputError("--lockstep-delivery: value '" + value + "': expected acknowledged or ordered");
}

const char* to_string(LockstepDelivery d) {
  return d == LockstepDelivery::kOrdered ? "ordered" : "acknowledged";
}

void DdsAgentLink::flush() {
  // Deterministic delivery in lock-step: every sample of this step is in its readers' caches
  // before the command lets the world write the next state. Ordered: trusted to the transport's
  // order (the node counts the samples that came late).
  if (delivery_ == LockstepDelivery::kOrdered) {
    bits_unflushed_ = false;
    return;
  }
  const auto a0 = std::chrono::steady_clock::now();
  if (!acknowledged(e_->pos_w)) ++counters_.ack_timeouts;
  if (bits_unflushed_ && !acknowledged(e_->bits_w)) ++counters_.ack_timeouts;
  bits_unflushed_ = false;
  counters_.ack_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - a0).count();
}

void DdsAgentLink::receive(AgentInbox& in) {
  Entities& d = *e_;
  SenderCheck& who = p_->senders();
  // Every sample must come through a writer of the identity it claims (sender_check.hpp).
  const auto from = [&](const char* topic, int sender, const dds::SampleInfo& info) {
    return who.accept(topic, sender, info.publication_handle);
  };
  // States first: everything of step k-1 was acknowledged before the world wrote state k, so
  // what is taken after them is complete for the step.
  take_all<msgs::MeasuredState>(d.state_r, [&](const msgs::MeasuredState& s, const auto& info) {
    if (s.uav() == id_ && from("state", kWorldSender, info)) in.states.push_back(from_wire(s));
  });
  take_all<msgs::PositionSample>(d.pos_r, [&](const msgs::PositionSample& s, const auto& info) {
    if (!from("position", s.sender(), info)) return;
    d.pos_writer_sender[info.publication_handle] = s.sender();
    in.positions.push_back(from_wire(s));
  });
  take_all<msgs::BitsetSample>(d.bits_r, [&](const msgs::BitsetSample& s, const auto& info) {
    if (from("bitset", s.sender(), info)) in.bitsets.push_back(from_wire(s));
  });
  take_all<msgs::PositionQuery>(d.query_r, [&](const msgs::PositionQuery& s, const auto& info) {
    if (from("position_query", s.sender(), info)) in.queries.push_back(from_wire(s));
  });
  take_all<msgs::PositionReply>(d.reply_r, [&](const msgs::PositionReply& s, const auto& info) {
    if (from("position_reply", s.sender(), info)) in.replies.push_back(from_wire(s));
  });
  take_all<msgs::MissionStatus>(d.status_r, [&](const msgs::MissionStatus& s, const auto& info) {
    if (from("status", kWorldSender, info)) in.status.push_back(from_wire(s));
  });
  for (const auto& loss : d.pos_ev.take_lost()) {
    const auto it = d.pos_writer_sender.find(loss.writer);
    if (it != d.pos_writer_sender.end()) in.peers_lost.push_back(it->second);
  }
}

bool DdsAgentLink::world_matched() const {
  return matched_count(e_->state_r) >= 1 && matched_count(e_->cmd_w) >= 1;
}

bool DdsAgentLink::world_present() const { return matched_count(e_->state_r) >= 1; }

bool DdsAgentLink::world_heard() const {
  return matched_count(e_->state_r) >= 1 || matched_count(e_->cmd_w) >= 1 ||
         matched_count(e_->status_r) >= 1;
}

std::size_t DdsAgentLink::peers_matched() const {
  const Entities& d = *e_;
  const std::size_t all =
      std::min({matched_count(d.pos_r), matched_count(d.pos_w), matched_count(d.bits_r),
                matched_count(d.bits_w), matched_count(d.query_r), matched_count(d.query_w),
                matched_count(d.reply_r), matched_count(d.reply_w)});
  return all > 0 ? all - 1 : 0;
}

std::string DdsAgentLink::matched_summary() const {
  const Entities& d = *e_;
  char buf[160];
  std::snprintf(buf, sizeof buf, "position reader %zu, writer %zu; bitset reader %zu, writer %zu",
                matched_count(d.pos_r), matched_count(d.pos_w), matched_count(d.bits_r),
                matched_count(d.bits_w));
  return buf;
}

}  // namespace uavinspect::runtime
