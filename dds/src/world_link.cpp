#include "uavinspect/dds/world_link.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <iterator>

#include "uavinspect/dds/convert.hpp"

namespace uavinspect::runtime {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

struct DdsWorldLink::Entities {
  explicit Entities(Wakeup& w) : cmd_ev(w), hello_ev(w), heartbeat_ev(w), writer_ev(w) {}
  ReaderEvents cmd_ev, hello_ev, heartbeat_ev;
  WriterEvents writer_ev;
  dds::DataWriter* state_w = nullptr;
  dds::DataWriter* status_w = nullptr;
  dds::DataWriter* clock_w = nullptr;
  dds::DataWriter* truth_w = nullptr;
  dds::DataReader* cmd_r = nullptr;
  dds::DataReader* hello_r = nullptr;
  dds::DataReader* heartbeat_r = nullptr;
};

DdsWorldLink::DdsWorldLink(Participant& p, int agents, Wakeup& wake,
                           std::chrono::duration<double> retry)
    : p_(p), agents_(agents), retry_(retry), e_(std::make_unique<Entities>(wake)) {
  Entities& d = *e_;
  d.status_w = p.writer(p.topic(topic::kStatus), "uavinspect_mission_status_writer");
  d.clock_w = p.writer(p.topic(topic::kClock), "uavinspect_clock_writer");
  d.truth_w = p.writer(p.topic(topic::kTruth), "uavinspect_truth_writer");
  d.hello_r = p.reader(p.topic(topic::kAgent), "uavinspect_agent_status_reader", &d.hello_ev);
  d.cmd_r = p.reader(p.topic(topic::kCommand), "uavinspect_command_reader", &d.cmd_ev);
  d.heartbeat_r =
      p.reader(p.topic(topic::kHeartbeat), "uavinspect_heartbeat_reader", &d.heartbeat_ev);
  d.state_w = p.writer(p.topic(topic::kState), "uavinspect_state_writer", &d.writer_ev,
                       static_cast<std::size_t>(agents));
}

DdsWorldLink::~DdsWorldLink() { close(); }

void DdsWorldLink::close() { sender_.stop(); }

namespace {
// Keys of the sender queue: one per UAV's state, one for the status, one for the clock.
constexpr std::uint64_t kStatusKey = 1ULL << 32, kClockKey = kStatusKey + 1;
}  // namespace

template <class Wire>
void DdsWorldLink::put(std::uint64_t key, dds::DataWriter* w, Wire sample, const char* what) {
  // Runs on the sender thread (transport/send_queue.hpp): the write may block, the loop not.
  sender_.push(key, [this, w, what, sample = std::move(sample)]() mutable {
    std::int64_t refused = 0;
    const bool ok = write_sample(w, &sample, what, retry_, refused);
    write_refusals_ += refused;
    if (!ok) ++lost_writes_;
  });
}

void DdsWorldLink::send(const StateMsg& m) {
  StateMsg s = m;
  if (s.stamp_ns == 0) s.stamp_ns = wall_ns();
  put(static_cast<std::uint32_t>(s.uav), e_->state_w, to_wire(s), "measured state");
}

void DdsWorldLink::send(const StatusMsg& m) {
  put(kStatusKey, e_->status_w, to_wire(m), "mission status");
}

void DdsWorldLink::send_clock(std::int64_t step, double t, double dt, ClockMode mode, double rate,
                              double wall_elapsed, std::int64_t stamp_ns) {
  msgs::Clock c;
  c.sender(kWorldSender);
  c.step(step);
  c.t(t);
  c.dt(dt);
  c.mode(static_cast<std::uint8_t>(mode));
  c.rate(rate);
  c.wall_elapsed(wall_elapsed);
  c.stamp_ns(stamp_ns);
  put(kClockKey, e_->clock_w, std::move(c), "clock");
}

void DdsWorldLink::send_truth(const TruthMsg& m) {
  // Once, without the retry of put(), and never merged with a newer one (a sample carries the
  // inspections since the last): queued without a key, the oldest dropped past the bound.
  sender_.push([this, w = to_wire(m)]() mutable {
    if (e_->truth_w->write(&w, dds::HANDLE_NIL) != ReturnCode_t::RETCODE_OK) ++truth_refusals_;
  });
}

void DdsWorldLink::take_hellos(WorldInbox& in) {
  msgs::AgentStatus s;
  dds::SampleInfo info;
  while (e_->hello_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    const AgentHello h = from_wire(s);
    if (h.sender < 0 || h.sender >= agents_) continue;
    if (!p_.senders().accept("agent", h.sender, info.publication_handle)) continue;
    if (h.phase == AgentPhase::kStopping) {
      present_.erase(info.publication_handle);
    } else if (!started_) {
      present_[info.publication_handle] = h.sender;
    }
    if (h.phase != AgentPhase::kReady && h.phase != AgentPhase::kRunning) continue;
    // The first writer that became ready for an id is the agent; a refused duplicate never
    // gets here (it exits before it says ready).
    const auto it = hello_writer_.find(h.sender);
    if (it != hello_writer_.end() && it->second != info.publication_handle) continue;
    if (!hello_.count(h.sender)) heard_[h.sender] = std::chrono::steady_clock::now();
    hello_writer_[h.sender] = info.publication_handle;
    hello_[h.sender] = h;
    writer_uav_[info.publication_handle] = h.sender;
    in.hellos.push_back(h);
  }
}

void DdsWorldLink::receive(WorldInbox& in) {
  Entities& d = *e_;
  SenderCheck& who = p_.senders();
  take_hellos(in);
  {
    msgs::Command s;
    dds::SampleInfo info;
    while (d.cmd_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const CommandMsg c = from_wire(s);
      if (!hello_.count(c.sender)) continue;  // not an accepted agent
      if (!who.accept("command", c.sender, info.publication_handle)) continue;
      // Also from the participant whose hello was accepted for that id: unsecured, a second
      // process in the same partition cannot command the UAV either.
      if (!same_participant(info.publication_handle, hello_writer_[c.sender])) {
        who.count("command", c.sender, "(not the participant of the agent's hello)");
        continue;
      }
      writer_uav_.emplace(info.publication_handle, c.sender);
      in.commands.push_back(c);
    }
  }
  {
    msgs::Heartbeat s;
    dds::SampleInfo info;
    while (d.heartbeat_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || !hello_.count(s.sender())) continue;
      // Only the agent's own identity keeps it alive (docs/security.md), and only the participant
      // whose hello was accepted, as for its commands.
      if (!who.accept("heartbeat", s.sender(), info.publication_handle)) continue;
      if (!same_participant(info.publication_handle, hello_writer_[s.sender()])) continue;
      heard_[s.sender()] = std::chrono::steady_clock::now();
      HeartbeatLink& l = heartbeat_links_[s.sender()];
      if (l.writer != info.publication_handle) {  // a new process or participant: seq from 1
        l.seq = SequenceTracker{};
        l.writer = info.publication_handle;
      }
      l.seq.on(s.seq(), l.counters);
    }
  }
  std::vector<ReaderEvents::Loss> lost = d.cmd_ev.take_lost();
  for (const auto& h : d.hello_ev.take_lost()) lost.push_back(h);
  for (const auto& loss : lost) {
    present_.erase(loss.writer);
    const auto it = writer_uav_.find(loss.writer);
    spdlog::debug("writer {} {} ({})", it == writer_uav_.end() ? -1 : it->second,
                  loss.unmatched ? "left" : "lost its liveliness",
                  it == writer_uav_.end() ? "not an agent's" : "an agent's");
    if (it == writer_uav_.end()) continue;
    const int uav = it->second;
    if (!started_) {
      hello_.erase(uav);
      hello_writer_.erase(uav);
      continue;
    }
    if (loss.unmatched) {
      in.agents_lost.push_back(
          {uav, "its writer left (process ended or participant lease expired)", false});
    } else {
      in.agents_lost.push_back({uav, "liveliness lost", true});
    }
  }
}

