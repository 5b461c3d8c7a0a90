#pragma once
/// @file sender_check.hpp Binds a sample's `sender` field to the identity it came through
/// (docs/security.md, "Identity bound to the id"). Every process writes into the partition of its
/// identity (uav-<i>, world); under --secure its permissions allow it no other, so a sample is
/// accepted only when its writer's partition names the sender it claims. Unsecured the same check
/// catches a buggy or misconfigured process, not an attacker (who can pick any partition).
#include <fastdds/rtps/common/InstanceHandle.h>

#include <atomic>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace uavinspect::runtime {

/// The participant's listener: records the partitions of every remote writer from discovery.
/// Fast DDS calls on_publisher_discovery before it matches the writer with any local reader, so
/// the partitions are known before the writer's first sample can arrive; a removed writer's stay
/// known (its samples can outlive it in a reader's history). Logs participants that fail
/// authentication. Never throws.
class WriterRegistry : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void onParticipantAuthentication(
      eprosima::fastdds::dds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
  /// The partitions of remote writer `writer` (also after it was removed); nullopt for a writer
  /// never discovered.
  [[nodiscard]] std::optional<std::vector<std::string>> partitions(
      const eprosima::fastrtps::rtps::InstanceHandle_t& writer) const;
  /// Remote participants that failed authentication (foreign CA, expired certificate, ...).
  [[nodiscard]] std::int64_t unauthorized() const { return unauthorized_.load(); }
  /// Remote participants and writers discovered so far (also those gone again; not this
  /// participant's own writers).
  [[nodiscard]] std::int64_t participants_discovered() const { return participants_.load(); }
  [[nodiscard]] std::int64_t writers_discovered() const { return writers_.load(); }

 private:
  mutable std::mutex m_;
  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, std::vector<std::string>> partitions_;
  std::atomic<std::int64_t> unauthorized_{0}, participants_{0}, writers_{0};
};

/// Samples dropped because the sender they claim is not the identity they came through.
struct SenderMismatch {
  std::string topic;
  int claimed = 0;        ///< the sample's sender field (-1: the world)
  std::string partition;  ///< what the writer's partitions said ("" none, "a,b" several)
  std::int64_t count = 0;
};

class SenderCheck {
 public:
  /// `own` and `own_identity`: this participant (its writers speak for its identity).
  SenderCheck(const WriterRegistry& registry, const eprosima::fastrtps::rtps::GuidPrefix_t& own,
              const std::string& own_identity);
  /// True when a sample of `topic` that claims sender `claimed` (kWorldSender for the world)
  /// came through writer `writer` of the identity that may speak for it: a writer of this
  /// participant when `claimed` is its own identity, or a remote writer whose only partition is
  /// that identity's. Otherwise counts the sample and returns false.
  bool accept(const char* topic, int claimed,
              const eprosima::fastrtps::rtps::InstanceHandle_t& writer);
  /// Counts a sample dropped for another reason of origin (`why` stands for the partition).
  void count(const char* topic, int claimed, const std::string& why);
  [[nodiscard]] std::int64_t total() const { return total_; }
  [[nodiscard]] std::vector<SenderMismatch> mismatches() const;
  /// For runtime.json and the agents' --stats: [{topic, sender, partition, count}, ...].
  [[nodiscard]] nlohmann::json to_json() const;

 private:
  const WriterRegistry& registry_;
  eprosima::fastrtps::rtps::GuidPrefix_t own_;
  std::optional<int> own_speaker_;
  std::map<std::tuple<std::string, int, std::string>, std::int64_t> counts_;
  std::int64_t total_ = 0;
};

/// True when two writers belong to one participant (the same GUID prefix).
bool same_participant(const eprosima::fastrtps::rtps::InstanceHandle_t& a,
                      const eprosima::fastrtps::rtps::InstanceHandle_t& b);

}  // namespace uavinspect::runtime
