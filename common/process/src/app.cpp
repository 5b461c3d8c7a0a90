#include "uavinspect/process/app.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace uavinspect::process {

namespace {

CLI::Validator number_check(bool allow_zero) {
  const char* expected = allow_zero ? "a number >= 0" : "a number > 0";
  return CLI::Validator(
      [allow_zero, expected](std::string& text) -> std::string {
        std::size_t used = 0;
        double v = 0.0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        const bool ok = used == text.size() && std::isfinite(v) && (allow_zero ? v >= 0 : v > 0);
        return ok ? std::string() : "value '" + text + "': expected " + expected;
      },
      allow_zero ? "NUMBER >= 0" : "NUMBER > 0");
}

}  // namespace

CLI::Validator integer_in(long long lo, long long hi) {
  const std::string expected =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, expected](std::string& text) -> std::string {
        std::size_t used = 0;
        long long v = 0;
        try {
          v = std::stoll(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        const bool ok = !text.empty() && used == text.size() && v >= lo && v <= hi;
        return ok ? std::string() : "value '" + text + "': expected " + expected;
      },
      "INTEGER in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator positive_number() { return number_check(false); }
CLI::Validator non_negative_number() { return number_check(true); }

void add_log_level(CLI::App& app, std::string& level) {
  app.add_option("--log-level", level, std::string("log level: ") + log::kLevels)
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
}

std::optional<int> parse(CLI::App& app, int argc, char** argv, const std::string& prog) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::fputs((app.version() + "\n").c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s (run %s --help)\n", prog.c_str(), e.what(), prog.c_str());
    return kExitInput;
  }
  return std::nullopt;
}

}  // namespace uavinspect::process
