// The Discovery Server's address (dds/src/discovery_server.cpp): only 127.0.0.1:PORT is taken,
// anything else is an InputError naming --discovery-server and the value; a free port is one a
// socket can bind on 127.0.0.1. (The server itself, with 20 agent processes as its clients:
// Runtime.TwentyAgentProcessesThroughTheDiscoveryServerEqualTheInProcessRun.)
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

#include "uavinspect/base/types.hpp"
#include "uavinspect/dds/discovery_server.hpp"

namespace uavinspect::runtime {
namespace {

TEST(DiscoveryServer, AddressIsLoopbackWithAPort) {
  EXPECT_EQ(discovery_server_port("127.0.0.1:11811"), 11811);
  EXPECT_EQ(discovery_server_port("127.0.0.1:1"), 1);
  EXPECT_EQ(discovery_server_port("127.0.0.1:65535"), 65535);
  for (const std::string bad :
       {"", "127.0.0.1", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:65536", "127.0.0.1:80x",
        "10.0.0.1:11811", "localhost:11811", "0.0.0.0:11811", " 127.0.0.1:11811"}) {
    try {
      (void)discovery_server_port(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("--discovery-server: value '" + bad + "': expected 127.0.0.1:PORT"),
                std::string::npos)
          << what;
    }
  }
}

TEST(DiscoveryServer, FreePortCanBeBoundOnLoopback) {
  const int port = free_loopback_port();
  ASSERT_GT(port, 0);
  ASSERT_LE(port, 65535);
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ::close(fd);
}

}  // namespace
}  // namespace uavinspect::runtime
