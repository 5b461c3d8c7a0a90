#include "uavinspect/dds/discovery_server.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <charconv>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <memory>
#include <stdexcept>

#include "uavinspect/base/types.hpp"

namespace uavinspect::runtime {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kLoopback = "127.0.0.1";
// [bytes] the server's UDP socket buffers (config/qos.xml gives the clients the same); the kernel
// caps them at net.core.rmem_max / wmem_max.
constexpr std::uint32_t kUdpBufferBytes = 4U << 20;

rtps::Locator_t loopback_locator(int port) {
  rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(l, kLoopback);
  l.port = static_cast<std::uint32_t>(port);
  return l;
}

// The server's GUID prefix: Fast DDS's default one of server 0 (`fastdds discovery -i 0`). One
// server per run, on the run's own domain and port, so runs side by side do not meet.
rtps::GuidPrefix_t server_prefix() {
  rtps::GuidPrefix_t prefix;
  if (!eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, prefix)) {
    throw std::runtime_error("Fast DDS has no default Discovery Server GUID prefix");
  }
  return prefix;
}

}  // namespace

int discovery_server_port(const std::string& address) {
  const std::string want = std::string(kLoopback) + ":";
  const std::string expected =
      "': expected 127.0.0.1:PORT with PORT in 1..65535 (the Discovery Server listens on "
      "loopback only)";
  if (address.rfind(want, 0) != 0) {
    throw InputError("--discovery-server: value '" + address + expected);
  }
  int port = 0;
  const char* first = address.c_str() + want.size();
  const char* last = address.c_str() + address.size();
  const auto r = std::from_chars(first, last, port);
  if (r.ec != std::errc() || r.ptr != last || port < 1 || port > 65535) {
    throw InputError("--discovery-server: value '" + address + expected);
  }
  return port;
}

void make_discovery_client(dds::DomainParticipantQos& q, const std::string& address) {
  const int port = discovery_server_port(address);
  auto& discovery = q.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
  eprosima::fastdds::rtps::RemoteServerAttributes server;
  server.guidPrefix = server_prefix();
  server.metatrafficUnicastLocatorList.push_back(loopback_locator(port));
  discovery.m_DiscoveryServers.clear();
  discovery.m_DiscoveryServers.push_back(server);
}

DiscoveryServer::DiscoveryServer(const TransportOptions& o, int port)
    : address_(std::string(kLoopback) + ":" + std::to_string(port)) {
  check_domain(o.domain);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos q;
  if (factory->get_participant_qos_from_profile(o.profile, q) != ReturnCode_t::RETCODE_OK) {
    throw InputError("--profile: value '" + o.profile + "': expected a loaded participant profile");
  }
  q.name("uavinspect-discovery-server");
  q.wire_protocol().prefix = server_prefix();
  auto& builtin = q.wire_protocol().builtin;
  builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::SERVER;
  builtin.discovery_config.m_DiscoveryServers.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(loopback_locator(port));
  builtin.initialPeersList.clear();
  // UDP on 127.0.0.1 only: the server carries discovery traffic alone, and with shared memory as
  // well Fast DDS 2.9 aborted the process at 50 clients (an assertion in its statistics' output
  // traffic manager, OutputTrafficManager.hpp:87).
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back(kLoopback);
  // Every client's discovery traffic arrives at this one socket: with the kernel's default
  // 208 KiB receive buffer, 50 clients overflowed it (hundreds of thousands of datagrams dropped
  // in one start-up; docs/runtime.md, "Many processes").
  udp->receiveBufferSize = kUdpBufferBytes;
  udp->sendBufferSize = kUdpBufferBytes;
  q.transport().use_builtin_transports = false;
  q.transport().user_transports.clear();
  q.transport().user_transports.push_back(udp);
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(o.domain), q, nullptr,
                                             dds::StatusMask::none());
  if (participant_ == nullptr) {
    throw std::runtime_error("could not create the Discovery Server on " + address_ + " (domain " +
                             std::to_string(o.domain) + ")");
  }
}

DiscoveryServer::~DiscoveryServer() {
  if (participant_ != nullptr) {
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

}  // namespace uavinspect::runtime
