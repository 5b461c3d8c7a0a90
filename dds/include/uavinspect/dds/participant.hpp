#pragma once
/// @file dds.hpp The thin Fast DDS layer every runtime process shares: QoS profiles
/// (config/qos.xml, compiled in), a participant with the project's topics, entity creation that
/// checks every step, and Application-like teardown. docs/topics.md lists the topics and QoS.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

// The core (Eigen) first: Fast DDS 2.9's ReturnCode_t comparison templates make Eigen's
// internal enum comparisons ambiguous when they are declared before Eigen.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "uavinspect/dds/sender_check.hpp"
#include "uavinspect/geometry/box.hpp"
#include "uavinspect/scenario/scenario.hpp"
#include "uavinspect/transport/messages.hpp"

namespace uavinspect::runtime {

namespace topic {
inline constexpr const char* kState = "uavinspect/state";
inline constexpr const char* kCommand = "uavinspect/command";
inline constexpr const char* kPosition = "uavinspect/position";
inline constexpr const char* kBitset = "uavinspect/bitset";
inline constexpr const char* kPositionQuery = "uavinspect/position_query";
inline constexpr const char* kPositionReply = "uavinspect/position_reply";
inline constexpr const char* kClock = "uavinspect/clock";
inline constexpr const char* kStatus = "uavinspect/status";
inline constexpr const char* kAgent = "uavinspect/agent";
inline constexpr const char* kHeartbeat = "uavinspect/heartbeat";
inline constexpr const char* kTruth = "uavinspect/truth";
}  // namespace topic

/// The position reader's content filter (docs/topics.md): an axis-aligned box on the fields
/// px, py, pz with parameters %0..%5 = x_lo, x_hi, y_lo, y_hi, z_lo, z_hi; the project's filter
/// class (content_filter.hpp) also takes balls "x y z r" as parameters %6 on, of which a
/// position must then lie in one (the flower rule's region).
inline constexpr const char* kPositionFilter =
    "px >= %0 AND px <= %1 AND py >= %2 AND py <= %3 AND pz >= %4 AND pz <= %5";
/// The box as filter parameters, rounded outwards to 1 mm so the box in force contains `box`.
std::vector<std::string> box_parameters(const Box& box);
/// The region as filter parameters: box_parameters(), then one "x y z r" per ball, the centre
/// to 1 mm and the radius rounded up by 2 mm more, so the region in force contains `region`.
/// Precondition: at most kMaxRegionBalls balls.
std::vector<std::string> region_parameters(const PositionRegion& region);

/// The compiled-in copy of config/qos.xml.
const char* embedded_qos_xml();

/// Highest DDS domain id whose ports fit the default port mapping (7400 + 250 d + ...).
inline constexpr int kMaxDomain = 232;

struct TransportOptions {
  int domain = 0;                               ///< 0..kMaxDomain
  std::string qos_file;                         ///< empty: the compiled-in config/qos.xml
  std::string profile = "uavinspect_loopback";  ///< participant profile name
  int expected_participants = 8;  ///< participants on one host; maxInitialPeersRange >= this + 8
  /// The team's size N (0: unknown). Every writer's liveliness lease is raised to at least
  /// team_silence_timeout(N) (asserted every fifth of it), every reader's requested lease alike,
  /// and the participant lease to at least team_participant_lease(N) (team_timeouts.hpp); up to
  /// 20 agents the profiles' own values stand. Every process of a run knows N from the config, so
  /// readers and writers agree (a reader requests at least what a writer offers).
  int team_size = 0;
  /// Test only (--inject-loss): drop this fraction of the datagrams the participant sends, with
  /// Fast DDS's test UDP transport in place of every other one (no shared memory, so everything
  /// goes through it), from arm_injected_loss() on (the mission's start). 0: off.
  double inject_loss = 0.0;
  std::uint64_t inject_seed = 1;
  /// "uav-<i>", "world" or "launcher" (security.hpp): the partition this process writes into and
  /// the partitions it reads; with secure_dir also its certificate. Empty: no partitions (tests).
  std::string identity;
  /// Empty: unsecured. Else the fleet directory (keys_init()) whose `identity` this process uses
  /// with DDS Security (authentication, encryption, access control; docs/security.md).
  std::string secure_dir;
  /// Empty: the profile's discovery (simple discovery on the loopback profiles). Else
  /// "127.0.0.1:PORT": discover every other participant through the Discovery Server there, as
  /// its CLIENT (--discovery-server; the launcher's --discovery server starts one,
  /// discovery_server.hpp).
  std::string discovery_server;
};

/// What the test transport of --inject-loss did in this process so far (since it was armed).
struct InjectedLoss {
  std::int64_t datagrams = 0;  ///< datagrams handed to it
  std::int64_t dropped = 0;
};
InjectedLoss injected_loss();
/// Starts dropping: the world calls it when it starts the clock, an agent at its first state.
/// Discovery under Fast DDS's test transport's loss took the whole 120 s start-up timeout on the
/// loopback profile and once left an agent that never matched the world; discovery under loss
/// is measured on the multi-host path instead (scripts/netloss: nftables from the first packet).
void arm_injected_loss();

/// Loads Fast DDS's own default profile file first (DomainParticipantFactory::load_profiles(),
/// so an environment's FASTRTPS_DEFAULT_PROFILES_FILE is honoured), then the project's profiles.
/// Throws InputError when the file cannot be loaded or the profile is unknown.
void load_qos(const TransportOptions& options);

/// Checks a --domain value; throws InputError naming the flag otherwise.
void check_domain(int domain);

/// A participant with every project type registered and every project topic created. Each
/// creation is checked (std::runtime_error naming the entity otherwise). The destructor tears
/// down in order: delete_contained_entities() then delete_participant().
class Participant {
 public:
  Participant(const TransportOptions& options, const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() { return participant_; }
  eprosima::fastdds::dds::Topic* topic(const char* name);
  /// A content-filtered topic over `base` with `expression` and `parameters`.
  eprosima::fastdds::dds::ContentFilteredTopic* filtered(
      const std::string& name, eprosima::fastdds::dds::Topic* base, const std::string& expression,
      const std::vector<std::string>& parameters);
  /// A data writer with the XML profile `profile`; `reader_filters` raises the number of
  /// content-filtered readers the writer can filter for (Fast DDS's default is 32).
  eprosima::fastdds::dds::DataWriter* writer(
      eprosima::fastdds::dds::Topic* t, const std::string& profile,
      eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
      std::size_t reader_filters = 32);
  eprosima::fastdds::dds::DataReader* reader(
      eprosima::fastdds::dds::TopicDescription* t, const std::string& profile,
      eprosima::fastdds::dds::DataReaderListener* listener = nullptr);
  /// The check of every sample's sender against the identity of its writer (sender_check.hpp).
  SenderCheck& senders() { return *senders_; }
  [[nodiscard]] const SenderCheck& senders() const { return *senders_; }
  [[nodiscard]] const WriterRegistry& writers() const { return registry_; }

 private:
  int team_size_ = 0;
  WriterRegistry registry_;  // the participant's listener: outlives the participant
  std::unique_ptr<SenderCheck> senders_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::vector<std::pair<std::string, eprosima::fastdds::dds::Topic*>> topics_;
};

/// A liveliness lease `lease` [s] of a profile raised for a team of `team` agents: at least
/// team_silence_timeout(team); an infinite lease (or team 0) stays as it is.
double team_lease(double lease, int team);

/// Wall clock [ns since the Unix epoch] for message stamps (never used for control).
std::int64_t wall_ns();
/// This host's name (for AgentStatus).
std::string host_name();

/// Loads a scenario for the runtime: load_config(), then `agents` (> 0) overrides uavs.count
/// (with explicit starts, the first `agents` of them; more than listed is an InputError naming
/// --agents). Also rejects what the wire format cannot carry (more than kMaxUavs UAVs).
ScenarioConfig load_runtime_config(const std::string& file, int agents);
/// Throws InputError when the world's targets do not fit one bitset sample
/// (kMaxBitsetWords 64-bit words).
void check_runtime_limits(const Scenario& world);
/// What every runtime process does first: load_runtime_config(), then `check` on the config
/// (e.g. an agent's id against uavs.count), the scenario, check_runtime_limits(), the transport's
/// participant count for the team, and load_qos(). Throws InputError.
std::shared_ptr<const Scenario> load_runtime_scenario(
    const std::string& file, int agents, TransportOptions& transport,
    const std::function<void(const ScenarioConfig&)>& check = {});

/// The shared-memory files of `domain` in /dev/shm (fastrtps_portP and sem.fastrtps_portP_mutex
/// for the domain's RTPS ports P): what a participant killed with SIGKILL leaves behind, and
/// `fastdds shm clean` does not always remove.
std::vector<std::string> shared_memory_files(int domain);
/// The participant id a new participant of `domain` takes: -1 (Fast DDS's own choice) unless the
/// first id with free UDP ports has stale shared-memory port files, then the first id without.
int participant_id_clear_of_stale_ports(int domain);

/// A free UDP port on 127.0.0.1 (bound and released: another process could take it in between,
/// and whoever binds it next then fails with a clear error); for the Discovery Server.
int free_loopback_port();
/// True when no participant of `domain` with participant id 0..3 is bound on this host (probed
/// by binding its UDP metatraffic unicast ports on 127.0.0.1 and on every address).
bool domain_free_locally(int domain);
/// A domain for a new run: starting at 1 + seed % kMaxDomain, the first one that looks free.
/// Throws std::runtime_error when none does.
int pick_free_domain(std::uint64_t seed);

}  // namespace uavinspect::runtime
