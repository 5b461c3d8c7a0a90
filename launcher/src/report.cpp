#include "uavinspect/launcher/report.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <sstream>

namespace uavinspect::launcher {

namespace {

long long integer(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number_integer() ? it->get<long long>() : 0;
}

// "dropped N samples whose sender was not the identity they came through (position claiming 3
// via 'uav-2': N, ...)", or "" when none.
std::string mismatch_line(const nlohmann::json& process) {
  const long long n = integer(process, "sender_mismatches");
  if (n == 0) return "";
  std::string detail;
  const auto it = process.find("sender_mismatch_detail");
  if (it != process.end() && it->is_array()) {
    for (const auto& d : *it) {
      detail += (detail.empty() ? "" : ", ") + d.value("topic", std::string("?")) + " claiming " +
                std::to_string(d.value("sender", 0)) + " via '" +
                d.value("partition", std::string()) + "': " + std::to_string(d.value("count", 0));
    }
  }
  return "dropped " + std::to_string(n) +
         " samples whose sender was not the identity they came through (" + detail + ")";
}

// "rejected N implausible samples (from 2: 3 positions jumping, 1 bitsets claiming ...)".
std::string plausibility_line(const nlohmann::json& agent) {
  const long long n = integer(agent, "plausibility_rejections");
  if (n == 0) return "";
  static constexpr std::array<std::pair<const char*, const char*>, 5> kReasons{{
      {"positions_invalid", "invalid positions"},
      {"positions_jump", "positions farther than a UAV can fly"},
      {"bitsets_malformed", "malformed bitsets"},
      {"bitsets_unexplained", "bitsets claiming targets no UAV could have reached"},
      {"states_invalid", "invalid states"},
  }};
  std::string detail;
  const auto it = agent.find("plausibility_detail");
  if (it != agent.end() && it->is_array()) {
    for (const auto& d : *it) {
      std::string parts;
      for (const auto& [key, meaning] : kReasons) {
        if (const long long k = integer(d, key); k != 0) {
          parts += (parts.empty() ? "" : ", ") + std::to_string(k) + " " + meaning;
        }
      }
      const int sender = d.value("sender", 0);
      detail += std::string(detail.empty() ? "" : "; ") +
                (sender < 0 ? "from the world" : "from " + std::to_string(sender)) + ": " + parts;
    }
  }
  return "rejected " + std::to_string(n) + " implausible samples (" + detail + ")";
}

}  // namespace

std::int64_t link_gaps(const nlohmann::json& agent) {
  if (!agent.is_object() || !agent.contains("links")) return 0;
  const nlohmann::json& l = agent["links"];
  std::int64_t gaps = 0;
  for (const char* key : {"positions_total", "bitsets_total", "states"}) {
    if (l.contains(key)) gaps += l[key].value("gaps", std::int64_t{0});
  }
  return gaps;
}

nlohmann::json agent_process_summary(const std::vector<nlohmann::json>& agents) {
  int reporting = 0, rss_count = 0;
  double ready_max = -1.0, rss_sum = 0.0, rss_max = 0.0;
  for (const nlohmann::json& a : agents) {
    if (!a.is_object()) continue;
    ++reporting;
    const auto ready = a.find("ready_s");
    if (ready != a.end() && ready->is_number() && ready->get<double>() >= 0.0) {
      ready_max = std::max(ready_max, ready->get<double>());
    }
    const auto rss = a.find("peak_rss_kib");
    if (rss != a.end() && rss->is_number() && rss->get<double>() > 0.0) {
      const double mib = rss->get<double>() / 1024.0;
      rss_sum += mib;
      rss_max = std::max(rss_max, mib);
      ++rss_count;
    }
  }
  nlohmann::json j = {{"reporting", reporting}};
  j["ready_s_max"] = ready_max >= 0.0 ? nlohmann::json(ready_max) : nlohmann::json();
  j["peak_rss_mib_mean"] = rss_count > 0 ? nlohmann::json(rss_sum / rss_count) : nlohmann::json();
  j["peak_rss_mib_max"] = rss_count > 0 ? nlohmann::json(rss_max) : nlohmann::json();
  return j;
}

nlohmann::json merge_agent_stats(nlohmann::json runtime,
                                 const std::vector<nlohmann::json>& agents) {
  // The counters that must be zero, with what a non-zero value means.
  static constexpr std::array<std::pair<const char*, const char*>, 6> kMustBeZero{{
      {"lost_writes", "writes given up after the retry (samples never sent)"},
      {"ack_timeouts", "acknowledgement waits that timed out"},
      {"query_timeouts", "position queries abandoned before every live peer answered"},
      {"unverified_steps", "steps on a position box not certainly in force"},
      {"certain_box_misses", "positions inside the certain box that had not arrived"},
      {"late_samples", "lock-step samples that arrived after the step that needed them"},
  }};
  std::vector<std::string> problems;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const nlohmann::json& a = agents[i];
    const std::string who = "agent " + std::to_string(i);
    list.push_back(a);
    if (!a.is_object()) {
      problems.push_back(who + ": wrote no end-of-run counters (killed or crashed)");
      continue;
    }
    for (const auto& [key, meaning] : kMustBeZero) {
      const auto it = a.find(key);
      if (it == a.end() || !it->is_number_integer()) {
        problems.push_back(who + ": counter '" + key + "' missing");
      } else if (it->get<long long>() != 0) {
        problems.push_back(who + ": " + std::to_string(it->get<long long>()) + " " + meaning);
      }
    }
  }
  // Samples that never arrived (gaps in the writers' sequence numbers, docs/runtime.md "Loss and
  // delay"): each agent's links, and the world's view of the commands.
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const std::int64_t gaps = link_gaps(agents[i]);
    if (gaps > 0) {
      problems.push_back("agent " + std::to_string(i) + ": " + std::to_string(gaps) +
                         " samples lost on its links (gaps in the sequence numbers)");
    }
  }
  const auto links = runtime.find("command_links");
  if (links != runtime.end() && links->is_object()) {
    std::int64_t gaps = 0;
    for (const auto& [uav, c] : links->items()) gaps += c.value("gaps", std::int64_t{0});
    if (gaps > 0) {
      problems.push_back("world: " + std::to_string(gaps) +
                         " commands lost (gaps in the agents' sequence numbers)");
    }
  }
  const auto w = runtime.find("world_lost_writes");
  if (w != runtime.end() && w->is_number_integer() && w->get<long long>() != 0) {
    problems.push_back("world: " + std::to_string(w->get<long long>()) +
                       " writes given up after the retry (samples never sent)");
  }
  if (const long long streaks = integer(runtime, "all_held_streaks"); streaks > 0) {
    problems.push_back("world: every live UAV held by the failsafe in " +
                       std::to_string(integer(runtime, "all_held_steps")) + " steps (" +
                       std::to_string(streaks) +
                       " streak(s) of 1 s or more): the agents' commands came too late to fly "
                       "(the machine cannot keep up with this --rate)");
  }
  runtime["agents"] = list;
  runtime["messages_complete"] = problems.empty();
  runtime["message_problems"] = problems;
  // Samples dropped on purpose: a forged sender or an implausible content (docs/security.md).
  std::vector<std::string> warnings;
  long long rejected = integer(runtime, "sender_mismatches");
  if (const std::string l = mismatch_line(runtime); !l.empty()) warnings.push_back("world: " + l);
  for (std::size_t i = 0; i < agents.size(); ++i) {
    if (!agents[i].is_object()) continue;
    rejected +=
        integer(agents[i], "sender_mismatches") + integer(agents[i], "plausibility_rejections");
    for (const std::string& l : {mismatch_line(agents[i]), plausibility_line(agents[i])}) {
      if (!l.empty()) warnings.push_back("agent " + std::to_string(i) + ": " + l);
    }
  }
  runtime["samples_rejected"] = rejected;
  runtime["security_warnings"] = warnings;
  return runtime;
}

