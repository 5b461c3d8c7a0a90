#include "uavinspect/dds/participant.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "fleet_documents.hpp"
#include "uavinspect/dds/content_filter.hpp"
#include "uavinspect/dds/discovery_server.hpp"
#include "uavinspect/dds/security.hpp"
#include "uavinspect/transport/messages.hpp"
#include "uavinspect/transport/team_timeouts.hpp"
#include "uavinspect_msgsPubSubTypes.h"

namespace uavinspect::runtime {

void register_type_objects();  // type_objects.cpp

namespace dds = eprosima::fastdds::dds;
void add_security(dds::DomainParticipantQos& q, const TransportOptions& o);  // secure_qos.cpp
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

using eprosima::fastrtps::Duration_t;

double seconds_of(const Duration_t& d) {
  return static_cast<double>(d.seconds) + 1e-9 * static_cast<double>(d.nanosec);
}

/// Raises a writer's or a reader's liveliness to the team's (team_lease); a writer also asserts
/// every fifth of the new lease (the shipped ratio, 200 ms of 1 s) when that is longer.
void raise_liveliness(dds::LivelinessQosPolicy& l, int team, bool writer) {
  if (l.lease_duration == eprosima::fastrtps::c_TimeInfinite) return;
  const double lease = seconds_of(l.lease_duration);
  const double raised = team_lease(lease, team);
  if (raised <= lease) return;
  l.lease_duration = Duration_t(raised);
  if (writer && l.announcement_period != eprosima::fastrtps::c_TimeInfinite &&
      seconds_of(l.announcement_period) < raised / 5.0) {
    l.announcement_period = Duration_t(raised / 5.0);
  }
}

std::string fmt_mm(double v, bool up) {
  const double r = up ? std::ceil(v * 1000.0) / 1000.0 : std::floor(v * 1000.0) / 1000.0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", r);
  return buf;
}

}  // namespace

std::vector<std::string> box_parameters(const Box& b) {
  return {fmt_mm(b.lo.x(), false), fmt_mm(b.hi.x(), true),  fmt_mm(b.lo.y(), false),
          fmt_mm(b.hi.y(), true),  fmt_mm(b.lo.z(), false), fmt_mm(b.hi.z(), true)};
}

std::vector<std::string> region_parameters(const PositionRegion& region) {
  std::vector<std::string> p = box_parameters(region.box);
  for (const FilterBall& b : region.balls) {
    // A centre rounded to 1 mm moves by at most sqrt(3) * 0.5 mm: the radius grows by 2 mm.
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.3f %.3f %.3f %s", b.centre.x(), b.centre.y(), b.centre.z(),
                  fmt_mm(b.radius + 0.002, true).c_str());
    p.emplace_back(buf);
  }
  return p;
}

void check_domain(int domain) {
  if (domain < 0 || domain > kMaxDomain) {
    throw InputError("--domain: value '" + std::to_string(domain) +
                     "': expected an integer in [0, " + std::to_string(kMaxDomain) + "]");
  }
}

void load_qos(const TransportOptions& o) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  // Fast DDS's own default file (FASTRTPS_DEFAULT_PROFILES_FILE or ./DEFAULT_FASTRTPS_PROFILES.xml)
  // first, so that reading the default QoS afterwards sees the XML profiles at all.
  factory->load_profiles();
  if (o.qos_file.empty()) {
    const std::string xml = embedded_qos_xml();
    if (factory->load_XML_profiles_string(xml.c_str(), xml.size()) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("the compiled-in QoS profiles (config/qos.xml) did not load");
    }
  } else if (factory->load_XML_profiles_file(o.qos_file) != ReturnCode_t::RETCODE_OK) {
    throw InputError("--qos: value '" + o.qos_file +
                     "': expected a readable Fast DDS XML profile file");
  }
  dds::DomainParticipantQos q;
  if (factory->get_participant_qos_from_profile(o.profile, q) != ReturnCode_t::RETCODE_OK) {
    throw InputError("--profile: value '" + o.profile +
                     "': expected a participant profile of the QoS file (uavinspect_loopback, "
                     "uavinspect_loopback_udp, uavinspect_multihost or uavinspect_multihost_udp in "
                     "config/qos.xml)");
  }
}

