#pragma once
/// @file text.hpp How config values are written in messages and in YAML, and the one form of a
/// bad-input message: "FILE: KEY: value 'V': expected ...". Shared by the parser, the writer and
/// every component that checks a scenario (scenario, the runtime's command lines).
#include <cstddef>
#include <string>

#include "uavinspect/base/types.hpp"
#include "uavinspect/geometry/box.hpp"

namespace uavinspect::text {

/// Throws InputError("source: key: value 'value': expected expected").
[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& value,
                       const std::string& expected);
/// Shortest decimal text that reads back to exactly `v`.
std::string fmt(double v);
/// As fmt(), but integral values keep a ".0" so that the YAML reads as a real number.
std::string fmt_real(double v);
/// "[x, y, z]".
std::string fmt(const Vec3& v);
/// "{min: [..], max: [..]}".
std::string fmt(const Box& b);
/// "parent[i]".
std::string index_key(const std::string& parent, std::size_t i);
/// "true" / "false".
inline std::string yes_no(bool b) { return b ? "true" : "false"; }

}  // namespace uavinspect::text
