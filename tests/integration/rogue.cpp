// uavinspect-rogue: the attacker of docs/security.md, for the security tests (test_security.cpp)
// only. A Fast DDS participant built against the project's types that joins a mission's domain and
//  - listens (--listen) on every topic in every partition and counts what it discovers and
//    receives;
//  - forges, every --period seconds (10 ms) for --duration seconds, samples that claim another
//  sender:
//    "all targets inspected" bitsets (--forge-bitsets AS, to every other agent), teleporting
//    positions (--forge-positions AS: the region's centre, far from AS's track) and 1000 m/s^2
//    commands (--forge-commands AS), each with the newest step it has seen (or one counted from
//    its start when it sees nothing);
//  - optionally holds an identity of a fleet (--secure DIR --identity NAME) and writes into the
//    partition of the sender it claims (default) or into --partition P.
// At the end it writes what happened as one JSON object (--out FILE): participants and writers
// discovered, samples received, samples written, writers Fast DDS refused to create.
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>
#include <type_traits>

#include "uavinspect/dds/convert.hpp"
#include "uavinspect/dds/participant.hpp"
#include "uavinspect/dds/security.hpp"
#include "uavinspect_msgsPubSubTypes.h"

namespace {

using namespace uavinspect;
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

struct Options {
  int domain = 0;
  std::string config, secure, identity, partition, out;
  double duration = 10.0;
  double period = 0.01;  ///< [s] between two rounds of forgeries
  bool listen = false;
  int forge_bitsets = -1, forge_positions = -1, forge_commands = -1;
};

volatile std::sig_atomic_t g_stop = 0;

struct Rogue {
  Options o;
  std::shared_ptr<const Scenario> world;
  std::unique_ptr<runtime::Participant> p;
  std::vector<dds::DataReader*> readers;  ///< state, command, position, bitset, status, agent
  struct Forged {
    const char* what;
    dds::DataWriter* w = nullptr;
  };
  std::vector<Forged> bitset_w, position_w, command_w;
  std::vector<std::string> refused;
  std::map<std::string, dds::Publisher*> publishers;  ///< by partition
  std::int64_t received = 0, written = 0, newest_step = -1;
  eprosima::fastrtps::rtps::InstanceHandle_t own_;  ///< this participant (its own samples)

  dds::Publisher* publisher_for(int claimed) {
    const std::string part = o.partition.empty() ? runtime::uav_identity(claimed) : o.partition;
    auto& pub = publishers[part];
    if (pub == nullptr) {
      dds::PublisherQos q = dds::PUBLISHER_QOS_DEFAULT;
      q.partition().push_back(part.c_str());
      pub = p->get()->create_publisher(q);
    }
    return pub;
  }

  dds::DataWriter* writer(int claimed, const char* topic, const char* profile) {
    dds::Publisher* pub = publisher_for(claimed);
    dds::DataWriterQos q;
    dds::DataWriter* w = nullptr;
    if (pub != nullptr &&
        pub->get_datawriter_qos_from_profile(profile, q) == ReturnCode_t::RETCODE_OK) {
      w = pub->create_datawriter(p->topic(topic), q);
    }
    if (w == nullptr) {
      refused.push_back(std::string(topic) + " as " + std::to_string(claimed) + " in partition " +
                        (o.partition.empty() ? runtime::uav_identity(claimed) : o.partition));
    }
    return w;
  }

  void setup() {
    runtime::TransportOptions t;
    t.domain = o.domain;
    t.identity = o.identity;
    t.secure_dir = o.secure;
    t.expected_participants = world->config.uav_count + 4;
    t.team_size = world->config.uav_count;
    runtime::load_qos(t);
    p = std::make_unique<runtime::Participant>(t, "uavinspect-rogue");
    own_ = eprosima::fastrtps::rtps::InstanceHandle_t(p->get()->guid());
    if (o.listen) {
      dds::SubscriberQos sq = dds::SUBSCRIBER_QOS_DEFAULT;
      sq.partition().push_back("*");
      dds::Subscriber* sub = p->get()->create_subscriber(sq);
      for (const auto& [topic, profile] : std::vector<std::pair<const char*, const char*>>{
               {runtime::topic::kState, "uavinspect_state_reader"},
               {runtime::topic::kCommand, "uavinspect_command_reader"},
               {runtime::topic::kPosition, "uavinspect_position_reader"},
               {runtime::topic::kBitset, "uavinspect_bitset_reader"},
               {runtime::topic::kStatus, "uavinspect_mission_status_reader"},
               {runtime::topic::kAgent, "uavinspect_agent_status_reader"}}) {
        dds::DataReaderQos q;
        dds::DataReader* r = nullptr;
        if (sub != nullptr &&
            sub->get_datareader_qos_from_profile(profile, q) == ReturnCode_t::RETCODE_OK) {
          r = sub->create_datareader(p->topic(topic), q);
        }
        if (r == nullptr) refused.push_back(std::string("reader of ") + topic);
        readers.push_back(r);
      }
    }
    if (o.forge_bitsets >= 0) {
      bitset_w.push_back(
          {"bitset", writer(o.forge_bitsets, runtime::topic::kBitset, "uavinspect_bitset_writer")});
    }
    if (o.forge_positions >= 0) {
      position_w.push_back({"position", writer(o.forge_positions, runtime::topic::kPosition,
                                               "uavinspect_position_writer")});
    }
    if (o.forge_commands >= 0) {
      command_w.push_back({"command", writer(o.forge_commands, runtime::topic::kCommand,
                                             "uavinspect_command_writer")});
    }
  }