namespace {

std::atomic<std::int64_t> g_datagrams{0}, g_dropped{0};
std::atomic<bool> g_loss_armed{false};

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Fast DDS's test UDP transport as the participant's only one, dropping `loss` of the datagrams
/// (a seeded hash of the datagram's number, so no lock is needed in the sending threads).
void inject_loss(dds::DomainParticipantQos& q, const TransportOptions& o, std::uint32_t peers) {
  auto t = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
  t->maxInitialPeersRange = peers;
  if (o.profile == "uavinspect_loopback") t->interfaceWhiteList.push_back("127.0.0.1");
  const std::uint64_t threshold =
      o.inject_loss >= 1.0 ? ~0ULL : static_cast<std::uint64_t>(o.inject_loss * 0x1.0p64);
  const std::uint64_t seed = o.inject_seed;
  t->messages_filter_ = [threshold, seed](eprosima::fastrtps::rtps::CDRMessage_t&) {
    if (!g_loss_armed.load(std::memory_order_relaxed)) return false;
    const auto n = static_cast<std::uint64_t>(g_datagrams.fetch_add(1));
    const bool drop = splitmix64(seed * 0x100000001b3ULL + n) < threshold;
    if (drop) g_dropped.fetch_add(1);
    return drop;
  };
  q.transport().use_builtin_transports = false;
  q.transport().user_transports.clear();
  q.transport().user_transports.push_back(t);
  // Fast DDS 2.9's test transport builds its UDPv4 base from a default descriptor, so the
  // maxInitialPeersRange set above is not used: a port-less initial peer is probed for
  // participant ids 0..3 only, and two participants with ids >= 4 never found each other (the
  // 20 % loss test waited the world's 120 s start-up timeout for an agent every run). So the
  // initial peers are listed with their metatraffic ports, one per participant id.
  auto& peers_list = q.wire_protocol().builtin.initialPeersList;
  std::vector<eprosima::fastrtps::rtps::Locator_t> hosts(peers_list.begin(), peers_list.end());
  peers_list.clear();
  for (auto host : hosts) {
    if (host.port != 0) {
      peers_list.push_back(host);
      continue;
    }
    for (std::uint32_t id = 0; id < peers; ++id) {  // RTPS: 7400 + 250 d + 10 + 2 id
      host.port = 7400 + 250 * static_cast<std::uint32_t>(o.domain) + 10 + 2 * id;
      peers_list.push_back(host);
    }
  }
}

}  // namespace

namespace {

// Binds a UDP socket to addr:port (0: any free port) and releases it: the port it got, or -1.
int bind_udp(std::uint32_t addr, int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(addr);
  socklen_t len = sizeof a;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  ::close(fd);
  return ok ? ntohs(a.sin_port) : -1;
}

bool port_bindable(std::uint32_t addr, int port) { return bind_udp(addr, port) >= 0; }

}  // namespace

int free_loopback_port() {
  const int port = bind_udp(INADDR_LOOPBACK, 0);
  if (port <= 0) throw std::runtime_error("no free UDP port on 127.0.0.1 for the Discovery Server");
  return port;
}

InjectedLoss injected_loss() { return {g_datagrams.load(), g_dropped.load()}; }

void arm_injected_loss() { g_loss_armed.store(true); }

namespace {
/// The participant lease raised for the team (team_participant_lease), and every participant of
/// a run on one host within the initial-peer probe range; returns that range.
std::uint32_t fit_to_team(dds::DomainParticipantQos& q, const TransportOptions& o) {
  auto& discovery = q.wire_protocol().builtin.discovery_config;
  if (o.team_size > 0 && discovery.leaseDuration != eprosima::fastrtps::c_TimeInfinite &&
      seconds_of(discovery.leaseDuration) < team_participant_lease(o.team_size)) {
    discovery.leaseDuration = Duration_t(team_participant_lease(o.team_size));
  }
  const auto wanted = static_cast<std::uint32_t>(std::max(4, o.expected_participants + 8));
  for (auto& t : q.transport().user_transports) {
    if (auto udp =
            std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      if (udp->maxInitialPeersRange < wanted) {
        auto copy = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
        copy->maxInitialPeersRange = wanted;
        t = copy;
      }
    }
  }
  return wanted;
}
}  // namespace

