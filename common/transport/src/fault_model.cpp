// The in-memory bus's fault model as text (the --faults option of uavinspect-sim).
#include <charconv>
#include <sstream>

#include "uavinspect/transport/memory_bus.hpp"

namespace uavinspect::runtime {
namespace {

[[noreturn]] void bad(const std::string& what, const std::string& text, const std::string& why) {
  throw InputError(what + ": value '" + text + "': expected " + why);
}

template <class T>
bool number(const std::string& s, T& out) {
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) out.push_back(part);
  return out;
}

Partition partition(const std::string& v, const std::string& what, const std::string& text) {
  const std::vector<std::string> f = split(v, ':');
  Partition p;
  const char* form = "partition=FROM:TO:ID+ID+... with steps FROM < TO and agent ids >= 0";
  if (f.size() != 3 || !number(f[0], p.from_step) || !number(f[1], p.to_step) ||
      p.from_step >= p.to_step) {
    bad(what, text, form);
  }
  for (const std::string& id : split(f[2], '+')) {
    int i = -1;
    if (!number(id, i) || i < 0) bad(what, text, form);
    p.group.push_back(i);
  }
  if (p.group.empty()) bad(what, text, form);
  return p;
}

ProcessFault process_fault(ProcessFault::Kind kind, const std::string& v, const std::string& what,
                           const std::string& text) {
  const bool hang = kind == ProcessFault::Kind::kHang;
  const char* form = hang ? "hang=ID@FROM:TO with steps FROM < TO and an agent id >= 0"
                          : "crash=ID@STEP or crash=ID@STEP:RESTART with STEP < RESTART";
  ProcessFault f;
  f.kind = kind;
  const auto at = v.find('@');
  if (at == std::string::npos || !number(v.substr(0, at), f.uav) || f.uav < 0)
    bad(what, text, form);
  const std::vector<std::string> steps = split(v.substr(at + 1), ':');
  if (steps.empty() || steps.size() > 2 || !number(steps[0], f.from_step) || f.from_step < 0 ||
      (hang && steps.size() != 2)) {
    bad(what, text, form);
  }
  if (steps.size() == 2 && (!number(steps[1], f.to_step) || f.to_step <= f.from_step)) {
    bad(what, text, form);
  }
  return f;
}

}  // namespace

FaultModel parse_fault_model(const std::string& text, const std::string& what) {
  FaultModel f;
  const std::string expected =
      "comma-separated drop=P, delay=STEPS, jitter=STEPS, duplicate=P, seed=N, box_lag=STEPS, "
      "world, partition=FROM:TO:ID+ID+..., crash=ID@STEP[:RESTART], hang=ID@FROM:TO (P in "
      "[0, 1], STEPS >= 0)";
  for (const std::string& item : split(text, ',')) {
    if (item.empty()) continue;
    if (item == "world") {
      f.world_links = true;
      continue;
    }
    const auto eq = item.find('=');
    if (eq == std::string::npos) bad(what, text, expected);
    const std::string key = item.substr(0, eq), v = item.substr(eq + 1);
    bool ok = true;
    if (key == "drop") {
      ok = number(v, f.drop) && f.drop >= 0.0 && f.drop <= 1.0;
    } else if (key == "duplicate") {
      ok = number(v, f.duplicate) && f.duplicate >= 0.0 && f.duplicate <= 1.0;
    } else if (key == "delay") {
      ok = number(v, f.delay_steps) && f.delay_steps >= 0;
    } else if (key == "jitter") {
      ok = number(v, f.jitter_steps) && f.jitter_steps >= 0;
    } else if (key == "box_lag") {
      ok = number(v, f.box_lag_steps) && f.box_lag_steps >= 0;
    } else if (key == "seed") {
      ok = number(v, f.seed);
    } else if (key == "partition") {
      f.partitions.push_back(partition(v, what, text));
    } else if (key == "crash" || key == "hang") {
      const auto kind = key == "crash" ? ProcessFault::Kind::kCrash : ProcessFault::Kind::kHang;
      f.processes.push_back(process_fault(kind, v, what, text));
    } else {
      ok = false;
    }
    if (!ok) bad(what, text, expected);
  }
  return f;
}

std::string to_string(const FaultModel& f) {
  std::ostringstream os;
  os << "seed=" << f.seed << ",drop=" << f.drop << ",delay=" << f.delay_steps
     << ",jitter=" << f.jitter_steps << ",duplicate=" << f.duplicate
     << ",box_lag=" << f.box_lag_steps;
  for (const Partition& p : f.partitions) {
    os << ",partition=" << p.from_step << ':' << p.to_step << ':';
    for (std::size_t i = 0; i < p.group.size(); ++i) os << (i ? "+" : "") << p.group[i];
  }
  for (const ProcessFault& p : f.processes) {
    os << (p.kind == ProcessFault::Kind::kCrash ? ",crash=" : ",hang=") << p.uav << '@'
       << p.from_step;
    if (p.to_step >= 0) os << ':' << p.to_step;
  }
  if (f.world_links) os << ",world";
  return os.str();
}

}  // namespace uavinspect::runtime
