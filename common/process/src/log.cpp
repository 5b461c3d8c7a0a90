#include "uavinspect/process/log.hpp"

#include <spdlog/sinks/stdout_sinks.h>

#include "uavinspect/base/types.hpp"

namespace uavinspect::log {
namespace {

spdlog::level::level_enum level_of(const std::string& name) {
  for (const auto l : {spdlog::level::trace, spdlog::level::debug, spdlog::level::info,
                       spdlog::level::warn, spdlog::level::err, spdlog::level::off}) {
    const auto text = spdlog::level::to_string_view(l);
    // kLevels' names: spdlog calls two of them "warning" and "error" in its own text.
    if (name == std::string(text.data(), text.size()) ||
        (l == spdlog::level::err && name == "error") ||
        (l == spdlog::level::warn && name == "warn")) {
      return l;
    }
  }
  throw InputError("--log-level: value '" + name + "': expected one of " + kLevels);
}

std::string pattern(const std::string& role) {
  // spdlog's pattern language: %H:%M:%S.%e time, %l level; the role is literal text.
  std::string escaped;
  for (const char c : role) escaped += c == '%' ? std::string("%%") : std::string(1, c);
  return "[%H:%M:%S.%e] [" + escaped + "] [%l] %v";
}

}  // namespace

void init(const std::string& role, const std::string& level) {
  const auto l = level_of(level);
  auto logger = spdlog::stderr_logger_mt("uavinspect");
  logger->set_pattern(pattern(role));
  logger->set_level(l);
  logger->flush_on(spdlog::level::trace);  // every line at once: the launcher prefixes them live
  spdlog::set_default_logger(logger);
}

void set_role(const std::string& role) { spdlog::default_logger()->set_pattern(pattern(role)); }

}  // namespace uavinspect::log