namespace {
std::string fixed(const char* format, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}
}  // namespace

std::string summary_line(const nlohmann::json& summary, double wall_s) {
  const bool complete = summary.value("complete", false);
  const auto tf = summary.find("mission_time_s");
  return std::string(complete ? "inspection complete" : "inspection incomplete") + ": " +
         fixed("%.1f", summary.value("completeness_percent", 0.0)) + " % inspected" +
         (tf != summary.end() && tf->is_number()
              ? ", mission time " + fixed("%.2f", tf->get<double>()) + " s"
              : "") +
         ", wall " + fixed("%.1f", wall_s) + " s";
}

std::vector<std::string> dead_agent_lines(const nlohmann::json& runtime) {
  std::vector<std::string> lines;
  for (const auto& d : runtime.at("dead_agents")) {
    lines.push_back("dead agent: " + std::to_string(d.at("uav").get<int>()) +
                    " at t = " + fixed("%.2f", d.at("t_s").get<double>()) + " s (" +
                    d.at("reason").get<std::string>() + ")");
  }
  return lines;
}

std::optional<UdpDrops> parse_udp_snmp(const std::string& text) {
  // Two lines start with "Udp:": the names, then the values, in the same order.
  std::istringstream in(text);
  std::string line;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::vector<std::string> row;
    for (std::string w; words >> w;) row.push_back(w);
    if (!row.empty() && row[0] == "Udp:") rows.push_back(std::move(row));
  }
  if (rows.size() < 2 || rows[0].size() != rows[1].size()) return std::nullopt;
  std::optional<long long> rcv, snd;
  for (std::size_t k = 1; k < rows[0].size(); ++k) {
    try {
      if (rows[0][k] == "RcvbufErrors") rcv = std::stoll(rows[1][k]);
      if (rows[0][k] == "SndbufErrors") snd = std::stoll(rows[1][k]);
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  if (!rcv || !snd) return std::nullopt;
  return UdpDrops{*rcv, *snd};
}

nlohmann::json udp_drops_json(const std::optional<UdpDrops>& before,
                              const std::optional<UdpDrops>& after) {
  if (!before || !after) return nullptr;
  return {{"rcvbuf_errors", after->rcvbuf_errors - before->rcvbuf_errors},
          {"sndbuf_errors", after->sndbuf_errors - before->sndbuf_errors},
          {"scope", "the host's UDP sockets during the run (/proc/net/snmp)"}};
}

}  // namespace uavinspect::launcher
