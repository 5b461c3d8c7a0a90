#include "uavinspect/transport/memory_bus.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace uavinspect::runtime {

void AgentInbox::clear() {
  states.clear();
  positions.clear();
  bitsets.clear();
  queries.clear();
  replies.clear();
  status.clear();
  peers_lost.clear();
}

bool AgentInbox::empty() const {
  return states.empty() && positions.empty() && bitsets.empty() && queries.empty() &&
         replies.empty() && status.empty() && peers_lost.empty();
}

void WorldInbox::clear() {
  commands.clear();
  hellos.clear();
  agents_lost.clear();
}

bool FaultModel::ideal() const {
  return drop == 0.0 && delay_steps == 0 && jitter_steps == 0 && duplicate == 0.0 &&
         partitions.empty();
}

class MemoryBus::AgentEnd : public AgentLink {
 public:
  AgentEnd(MemoryBus& bus, int id) : bus_(bus), id_(id) {}
  void send(const PositionMsg& m) override {
    for (int j = 0; j < bus_.agents_; ++j) {
      if (j != id_) bus_.post(id_, j, m, 1);
    }
  }
  void send(const BitsetMsg& m) override {
    for (const int r : m.recipients) {
      if (r < 0 || r >= bus_.agents_ || r == id_) continue;
      BitsetMsg one = m;
      one.recipients = {r};
      bus_.post(id_, r, std::move(one), 1);
    }
  }
  void send(const PositionQueryMsg& m) override {
    for (int j = 0; j < bus_.agents_; ++j) {
      if (j != id_) bus_.post(id_, j, m, 0);
    }
  }
  void send(const PositionReplyMsg& m) override {
    if (m.recipient >= 0 && m.recipient < bus_.agents_) bus_.post(id_, m.recipient, m, 0);
  }
  void send(const CommandMsg& m) override { bus_.post(id_, kWorld, m, 0); }
  void send(const AgentHello& m) override { bus_.post(id_, kWorld, m, 0); }
  void set_position_region(const PositionRegion& region) override { bus_.set_region(id_, region); }
  void flush() override {}
  void receive(AgentInbox& in) override {
    for (Envelope& e : bus_.take_due(id_)) {
      std::visit(
          [&](auto& m) {  // the envelope is ours: its payload is moved into the inbox
            using T = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<T, PositionMsg>) {
              if (!bus_.inside_box(id_, e)) {
                ++bus_.counters_.filtered;
                return;
              }
              in.positions.push_back(std::move(m));
            } else if constexpr (std::is_same_v<T, BitsetMsg>) {
              in.bitsets.push_back(std::move(m));
            } else if constexpr (std::is_same_v<T, PositionQueryMsg>) {
              in.queries.push_back(std::move(m));
            } else if constexpr (std::is_same_v<T, PositionReplyMsg>) {
              in.replies.push_back(std::move(m));
            } else if constexpr (std::is_same_v<T, StateMsg>) {
              in.states.push_back(std::move(m));
            } else if constexpr (std::is_same_v<T, StatusMsg>) {
              in.status.push_back(std::move(m));
            } else if constexpr (std::is_same_v<T, int>) {
              in.peers_lost.push_back(m);
            }
            ++bus_.counters_.delivered;
          },
          e.payload);
    }
  }

 private:
  MemoryBus& bus_;
  int id_;
};

class MemoryBus::WorldEnd : public WorldLink {
 public:
  explicit WorldEnd(MemoryBus& bus) : bus_(bus) {}
  void send(const StateMsg& m) override {
    if (m.uav >= 0 && m.uav < bus_.agents_) bus_.post(kWorld, m.uav, m, 0);
  }
  void send(const StatusMsg& m) override {
    for (int j = 0; j < bus_.agents_; ++j) bus_.post(kWorld, j, m, 0);
  }
  void receive(WorldInbox& in) override {
    for (Envelope& e : bus_.take_due(kWorld)) {
      if (auto* c = std::get_if<CommandMsg>(&e.payload)) {
        in.commands.push_back(std::move(*c));
      } else if (auto* h = std::get_if<AgentHello>(&e.payload)) {
        in.hellos.push_back(std::move(*h));
      } else if (auto* lost = std::get_if<int>(&e.payload)) {
        in.agents_lost.push_back({*lost, "its process was disconnected from the bus"});
      }
      ++bus_.counters_.delivered;
    }
  }

 private:
  MemoryBus& bus_;
};

MemoryBus::MemoryBus(int agents, FaultModel faults)
    : agents_(agents), faults_(std::move(faults)), rng_(faults_.seed) {
  if (agents < 1) throw std::invalid_argument("MemoryBus: agents must be >= 1");
  const auto probability = [](double p, const char* what) {
    if (!(p >= 0.0 && p <= 1.0)) {
      throw std::invalid_argument(std::string("MemoryBus: ") + what + " must be in [0, 1]");
    }
  };
  probability(faults_.drop, "drop");
  probability(faults_.duplicate, "duplicate");
  if (faults_.delay_steps < 0 || faults_.jitter_steps < 0 || faults_.box_lag_steps < 0) {
    throw std::invalid_argument("MemoryBus: delays must be >= 0");
  }
  const auto n = static_cast<std::size_t>(agents);
  queues_.resize(n + 1);
  boxes_.resize(n);
  gone_.assign(n, 0);
  for (int i = 0; i < agents; ++i) ends_.push_back(std::make_unique<AgentEnd>(*this, i));
  world_end_ = std::make_unique<WorldEnd>(*this);
}

