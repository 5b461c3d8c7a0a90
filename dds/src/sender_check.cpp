#include "uavinspect/dds/sender_check.hpp"

#include <spdlog/spdlog.h>

#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <sstream>

#include "uavinspect/dds/security.hpp"

namespace uavinspect::runtime {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;

void WriterRegistry::on_participant_discovery(
    eprosima::fastdds::dds::DomainParticipant*,
    eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
    ++participants_;
  }
}

void WriterRegistry::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                            WriterDiscoveryInfo&& info) {
  const bool remote =
      participant == nullptr || info.info.guid().guidPrefix != participant->guid().guidPrefix;
  if (remote && info.status == WriterDiscoveryInfo::DISCOVERED_WRITER) ++writers_;
  try {
    // A removed writer's entry stays: its samples can still be in a reader's history when its
    // participant is dropped (a lease expired under load), and they came through the partitions
    // it had. At 100 agent processes the world dropped an agent's only hello so, as from a
    // "(writer not discovered)". A GUID is never reused, and a new participant's writers are
    // discovered afresh; the map grows by the writers a run sees (7 per agent incarnation).
    if (info.status == WriterDiscoveryInfo::REMOVED_WRITER) return;
    const InstanceHandle_t h(info.info.guid());
    std::lock_guard<std::mutex> lock(m_);
    partitions_[h] = info.info.m_qos.m_partition.names();
  } catch (...) {
    // Never throw out of a listener; a writer not recorded has its samples dropped and counted.
  }
}

void WriterRegistry::onParticipantAuthentication(
    eprosima::fastdds::dds::DomainParticipant*,
    eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  if (info.status !=
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) {
    return;
  }
  ++unauthorized_;
  try {
    std::ostringstream guid;
    guid << info.guid.guidPrefix;
    spdlog::warn(
        "participant {} failed DDS Security authentication (a certificate of another CA, "
        "expired, or not allowed by the permissions): ignored",
        guid.str());
  } catch (...) {
  }
}

std::optional<std::vector<std::string>> WriterRegistry::partitions(
    const InstanceHandle_t& writer) const {
  std::lock_guard<std::mutex> lock(m_);
  const auto it = partitions_.find(writer);
  if (it == partitions_.end()) return std::nullopt;
  return it->second;
}

bool same_participant(const InstanceHandle_t& a, const InstanceHandle_t& b) {
  return std::memcmp(a.value, b.value, 12) == 0;
}

SenderCheck::SenderCheck(const WriterRegistry& registry,
                         const eprosima::fastrtps::rtps::GuidPrefix_t& own,
                         const std::string& own_identity)
    : registry_(registry), own_(own), own_speaker_(identity_speaker(own_identity)) {}

bool SenderCheck::accept(const char* topic, int claimed, const InstanceHandle_t& writer) {
  if (std::memcmp(writer.value, own_.value, 12) == 0) {
    if (own_speaker_ == claimed) return true;
    count(topic, claimed, "(this participant)");
    return false;
  }
  const auto parts = registry_.partitions(writer);
  if (!parts) {
    count(topic, claimed, "(writer not discovered)");
    return false;
  }
  if (parts->size() == 1 && identity_speaker(parts->front()) == claimed) return true;
  std::string joined;
  for (const auto& p : *parts) joined += (joined.empty() ? "" : ",") + p;
  count(topic, claimed, joined);
  return false;
}

void SenderCheck::count(const char* topic, int claimed, const std::string& why) {
  ++counts_[{topic, claimed, why}];
  ++total_;
  if (total_ == 1 || (total_ & (total_ - 1)) == 0) {  // the first, then at powers of two
    spdlog::warn(
        "dropped a {} sample claiming sender {} from a writer of partition '{}' ({} such "
        "samples so far)",
        topic, claimed, why, total_);
  }
}

std::vector<SenderMismatch> SenderCheck::mismatches() const {
  std::vector<SenderMismatch> out;
  for (const auto& [key, n] : counts_) {
    out.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), n});
  }
  return out;
}

}  // namespace uavinspect::runtime

namespace uavinspect::runtime {

nlohmann::json SenderCheck::to_json() const {
  nlohmann::json out = nlohmann::json::array();
  for (const SenderMismatch& m : mismatches()) {
    out.push_back({{"topic", m.topic},
                   {"sender", m.claimed},
                   {"partition", m.partition},
                   {"count", m.count}});
  }
  return out;
}

}  // namespace uavinspect::runtime
