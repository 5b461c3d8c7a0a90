#pragma once
/// @file report.hpp What the launcher adds to the world simulator's runtime.json after a run:
/// each agent's end-of-run counters (uavinspect-agent --stats) and whether every message of the
/// run arrived (docs/runtime.md, "runtime.json"). No DDS here, so it is tested on its own.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace uavinspect::launcher {

/// Returns `runtime` (the world's runtime.json object) with
///  - "agents": agents[i] for each agent i, null for one that wrote no counters (killed or
///    crashed before the end);
///  - "messages_complete": true when no message of the run was lost or stepped without:
///    every agent wrote its counters, and no agent and not the world gave up a write
///    (lost_writes), no acknowledgement wait of an agent timed out (ack_timeouts), no position
///    query was abandoned (query_timeouts) and no step was taken on a position box that was not
///    certainly in force (unverified_steps, certain_box_misses). A lock-step run with it true
///    equals the in-process run of the same config (tests/integration/test_runtime.cpp);
///  - "message_problems": one line per counter that broke it, naming the agent;
///  - "samples_rejected": samples the world and the agents dropped on purpose: their sender was
///    not the identity they came through (sender_mismatches), or their content was implausible
///    (plausibility_rejections; docs/security.md). Dropping them does not break
///    messages_complete: an honest lock-step run drops none;
///  - "security_warnings": one line per process that dropped any, with the detail.
/// A counter missing from an agent's object counts as a problem (the file is not what the agent
/// writes).
///    Samples lost on the links (gaps in the writers' sequence numbers: an agent's
///    links.positions_total, links.bitsets_total and links.states, the world's command_links)
///    break it too.
nlohmann::json merge_agent_stats(nlohmann::json runtime, const std::vector<nlohmann::json>& agents);

/// runtime.json's "agent_processes": how many agents wrote their counters ("reporting"), the
/// slowest start-up to ready ("ready_s_max", from each process's own start; null when none said
/// ready) and the agents' peak resident memory ("peak_rss_mib_mean", "peak_rss_mib_max"; null
/// when none reported it). Objects without the keys (older agents, crashes) are left out.
nlohmann::json agent_process_summary(const std::vector<nlohmann::json>& agents);

/// The host's UDP datagrams dropped for a full socket buffer: /proc/net/snmp's "Udp:" counters
/// RcvbufErrors and SndbufErrors (every process's sockets, not only the run's).
struct UdpDrops {
  long long rcvbuf_errors = 0;
  long long sndbuf_errors = 0;
};
/// The counters from the text of /proc/net/snmp; nothing when it holds no "Udp:" header and
/// value line with both.
std::optional<UdpDrops> parse_udp_snmp(const std::string& text);
/// runtime.json's "host_udp_drops": the counters' growth from `before` to `after` (a run of tens
/// of agent processes on one host overflowed the 208 KiB default buffers: docs/runtime.md, "UDP
/// socket buffers"); null when either is missing.
nlohmann::json udp_drops_json(const std::optional<UdpDrops>& before,
                              const std::optional<UdpDrops>& after);

/// The samples an agent's --stats object says it never received (0 without "links").
std::int64_t link_gaps(const nlohmann::json& agent);
/// The launcher's last line from summary.json: "inspection complete: 100.0 % inspected, mission
/// time 36.84 s, wall 61.0 s" (or "inspection incomplete: ..."; no mission time when null).
std::string summary_line(const nlohmann::json& summary, double wall_s);

/// One line per entry of runtime.json's dead_agents: "dead agent: 2 at t = 4.20 s (REASON)".
std::vector<std::string> dead_agent_lines(const nlohmann::json& runtime);

}  // namespace uavinspect::launcher
