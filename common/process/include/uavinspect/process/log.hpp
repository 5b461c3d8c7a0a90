#pragma once
/// @file log.hpp The binaries' log: spdlog on stderr, one line per message, each naming the
/// process's role and id ("[12:00:01.234] [uavinspect-agent 3] [warning] ..."), at the level the
/// --log-level option of every binary sets. The core does not log: it returns values.
#include <spdlog/spdlog.h>

#include <string>

namespace uavinspect::log {

/// The names --log-level accepts, lowest first: trace, debug, info, warn, error, off.
inline constexpr const char* kLevels = "trace, debug, info, warn, error, off";

/// Sets up the default logger for `role` (e.g. "uavinspect-agent 3") at `level`. Throws
/// InputError("--log-level: value 'x': expected one of ...") for an unknown level.
void init(const std::string& role, const std::string& level = "info");
/// Renames the process in every later line (an agent learns its id after parsing).
void set_role(const std::string& role);

}  // namespace uavinspect::log
