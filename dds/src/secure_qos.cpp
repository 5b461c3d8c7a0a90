// --secure DIR: Fast DDS's builtin DDS Security plugins on the participant (docs/security.md).
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "uavinspect/base/types.hpp"
#include "uavinspect/dds/participant.hpp"
#include "uavinspect/dds/security.hpp"

namespace uavinspect::runtime {

namespace dds = eprosima::fastdds::dds;

void add_security(dds::DomainParticipantQos& q, const TransportOptions& o) {
  if (o.identity.empty()) {
    throw InputError("--secure: value '" + o.secure_dir +
                     "': expected a process with an identity (uav-<i>, world, launcher)");
  }
  const std::filesystem::path dir = std::filesystem::absolute(o.secure_dir);
  check_identity(dir, o.identity);
  const IdentityFiles f = identity_files(dir, o.identity);
  // The files stay where keys_init() wrote them: Fast DDS reads them in place.
  const auto uri = [](const std::filesystem::path& p) { return "file://" + p.string(); };
  auto& props = q.properties().properties();
  const std::pair<const char*, std::string> set[] = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [name, value] : set) props.emplace_back(name, value);
}

}  // namespace uavinspect::runtime