std::map<int, double> DdsWorldLink::heartbeat_ages() const {
  std::map<int, double> out;
  const auto now = std::chrono::steady_clock::now();
  for (const auto& [id, t] : heard_) {
    if (hello_.count(id)) out[id] = std::chrono::duration<double>(now - t).count();
  }
  return out;
}

void DdsWorldLink::forget(int id) {
  hello_.erase(id);
  hello_writer_.erase(id);
  heard_.erase(id);
  // Losses of its old writers that arrive later must not hit the agent that takes the id next.
  for (auto it = writer_uav_.begin(); it != writer_uav_.end();) {
    it = it->second == id ? writer_uav_.erase(it) : std::next(it);
  }
}

bool DdsWorldLink::present(int id) const {
  return std::any_of(present_.begin(), present_.end(),
                     [id](const auto& w) { return w.second == id; });
}

bool DdsWorldLink::all_matched(std::size_t agents) const {
  return matched_count(e_->state_w) >= agents && matched_count(e_->cmd_r) >= agents;
}

std::string DdsWorldLink::matched_summary() const {
  char buf[120];
  std::snprintf(buf, sizeof buf, "matched %zu state readers and %zu command writers",
                matched_count(e_->state_w), matched_count(e_->cmd_r));
  return buf;
}

void DdsWorldLink::flush_status(std::chrono::duration<double> timeout) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!sender_.drain(timeout)) {
    spdlog::warn("{} writes still queued after {:.1f} s", sender_.pending(), timeout.count());
  }
  const double left = std::max(
      0.0, timeout.count() -
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  e_->status_w->wait_for_acknowledgments(dds_duration(left));
}

std::int64_t DdsWorldLink::truth_refusals() const {
  return truth_refusals_ + sender_.counters().dropped;
}

}  // namespace uavinspect::runtime