Participant::Participant(const TransportOptions& o, const std::string& name) {
  check_domain(o.domain);
  register_type_objects();
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos q;
  if (factory->get_participant_qos_from_profile(o.profile, q) != ReturnCode_t::RETCODE_OK) {
    throw InputError("--profile: value '" + o.profile + "': expected a loaded participant profile");
  }
  q.name(name);
  team_size_ = o.team_size;
  const std::uint32_t wanted = fit_to_team(q, o);
  if (o.inject_loss > 0.0) inject_loss(q, o, wanted);
  if (!o.discovery_server.empty()) make_discovery_client(q, o.discovery_server);
  if (!o.secure_dir.empty()) add_security(q, o);  // checks the identity first (InputError)
  if (q.wire_protocol().participant_id < 0) {
    q.wire_protocol().participant_id = participant_id_clear_of_stale_ports(o.domain);
  }
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(o.domain), q, &registry_,
                                             dds::StatusMask::none());
  if (participant_ == nullptr) {
    throw std::runtime_error(
        "could not create the DDS participant on domain " + std::to_string(o.domain) +
        (o.secure_dir.empty() ? "" : " with DDS Security (see Fast DDS's log)"));
  }
  senders_ = std::make_unique<SenderCheck>(registry_, participant_->guid().guidPrefix, o.identity);
  try {
    register_content_filters(participant_);
    const std::vector<std::pair<const char*, dds::TypeSupport>> types = {
        {topic::kState, dds::TypeSupport(new msgs::MeasuredStatePubSubType())},
        {topic::kCommand, dds::TypeSupport(new msgs::CommandPubSubType())},
        {topic::kPosition, dds::TypeSupport(new msgs::PositionSamplePubSubType())},
        {topic::kBitset, dds::TypeSupport(new msgs::BitsetSamplePubSubType())},
        {topic::kPositionQuery, dds::TypeSupport(new msgs::PositionQueryPubSubType())},
        {topic::kPositionReply, dds::TypeSupport(new msgs::PositionReplyPubSubType())},
        {topic::kClock, dds::TypeSupport(new msgs::ClockPubSubType())},
        {topic::kStatus, dds::TypeSupport(new msgs::MissionStatusPubSubType())},
        {topic::kAgent, dds::TypeSupport(new msgs::AgentStatusPubSubType())},
        {topic::kHeartbeat, dds::TypeSupport(new msgs::HeartbeatPubSubType())},
        {topic::kTruth, dds::TypeSupport(new msgs::GroundTruthPubSubType())},
    };
    for (const auto& [topic_name, type] : types) {
      if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error(std::string("could not register the type of ") + topic_name);
      }
      dds::Topic* t =
          participant_->create_topic(topic_name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
      if (t == nullptr)
        throw std::runtime_error(std::string("could not create topic ") + topic_name);
      topics_.emplace_back(topic_name, t);
    }
    // The identity's partitions (security.hpp): its writers in its own, its readers in those of
    // the identities it listens to. Under --secure its permissions allow no others.
    const Grant grant = grant_of(o.identity);
    dds::PublisherQos pq = dds::PUBLISHER_QOS_DEFAULT;
    for (const auto& part : grant.write_partitions) pq.partition().push_back(part.c_str());
    dds::SubscriberQos sq = dds::SUBSCRIBER_QOS_DEFAULT;
    for (const auto& part : grant.read_partitions) sq.partition().push_back(part.c_str());
    publisher_ = participant_->create_publisher(pq);
    if (publisher_ == nullptr) throw std::runtime_error("could not create the publisher");
    subscriber_ = participant_->create_subscriber(sq);
    if (subscriber_ == nullptr) throw std::runtime_error("could not create the subscriber");
  } catch (...) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    participant_ = nullptr;
    throw;
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* Participant::topic(const char* name) {
  for (auto& [n, t] : topics_) {
    if (n == name) return t;
  }
  throw std::runtime_error(std::string("unknown topic ") + name);
}

