#pragma once
/// @file discovery_server.hpp Fast DDS's Discovery Server on loopback (docs/runtime.md, "Many
/// processes"): with simple discovery every participant announces itself to, and matches the
/// endpoints of, every other one, which on one 2-core host lost live participants at 50 agent
/// processes (their 3 s leases expired while discovery traffic kept the cores busy). With a
/// server, each participant talks discovery with the server only; data still flows directly
/// between the participants (shared memory, UDP on 127.0.0.1).
#include <memory>
#include <string>

#include "uavinspect/dds/participant.hpp"

namespace uavinspect::runtime {

/// "127.0.0.1:PORT" -> PORT; InputError naming --discovery-server otherwise (only loopback: the
/// runtime's traffic stays on 127.0.0.1 unless a multi-host profile is chosen, and those keep
/// simple discovery).
int discovery_server_port(const std::string& address);

/// Makes `q` a CLIENT of the server at `address` (discovery_server_port()).
void make_discovery_client(eprosima::fastdds::dds::DomainParticipantQos& q,
                           const std::string& address);

/// A Discovery Server participant on `options.domain` with `options.profile`'s transports,
/// listening for its clients on 127.0.0.1:port; removed by the destructor.
class DiscoveryServer {
 public:
  DiscoveryServer(const TransportOptions& options, int port);
  ~DiscoveryServer();
  DiscoveryServer(const DiscoveryServer&) = delete;
  DiscoveryServer& operator=(const DiscoveryServer&) = delete;
  /// "127.0.0.1:PORT", what the clients are given.
  [[nodiscard]] const std::string& address() const { return address_; }

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::string address_;
};

}  // namespace uavinspect::runtime
