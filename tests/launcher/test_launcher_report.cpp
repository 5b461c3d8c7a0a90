// What the launcher adds to runtime.json (launcher/report.hpp): every agent's end-of-run counters
// and the verdict on lost messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "uavinspect/base/types.hpp"
#include "uavinspect/launcher/report.hpp"
#include "uavinspect/launcher/run_options.hpp"

namespace uavinspect::launcher {
namespace {

nlohmann::json clean_agent(int id) {
  return {{"id", id},
          {"steps", 500},
          {"lost_writes", 0},
          {"ack_timeouts", 0},
          {"query_timeouts", 0},
          {"unverified_steps", 0},
          {"certain_box_misses", 0},
          {"late_samples", 0},
          {"write_refusals", 3}};
}

nlohmann::json world() { return {{"mode", "lockstep"}, {"world_lost_writes", 0}}; }

TEST(LauncherReport, CleanAgentsMakeACompleteRunAndKeepTheWorldsFields) {
  const nlohmann::json j = merge_agent_stats(world(), {clean_agent(0), clean_agent(1)});
  EXPECT_TRUE(j["messages_complete"].get<bool>());
  EXPECT_TRUE(j["message_problems"].empty());
  ASSERT_EQ(j["agents"].size(), 2u);
  EXPECT_EQ(j["agents"][1]["id"], 1);
  EXPECT_EQ(j["mode"], "lockstep");
  // Refused writes that the retry recovered lose nothing.
  EXPECT_EQ(j["agents"][0]["write_refusals"], 3);
}

TEST(LauncherReport, EachLostMessageCounterBreaksItAndNamesTheAgent) {
  for (const char* key : {"lost_writes", "ack_timeouts", "query_timeouts", "unverified_steps",
                          "certain_box_misses", "late_samples"}) {
    nlohmann::json bad = clean_agent(1);
    bad[key] = 2;
    const nlohmann::json j = merge_agent_stats(world(), {clean_agent(0), bad});
    EXPECT_FALSE(j["messages_complete"].get<bool>()) << key;
    ASSERT_EQ(j["message_problems"].size(), 1u) << key;
    EXPECT_EQ(j["message_problems"][0].get<std::string>().rfind("agent 1: 2 ", 0), 0u)
        << j["message_problems"][0];
  }
}

TEST(LauncherReport, MissingCountersOrAMissingFileOrTheWorldsLostWritesBreakIt) {
  nlohmann::json partial = clean_agent(0);
  partial.erase("lost_writes");
  nlohmann::json j = merge_agent_stats(world(), {partial, nullptr});
  EXPECT_FALSE(j["messages_complete"].get<bool>());
  ASSERT_EQ(j["message_problems"].size(), 2u);
  EXPECT_EQ(j["message_problems"][0], "agent 0: counter 'lost_writes' missing");
  EXPECT_EQ(j["message_problems"][1], "agent 1: wrote no end-of-run counters (killed or crashed)");
  EXPECT_TRUE(j["agents"][1].is_null());

  nlohmann::json w = world();
  w["world_lost_writes"] = 1;
  j = merge_agent_stats(w, {clean_agent(0)});
  EXPECT_FALSE(j["messages_complete"].get<bool>());
  ASSERT_EQ(j["message_problems"].size(), 1u);
  EXPECT_EQ(j["message_problems"][0].get<std::string>().rfind("world: 1 ", 0), 0u);
}

TEST(LauncherReport, EveryUavHeldByTheFailsafeForASecondBreaksItShorterHoldsDoNot) {
  nlohmann::json w = world();
  w["mode"] = "realtime";
  w["all_held_steps"] = 40;  // short holds, none of 1 s: the run went on
  w["all_held_streaks"] = 0;
  EXPECT_TRUE(merge_agent_stats(w, {clean_agent(0)})["messages_complete"].get<bool>());
  w["all_held_steps"] = 29897;  // ten agents at rate 1 on two cores (docs/reliability.md)
  w["all_held_streaks"] = 3;
  const nlohmann::json j = merge_agent_stats(w, {clean_agent(0)});
  EXPECT_FALSE(j["messages_complete"].get<bool>());
  ASSERT_EQ(j["message_problems"].size(), 1u);
  EXPECT_EQ(j["message_problems"][0].get<std::string>().rfind(
                "world: every live UAV held by the failsafe in 29897 steps (3 streak(s)", 0),
            0u)
      << j["message_problems"][0];
}

TEST(LauncherReport, SamplesLostOnAnAgentsLinksOrTheCommandLinksBreakIt) {
  nlohmann::json lossy = clean_agent(1);
  lossy["links"] = {{"positions_total", {{"received", 90}, {"gaps", 7}, {"late", 2}}},
                    {"bitsets_total", {{"received", 9}, {"gaps", 1}}},
                    {"states", {{"received", 500}, {"gaps", 0}}}};
  EXPECT_EQ(link_gaps(lossy), 8);
  nlohmann::json j = merge_agent_stats(world(), {clean_agent(0), lossy});
  EXPECT_FALSE(j["messages_complete"].get<bool>());
  ASSERT_EQ(j["message_problems"].size(), 1u);
  EXPECT_EQ(j["message_problems"][0],
            "agent 1: 8 samples lost on its links (gaps in the sequence numbers)");
  nlohmann::json w = world();
  w["command_links"] = {{"0", {{"received", 10}, {"gaps", 0}}},
                        {"1", {{"received", 8}, {"gaps", 2}}}};
  j = merge_agent_stats(w, {clean_agent(0), clean_agent(1)});
  ASSERT_EQ(j["message_problems"].size(), 1u);
  EXPECT_EQ(j["message_problems"][0],
            "world: 2 commands lost (gaps in the agents' sequence numbers)");
}

TEST(LauncherReport, DroppedSamplesAreCountedAndWarnedAboutWithoutBreakingCompleteness) {
  nlohmann::json w = world();
  w["sender_mismatches"] = 7;
  w["sender_mismatch_detail"] = {
      {{"topic", "command"}, {"sender", 3}, {"partition", "uav-2"}, {"count", 7}}};
  nlohmann::json a = clean_agent(1);
  a["sender_mismatches"] = 0;
  a["plausibility_rejections"] = 5;
  a["plausibility_detail"] = {{{"sender", 2}, {"positions_jump", 4}, {"bitsets_unexplained", 1}}};
  const nlohmann::json j = merge_agent_stats(w, {clean_agent(0), a});
  EXPECT_TRUE(j["messages_complete"].get<bool>());
  EXPECT_EQ(j["samples_rejected"], 12);
  ASSERT_EQ(j["security_warnings"].size(), 2u);
  EXPECT_EQ(j["security_warnings"][0],
            "world: dropped 7 samples whose sender was not the identity they came through "
            "(command claiming 3 via 'uav-2': 7)");
  EXPECT_EQ(j["security_warnings"][1],
            "agent 1: rejected 5 implausible samples (from 2: 4 positions farther than a UAV can "
            "fly, 1 bitsets claiming targets no UAV could have reached)");
  // Nothing dropped: no warning, and the counters' absence (older agents) counts as 0.
  const nlohmann::json clean = merge_agent_stats(world(), {clean_agent(0)});
  EXPECT_EQ(clean["samples_rejected"], 0);
  EXPECT_TRUE(clean["security_warnings"].empty());
}

TEST(LauncherReport, AgentProcessesGiveTheSlowestStartUpAndTheMemoryOfThoseThatReported) {
  nlohmann::json a = clean_agent(0), b = clean_agent(1), c = clean_agent(2);
  a["ready_s"] = 2.5;
  a["peak_rss_kib"] = 30 * 1024;
  b["ready_s"] = 4.0;
  b["peak_rss_kib"] = 40 * 1024;
  c["ready_s"] = -1.0;  // never said ready; no memory figure (an older agent)
  const nlohmann::json j = agent_process_summary({a, b, c, nullptr});
  EXPECT_EQ(j["reporting"], 3);
  EXPECT_DOUBLE_EQ(j["ready_s_max"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j["peak_rss_mib_mean"].get<double>(), 35.0);
  EXPECT_DOUBLE_EQ(j["peak_rss_mib_max"].get<double>(), 40.0);
  const nlohmann::json none = agent_process_summary({nullptr, c});
  EXPECT_EQ(none["reporting"], 1);
  EXPECT_TRUE(none["ready_s_max"].is_null());
  EXPECT_TRUE(none["peak_rss_mib_mean"].is_null());
}

TEST(LauncherReport, DiscoveryAutoChoosesTheServerFromTwelveAgentsOnLoopbackUnsecured) {
  RunOptions o;  // --discovery auto, the loopback profile
  EXPECT_EQ(resolve_discovery(o, 1), "simple");
  EXPECT_EQ(resolve_discovery(o, kDiscoveryServerFrom - 1), "simple");
  EXPECT_EQ(resolve_discovery(o, kDiscoveryServerFrom), "server");
  EXPECT_EQ(resolve_discovery(o, 100), "server");
  o.profile = "uavinspect_loopback_udp";
  EXPECT_EQ(resolve_discovery(o, 100), "server");
  o.profile = "uavinspect_multihost";
  EXPECT_EQ(resolve_discovery(o, 100), "simple");
  o.profile = "uavinspect_loopback";
  o.secure = "/fleet";
  EXPECT_EQ(resolve_discovery(o, 100), "simple");
  o.secure.clear();
  o.discovery = "simple";
  EXPECT_EQ(resolve_discovery(o, 100), "simple");
  o.discovery = "server";
  EXPECT_EQ(resolve_discovery(o, 2), "server");
}

TEST(LauncherReport, DiscoveryServerWithSecurityOrAMultiHostProfileIsRefusedNamingTheOption) {
  RunOptions o;
  o.discovery = "server";
  o.secure = "/fleet";
  try {
    (void)resolve_discovery(o, 5);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--discovery: value 'server'"), std::string::npos)
        << e.what();
  }
  o.secure.clear();
  o.profile = "uavinspect_multihost_udp";
  EXPECT_THROW((void)resolve_discovery(o, 5), InputError);
}

TEST(LauncherReport, StartupTimeoutGrowsWithTheAgentsUnlessGiven) {
  // Discovery of N participants takes ~N^2 matches: 100 agent processes did not match the world
  // within 60 s on 2 cores.
  RunOptions o;
  EXPECT_EQ(resolve_startup_timeout(o, 5), 60.0);
  EXPECT_EQ(resolve_startup_timeout(o, 15), 60.0);
  EXPECT_EQ(resolve_startup_timeout(o, 50), 200.0);
  EXPECT_EQ(resolve_startup_timeout(o, 100), 400.0);
  o.startup_timeout = 30.0;
  EXPECT_EQ(resolve_startup_timeout(o, 100), 30.0);
}

TEST(LauncherReport, TheWorldGetsAHeartbeatTimeoutOnlyWhenOneIsGiven) {
  // Without one the world chooses by the team's size (worldsim::default_heartbeat_timeout).
  RunOptions o;
  std::vector<std::string> w = world_command(o, 7);
  EXPECT_EQ(std::find(w.begin(), w.end(), "--heartbeat-timeout"), w.end());
  o.heartbeat_timeout = 0.4;
  w = world_command(o, 7);
  const auto it = std::find(w.begin(), w.end(), "--heartbeat-timeout");
  ASSERT_NE(it, w.end());
  ASSERT_NE(it + 1, w.end());
  EXPECT_DOUBLE_EQ(std::stod(*(it + 1)), 0.4);
}

TEST(LauncherReport, ChildrenGetTheDiscoveryServerOnlyWhenOneRuns) {
  RunOptions o;
  o.config = "c.yaml";
  o.world_bin = "/bin/true";
  o.agent_bin = "/bin/true";
  const auto has = [](const std::vector<std::string>& a, const std::string& flag) {
    return std::find(a.begin(), a.end(), flag) != a.end();
  };
  EXPECT_FALSE(has(world_command(o, 7), "--discovery-server"));
  EXPECT_FALSE(has(agent_command(o, 7, 0), "--discovery-server"));
  o.discovery_server = "127.0.0.1:40000";
  for (const auto& a : {world_command(o, 7), agent_command(o, 7, 3)}) {
    const auto it = std::find(a.begin(), a.end(), "--discovery-server");
    ASSERT_NE(it, a.end());
    ASSERT_NE(it + 1, a.end());
    EXPECT_EQ(*(it + 1), "127.0.0.1:40000");
  }
}

TEST(LauncherReport, HostUdpDropsAreTheGrowthOfTheSnmpCounters) {
  // The layout of /proc/net/snmp (Linux 6.1): a names line and a values line per protocol.
  const std::string before =
      "Ip: Forwarding DefaultTTL\nIp: 1 64\n"
      "Udp: InDatagrams NoPorts InErrors OutDatagrams RcvbufErrors SndbufErrors InCsumErrors "
      "IgnoredMulti MemErrors\n"
      "Udp: 34098 0 0 38328 17 2 0 0 0\n"
      "UdpLite: InDatagrams NoPorts InErrors OutDatagrams RcvbufErrors SndbufErrors InCsumErrors "
      "IgnoredMulti MemErrors\n"
      "UdpLite: 0 0 0 0 0 0 0 0 0\n";
  const std::optional<UdpDrops> b = parse_udp_snmp(before);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->rcvbuf_errors, 17);
  EXPECT_EQ(b->sndbuf_errors, 2);
  std::string after = before;
  after.replace(after.find("34098 0 0 38328 17 2"), 20, "99999 0 0 99999 20017 5");
  const nlohmann::json j = udp_drops_json(b, parse_udp_snmp(after));
  EXPECT_EQ(j["rcvbuf_errors"], 20000);
  EXPECT_EQ(j["sndbuf_errors"], 3);
  // Not the table, or unreadable: nothing, and null in runtime.json.
  EXPECT_FALSE(parse_udp_snmp(""));
  EXPECT_FALSE(parse_udp_snmp("Udp: InDatagrams RcvbufErrors\nUdp: 1\n"));
  EXPECT_FALSE(parse_udp_snmp("Udp: RcvbufErrors SndbufErrors\nUdp: x 1\n"));
  EXPECT_TRUE(udp_drops_json(std::nullopt, b).is_null());
}

}  // namespace
}  // namespace uavinspect::launcher