dds::ContentFilteredTopic* Participant::filtered(const std::string& name, dds::Topic* base,
                                                 const std::string& expression,
                                                 const std::vector<std::string>& parameters) {
  dds::ContentFilteredTopic* t =
      participant_->create_contentfilteredtopic(name, base, expression, parameters, kFilterClass);
  if (t == nullptr) {
    throw std::runtime_error("could not create the content-filtered topic " + name + " (" +
                             expression + ")");
  }
  return t;
}

dds::DataWriter* Participant::writer(dds::Topic* t, const std::string& profile,
                                     dds::DataWriterListener* listener,
                                     std::size_t reader_filters) {
  dds::DataWriterQos q;
  if (publisher_->get_datawriter_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("the QoS file has no data_writer profile " + profile);
  }
  raise_liveliness(q.liveliness(), team_size_, true);
  if (reader_filters > 32) {
    q.writer_resource_limits().reader_filters_allocation =
        eprosima::fastrtps::ResourceLimitedContainerConfig(0, reader_filters, 1);
  }
  {
    const auto& tm = q.reliable_writer_qos().times;
    spdlog::debug(
        "qos {}: reliability {} durability {} depth {} hb-period {}.{:09} s nack-response {}.{:09} "
        "s",
        profile, static_cast<int>(q.reliability().kind), static_cast<int>(q.durability().kind),
        q.history().depth, tm.heartbeatPeriod.seconds, tm.heartbeatPeriod.nanosec,
        tm.nackResponseDelay.seconds, tm.nackResponseDelay.nanosec);
  }
  dds::DataWriter* w = publisher_->create_datawriter(t, q, listener, dds::StatusMask::all());
  if (w == nullptr) throw std::runtime_error("could not create the writer of " + t->get_name());
  return w;
}

dds::DataReader* Participant::reader(dds::TopicDescription* t, const std::string& profile,
                                     dds::DataReaderListener* listener) {
  dds::DataReaderQos q;
  if (subscriber_->get_datareader_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("the QoS file has no data_reader profile " + profile);
  }
  raise_liveliness(q.liveliness(), team_size_, false);
  {
    const auto& tm = q.reliable_reader_qos().times;
    spdlog::debug("qos {}: reliability {} history {} depth {} hb-response {}.{:09} s", profile,
                  static_cast<int>(q.reliability().kind), static_cast<int>(q.history().kind),
                  q.history().depth, tm.heartbeatResponseDelay.seconds,
                  tm.heartbeatResponseDelay.nanosec);
  }
  dds::DataReader* r = subscriber_->create_datareader(t, q, listener, dds::StatusMask::all());
  if (r == nullptr) throw std::runtime_error("could not create the reader of " + t->get_name());
  return r;
}

double team_lease(double lease, int team) {
  if (team <= 0 || !std::isfinite(lease)) return lease;
  return std::max(lease, team_silence_timeout(team));
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return std::string(buf).substr(0, 64);
}

ScenarioConfig load_runtime_config(const std::string& file, int agents) {
  ScenarioConfig c = load_config(file);
  if (agents > 0) {
    if (agents > kMaxUavs) {
      throw InputError("--agents: value '" + std::to_string(agents) +
                       "': expected an integer in [1, " + std::to_string(kMaxUavs) + "]");
    }
    if (!c.start.random) {
      if (static_cast<std::size_t>(agents) > c.start.positions.size()) {
        throw InputError("--agents: value '" + std::to_string(agents) + "': expected at most " +
                         std::to_string(c.start.positions.size()) + " (the start positions in " +
                         file + "; give more in uavs.start or use uavs.start.random)");
      }
      c.start.positions.resize(static_cast<std::size_t>(agents));
    }
    c.uav_count = agents;
  }
  if (c.uav_count > kMaxUavs) {
    throw InputError(file + ": uavs.count: value '" + std::to_string(c.uav_count) +
                     "': expected at most " + std::to_string(kMaxUavs) +
                     " (the runtime's MAX_UAVS)");
  }
  return c;
}