MemoryBus::~MemoryBus() = default;

AgentLink& MemoryBus::agent(int id) { return *ends_.at(static_cast<std::size_t>(id)); }
WorldLink& MemoryBus::world() { return *world_end_; }

void MemoryBus::disconnect(int id) {
  auto& g = gone_.at(static_cast<std::size_t>(id));
  if (g) return;
  g = 1;
  queues_[static_cast<std::size_t>(id)].clear();
  for (int j = 0; j < agents_; ++j) {
    if (j != id && !gone_[static_cast<std::size_t>(j)]) {
      queues_[static_cast<std::size_t>(j)].push_back({step_, seq_++, step_, Payload{id}});
    }
  }
  queues_.back().push_back({step_, seq_++, step_, Payload{id}});
}

void MemoryBus::reconnect(int id) { gone_.at(static_cast<std::size_t>(id)) = 0; }

bool MemoryBus::faulty_link(int from, int to) const {
  return faults_.world_links || (from != kWorld && to != kWorld);
}

bool MemoryBus::cut(int from, int to) const {
  if (from == kWorld || to == kWorld) return false;
  for (const Partition& p : faults_.partitions) {
    if (step_ < p.from_step || step_ >= p.to_step) continue;
    const bool a = std::find(p.group.begin(), p.group.end(), from) != p.group.end();
    const bool b = std::find(p.group.begin(), p.group.end(), to) != p.group.end();
    if (a != b) return true;
  }
  return false;
}

double MemoryBus::uniform() {
  // The top 53 bits of a 64-bit draw: the same sequence on every platform.
  return static_cast<double>(rng_() >> 11) * 0x1.0p-53;
}

int MemoryBus::draw_delay() {
  int d = faults_.delay_steps;
  if (faults_.jitter_steps > 0) {
    d += static_cast<int>(uniform() * static_cast<double>(faults_.jitter_steps + 1));
  }
  return d;
}

void MemoryBus::post(int from, int to, Payload p, int base) {
  if (from != kWorld && gone_[static_cast<std::size_t>(from)]) return;
  if (to != kWorld && gone_[static_cast<std::size_t>(to)]) return;
  ++counters_.sent;
  const auto queue = static_cast<std::size_t>(to == kWorld ? agents_ : to);
  if (!faulty_link(from, to) || faults_.ideal()) {
    queues_[queue].push_back({step_ + base, seq_++, step_, std::move(p)});
    return;
  }
  if (cut(from, to)) {
    ++counters_.partitioned;
    return;
  }
  if (faults_.drop > 0.0 && uniform() < faults_.drop) {
    ++counters_.dropped;
    return;
  }
  const bool twice = faults_.duplicate > 0.0 && uniform() < faults_.duplicate;
  if (twice) {
    ++counters_.duplicated;
    queues_[queue].push_back({step_ + base + draw_delay(), seq_++, step_, p});
  }
  queues_[queue].push_back({step_ + base + draw_delay(), seq_++, step_, std::move(p)});
}

std::vector<MemoryBus::Envelope> MemoryBus::take_due(int to) {
  auto& q = queues_[static_cast<std::size_t>(to == kWorld ? agents_ : to)];
  std::vector<Envelope> due;
  if (to != kWorld && gone_[static_cast<std::size_t>(to)]) return due;
  const auto split =
      std::stable_partition(q.begin(), q.end(), [&](const Envelope& e) { return e.due > step_; });
  due.assign(std::make_move_iterator(split), std::make_move_iterator(q.end()));
  q.erase(split, q.end());
  std::sort(due.begin(), due.end(), [](const Envelope& a, const Envelope& b) {
    return a.due != b.due ? a.due < b.due : a.seq < b.seq;
  });
  return due;
}

void MemoryBus::set_region(int reader, const PositionRegion& region) {
  auto& h = boxes_[static_cast<std::size_t>(reader)];
  if (!h.empty() && h.back().step == step_) {
    h.back().region = region;
  } else {
    h.push_back({step_, region});
  }
  // Keep the newest box that every queued position may still need, and the later ones.
  const std::int64_t oldest =
      step_ - faults_.box_lag_steps - faults_.delay_steps - faults_.jitter_steps - 2;
  std::size_t keep = 0;
  while (keep + 1 < h.size() && h[keep + 1].step <= oldest) ++keep;
  h.erase(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(keep));
}

bool MemoryBus::inside_box(int reader, const Envelope& e) const {
  const auto& h = boxes_[static_cast<std::size_t>(reader)];
  if (h.empty()) return true;  // no filter set yet: everything
  const std::int64_t applies = e.sent_at - faults_.box_lag_steps;
  const Region_at* in_force = &h.front();
  for (const Region_at& b : h) {
    if (b.step <= applies) in_force = &b;
  }
  const auto& m = std::get<PositionMsg>(e.payload);
  return in_force->region.contains(m.position);
}

}  // namespace uavinspect::runtime
