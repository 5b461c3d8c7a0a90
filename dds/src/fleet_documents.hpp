#pragma once
// What each identity of the fleet may do, once (security.cpp): the partitions its writers and
// readers use (the participant's publisher and subscriber QoS) and the topics it may publish
// and subscribe (its permissions document). Internal to dds/.
#include <string>
#include <vector>

namespace uavinspect::runtime {

struct Grant {
  std::vector<std::string> publish, subscribe;  ///< topic names
  std::vector<std::string> write_partitions, read_partitions;
};
/// The grant of `identity` ("uav-<i>", "world", "launcher"); an unknown identity may do nothing.
Grant grant_of(const std::string& identity);

/// The signed documents' text (docs/security.md). Validity as "YYYY-MM-DDTHH:MM:SS" (UTC).
std::string governance_xml();
std::string permissions_xml(const std::string& identity, const std::string& subject,
                            const std::string& not_before, const std::string& not_after);

}  // namespace uavinspect::runtime