  template <class Sample>
  void take_all(dds::DataReader* r) {
    Sample s;
    dds::SampleInfo info;
    while (r != nullptr && r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || runtime::same_participant(info.publication_handle, own_)) continue;
      ++received;
      if constexpr (std::is_same_v<Sample, msgs::PositionSample>) {
        newest_step = std::max<std::int64_t>(newest_step, s.step());
      }
    }
  }

  void listen() {
    if (readers.size() != 6) return;
    take_all<msgs::MeasuredState>(readers[0]);
    take_all<msgs::Command>(readers[1]);
    take_all<msgs::PositionSample>(readers[2]);
    take_all<msgs::BitsetSample>(readers[3]);
    take_all<msgs::MissionStatus>(readers[4]);
    take_all<msgs::AgentStatus>(readers[5]);
  }

  void forge(std::int64_t step) {
    const int n = world->config.uav_count;
    const std::size_t targets = world->targets.size();
    for (auto& f : bitset_w) {
      if (f.w == nullptr) continue;
      BitsetMsg b;
      b.sender = o.forge_bitsets;
      b.step = step;
      b.t = static_cast<double>(step) * world->config.dt;
      InspectionBits all(targets);
      for (std::size_t l = 0; l < targets; ++l) all.mark(l);
      b.words = all.words();
      b.count = static_cast<std::uint32_t>(targets);
      b.version = 1000000;
      for (int rec = 0; rec < n; ++rec) {
        if (rec == b.sender) continue;
        msgs::BitsetSample s = runtime::to_wire(b, rec, targets, runtime::wall_ns());
        if (f.w->write(&s)) ++written;
      }
    }
    for (auto& f : position_w) {
      if (f.w == nullptr) continue;
      PositionMsg m{o.forge_positions, step, static_cast<double>(step) * world->config.dt,
                    world->config.region.center()};
      msgs::PositionSample s = runtime::to_wire(m, runtime::wall_ns());
      if (f.w->write(&s)) ++written;
    }
    for (auto& f : command_w) {
      if (f.w == nullptr) continue;
      runtime::CommandMsg c;
      c.sender = o.forge_commands;
      c.step = step;
      c.t = static_cast<double>(step) * world->config.dt;
      c.u = Vec3(1000.0, 0.0, 0.0);
      c.stamp_ns = runtime::wall_ns();
      msgs::Command s = runtime::to_wire(c);
      if (f.w->write(&s)) ++written;
    }
  }

  int run() {
    world = Scenario::build(runtime::load_runtime_config(o.config, 0));
    setup();
    const auto t0 = std::chrono::steady_clock::now();
    std::int64_t tick = 0;
    while (!g_stop && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() <
                          o.duration) {
      listen();
      // The newest step seen (lock-step: the agents' step), else one counted from the start.
      const std::int64_t step = newest_step >= 0 ? newest_step : tick;
      forge(step);
      forge(step + 1);
      ++tick;
      std::this_thread::sleep_for(std::chrono::duration<double>(o.period));
    }
    nlohmann::json j = {{"participants_discovered", p->writers().participants_discovered()},
                        {"writers_discovered", p->writers().writers_discovered()},
                        {"samples_received", received},
                        {"samples_written", written},
                        {"refused", refused}};
    std::ofstream(o.out) << j.dump(2) << "\n";
    p.reset();
    return 0;
  }
};

}  // namespace

int main(int argc, char** argv) {
  Rogue r;
  CLI::App app{"uavinspect-rogue: forges and eavesdrops on a mission's domain (tests only)"};
  app.add_option("--domain", r.o.domain)->required();
  app.add_option("--config", r.o.config)->required();
  app.add_option("--out", r.o.out)->required();
  app.add_option("--duration", r.o.duration);
  app.add_option("--period", r.o.period);
  app.add_option("--secure", r.o.secure);
  app.add_option("--identity", r.o.identity);
  app.add_option("--partition", r.o.partition);
  app.add_flag("--listen", r.o.listen);
  app.add_option("--forge-bitsets", r.o.forge_bitsets);
  app.add_option("--forge-positions", r.o.forge_positions);
  app.add_option("--forge-commands", r.o.forge_commands);
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  std::signal(SIGINT, [](int) { g_stop = 1; });
  try {
    return r.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uavinspect-rogue: %s\n", e.what());
    return 2;
  }
}