void check_runtime_limits(const Scenario& world) {
  const std::size_t words = (world.targets.size() + 63) / 64;
  if (words > kMaxBitsetWords) {
    throw InputError(world.config.source + ": object: value '" +
                     std::to_string(world.targets.size()) + " targets': expected at most " +
                     std::to_string(kMaxBitsetWords * 64) +
                     " targets (the bitset topic carries at most " +
                     std::to_string(kMaxBitsetWords) + " 64-bit words)");
  }
}

std::shared_ptr<const Scenario> load_runtime_scenario(
    const std::string& file, int agents, TransportOptions& transport,
    const std::function<void(const ScenarioConfig&)>& check) {
  const ScenarioConfig cfg = load_runtime_config(file, agents);
  if (check) check(cfg);
  auto scenario = Scenario::build(cfg);
  check_runtime_limits(*scenario);
  transport.expected_participants = cfg.uav_count + 2;
  transport.team_size = cfg.uav_count;
  load_qos(transport);
  return scenario;
}

std::vector<std::string> shared_memory_files(int domain) {
  // Fast DDS names a shared-memory port after its RTPS port number, one of the domain's 250.
  std::vector<std::string> out;
  const int lo = 7400 + 250 * domain, hi = lo + 250;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string name = e.path().filename().string();
    for (const char* prefix : {"fastrtps_port", "sem.fastrtps_port"}) {
      const std::string p = prefix;
      if (name.rfind(p, 0) != 0) continue;
      int port = 0;
      const char* first = name.c_str() + p.size();
      const auto r = std::from_chars(first, name.c_str() + name.size(), port);
      if (r.ec == std::errc() && port >= lo && port < hi) out.push_back(e.path().string());
    }
  }
  return out;
}

int participant_id_clear_of_stale_ports(int domain) {
  // Fast DDS takes the first participant id whose UDP ports are free. A participant killed with
  // SIGKILL leaves its shared-memory port files behind while its UDP ports are free again; a new
  // participant with that id opens the same shared-memory ports, which its peers still hold open
  // from before, and it receives nothing from them (seen with a restarted agent). So skip ids
  // whose port files exist but whose UDP ports are free; -1 (Fast DDS's own choice) when the
  // first free id has no such files, as always in a run without a crash.
  const auto shm = [domain](int p, int offset) {
    return std::filesystem::exists("/dev/shm/fastrtps_port" +
                                   std::to_string(7400 + 250 * domain + offset + 2 * p));
  };
  bool skipped = false;
  for (int p = 0; p < 120; ++p) {
    const int meta = 7400 + 250 * domain + 10 + 2 * p;
    if (!port_bindable(INADDR_LOOPBACK, meta) || !port_bindable(INADDR_ANY, meta)) continue;
    if (shm(p, 10) || shm(p, 11)) {
      skipped = true;
      continue;
    }
    return skipped ? p : -1;
  }
  return -1;
}

bool domain_free_locally(int domain) {
  // RTPS default port mapping: metatraffic unicast = 7400 + 250 d + 10 + 2 p (participant id p).
  for (int p = 0; p < 4; ++p) {
    const int port = 7400 + 250 * domain + 10 + 2 * p;
    if (!port_bindable(INADDR_LOOPBACK, port) || !port_bindable(INADDR_ANY, port)) return false;
  }
  return true;
}

int pick_free_domain(std::uint64_t seed) {
  const int start = 1 + static_cast<int>(seed % static_cast<std::uint64_t>(kMaxDomain));
  for (int i = 0; i < kMaxDomain; ++i) {
    const int d = 1 + (start - 1 + i) % kMaxDomain;
    if (domain_free_locally(d)) return d;
  }
  throw std::runtime_error("no free DDS domain on this host (probed 1.." +
                           std::to_string(kMaxDomain) + ")");
}

}  // namespace uavinspect::runtime
