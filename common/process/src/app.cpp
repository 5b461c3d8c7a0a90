#include "uavinspect/process/app.hpp"

#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace uavinspect::process {

long peak_rss_kib() {
  rusage u{};
  return getrusage(RUSAGE_SELF, &u) == 0 ? u.ru_maxrss : 0;  // KiB on Linux
}

namespace {

/// A validator of one value: `parse(text, used)` reads it (throwing on no number) and sets how
/// many characters it used; `ok` judges it. Message: "value 'x': expected EXPECTED".
template <class T, class Parse, class Ok>
CLI::Validator value_check(const std::string& expected, const std::string& name, Parse parse,
                           Ok ok) {
  return CLI::Validator(
      [expected, parse, ok](std::string& text) -> std::string {
        std::size_t used = 0;
        T v{};
        try {
          v = parse(text, used);
        } catch (const std::exception&) {
          used = 0;
        }
        const bool good = !text.empty() && used == text.size() && ok(v);
        return good ? std::string() : "value '" + text + "': expected " + expected;
      },
      name);
}

CLI::Validator number_check(bool allow_zero) {
  return value_check<double>(
      allow_zero ? "a number >= 0" : "a number > 0", allow_zero ? "NUMBER >= 0" : "NUMBER > 0",
      [](const std::string& t, std::size_t& used) { return std::stod(t, &used); },
      [allow_zero](double v) { return std::isfinite(v) && (allow_zero ? v >= 0 : v > 0); });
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

CLI::Validator integer_at_least(long lo) {
  return value_check<long>(
      "an integer >= " + std::to_string(lo), "INTEGER >= " + std::to_string(lo),
      [](const std::string& t, std::size_t& used) { return std::stol(t, &used); },
      [lo](long v) { return v >= lo; });
}

void add_log_level(CLI::App& app, std::string& level) {
  app.add_option("--log-level", level, std::string("log level: ") + log::kLevels)
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
}

void add_lockstep_delivery(CLI::App& app, std::string& delivery) {
  app.add_option("--lockstep-delivery", delivery,
                 "how an agent knows a lock-step step's samples arrived: acknowledged (waits for "
                 "every reader) or ordered (no wait, trusting shared memory's order; late samples "
                 "counted; measured to fail at 50 agents, docs/runtime.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"acknowledged", "ordered"}));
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
    // The help to read is the subcommand's, when one was named ("uavinspect run --help").
    std::string help = prog;
    for (const CLI::App* a = &app; !a->get_subcommands().empty();) {
      a = a->get_subcommands().front();
      help += " " + a->get_name();
    }
    std::fprintf(stderr, "%s: error: %s (run %s --help)\n", prog.c_str(), e.what(), help.c_str());
    return kExitInput;
  }
  return std::nullopt;
}

}  // namespace uavinspect::process
