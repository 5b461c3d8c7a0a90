// The QoS a participant derives from the team's size (dds/src/participant.cpp, team_timeouts.hpp):
// writer liveliness leases raised to max(1 s, 50 ms per agent) and asserted every fifth of it,
// readers requesting the same, the participant lease at least twice that; up to 20 agents the
// shipped profile (config/qos.xml: 1 s / 200 ms, participant 3 s) stands. And the writer
// registry of the sender check keeps a removed writer's partitions (dds/src/sender_check.cpp).
// The participants are created on a free domain with the loopback profile and never matched.
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>

#include "uavinspect/dds/participant.hpp"
#include "uavinspect/dds/sender_check.hpp"
#include "uavinspect/transport/team_timeouts.hpp"

namespace uavinspect::runtime {
namespace {

namespace dds = eprosima::fastdds::dds;

double seconds(const eprosima::fastrtps::Duration_t& d) {
  return static_cast<double>(d.seconds) + 1e-9 * static_cast<double>(d.nanosec);
}

struct Leases {
  double writer = 0, announcement = 0, reader = 0, participant = 0;
};

Leases leases_for_team(int team) {
  TransportOptions t;
  t.domain = pick_free_domain(static_cast<std::uint64_t>(::getpid()) + team);
  t.expected_participants = team + 2;
  t.team_size = team;
  static const bool loaded = (load_qos(t), true);  // the profiles, once per process
  (void)loaded;
  Participant p(t, "uavinspect-test-team-qos");
  dds::DataWriter* w = p.writer(p.topic(topic::kCommand), "uavinspect_command_writer");
  dds::DataReader* r = p.reader(p.topic(topic::kCommand), "uavinspect_command_reader");
  Leases l;
  l.writer = seconds(w->get_qos().liveliness().lease_duration);
  l.announcement = seconds(w->get_qos().liveliness().announcement_period);
  l.reader = seconds(r->get_qos().liveliness().lease_duration);
  dds::DomainParticipantQos pq;
  p.get()->get_qos(pq);
  l.participant = seconds(pq.wire_protocol().builtin.discovery_config.leaseDuration);
  return l;
}

TEST(TeamTimeouts, FiftyMillisecondsPerAgentFromOneSecond) {
  EXPECT_EQ(team_silence_timeout(1), 1.0);
  EXPECT_EQ(team_silence_timeout(20), 1.0);
  EXPECT_DOUBLE_EQ(team_silence_timeout(50), 2.5);
  EXPECT_DOUBLE_EQ(team_silence_timeout(100), 5.0);
  EXPECT_DOUBLE_EQ(team_participant_lease(100), 10.0);
  EXPECT_EQ(team_lease(1.0, 0), 1.0);    // team unknown: the profile's
  EXPECT_EQ(team_lease(7.0, 100), 7.0);  // a longer profile lease stays
}

TEST(TeamQos, UpToTwentyAgentsTheShippedProfileStands) {
  const Leases l = leases_for_team(20);
  EXPECT_NEAR(l.writer, 1.0, 1e-9);
  EXPECT_NEAR(l.announcement, 0.2, 1e-9);
  EXPECT_NEAR(l.reader, 1.0, 1e-9);
  EXPECT_NEAR(l.participant, 3.0, 1e-9);
}

TEST(TeamQos, AHundredAgentsGetFiveSecondLeasesAssertedEverySecond) {
  const Leases l = leases_for_team(100);
  EXPECT_NEAR(l.writer, 5.0, 1e-6);
  EXPECT_NEAR(l.announcement, 1.0, 1e-6);
  EXPECT_NEAR(l.reader, 5.0, 1e-6);  // a reader requests at least what every writer offers
  EXPECT_NEAR(l.participant, 10.0, 1e-6);
}

TEST(WriterRegistry, ARemovedWriterKeepsItsPartitions) {
  WriterRegistry reg;
  eprosima::fastrtps::rtps::WriterProxyData data(4, 4);
  eprosima::fastrtps::rtps::GUID_t g;
  g.guidPrefix.value[0] = 7;
  g.entityId.value[3] = 2;
  data.guid(g);
  data.m_qos.m_partition.push_back("uav-3");
  const eprosima::fastrtps::rtps::InstanceHandle_t h(g);
  EXPECT_FALSE(reg.partitions(h).has_value());
  eprosima::fastrtps::rtps::WriterDiscoveryInfo found(data);
  reg.on_publisher_discovery(nullptr, std::move(found));
  ASSERT_TRUE(reg.partitions(h).has_value());
  EXPECT_EQ(*reg.partitions(h), std::vector<std::string>{"uav-3"});
  EXPECT_EQ(reg.writers_discovered(), 1);
  // Its participant dropped under load: a sample of it still waiting in a reader is accepted.
  eprosima::fastrtps::rtps::WriterDiscoveryInfo removed(data);
  removed.status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER;
  reg.on_publisher_discovery(nullptr, std::move(removed));
  ASSERT_TRUE(reg.partitions(h).has_value());
  EXPECT_EQ(*reg.partitions(h), std::vector<std::string>{"uav-3"});
  SenderCheck check(reg, eprosima::fastrtps::rtps::GuidPrefix_t(), "world");
  EXPECT_TRUE(check.accept("agent", 3, h));
  EXPECT_FALSE(check.accept("agent", 4, h));  // still bound to its own id
  EXPECT_EQ(check.total(), 1);
}

}  // namespace
}  // namespace uavinspect::runtime
