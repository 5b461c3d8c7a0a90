#pragma once
/// @file app.hpp What every binary's main() shares: a command line whose errors exit 2 with one
/// line, the log, signals handled in a thread, and one way to run an application object and map
/// its outcome to an exit code.
#include <CLI/CLI.hpp>
#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "uavinspect/base/types.hpp"
#include "uavinspect/process/log.hpp"
#include "uavinspect/process/signals.hpp"

namespace uavinspect::process {

/// Exit codes every binary shares (each adds its own above 2).
inline constexpr int kExitInternal = 1;
inline constexpr int kExitInput = 2;

/// Adds --log-level (one of log::kLevels, checked by the parser) to `app`; its value goes to
/// `level` (default: what it holds, normally "info").
void add_log_level(CLI::App& app, std::string& level);

/// Adds --lockstep-delivery (acknowledged or ordered; docs/runtime.md, "Lock-step") to `app`,
/// for the agent and the launcher alike; its value goes to `delivery`.
void add_lockstep_delivery(CLI::App& app, std::string& delivery);

/// Option checks whose messages read like the config's: "value 'x': expected a number > 0".
CLI::Validator positive_number();
CLI::Validator non_negative_number();
/// "value 'x': expected an integer in [lo, hi]".
CLI::Validator integer_in(long long lo, long long hi);
/// "value 'x': expected an integer >= lo".
CLI::Validator integer_at_least(long lo);

/// Parses the command line. Returns nothing when the program should go on; 0 after --help; 2
/// after a bad command line, with one line "PROG: error: ... (run PROG [SUBCOMMAND] --help)" on
/// stderr (CLI11's own codes, 104-109, are not the documented ones).
std::optional<int> parse(CLI::App& app, int argc, char** argv, const std::string& prog);

/// This process's peak resident memory [KiB] (getrusage ru_maxrss; 0 if it fails).
long peak_rss_kib();

/// Stops `app`, telling it the signal when it has a stop(int).
template <class App>
void stop_app(App& app, int signal) {
  if constexpr (requires { app.stop(signal); }) {
    app.stop(signal);
  } else {
    app.stop();
  }
}

/// Runs an application: `App(options)` is made after the signal thread exists (so every later
/// thread, Fast DDS's included, inherits the blocked mask), a SIGINT or SIGTERM calls its
/// stop(signal) or stop(), and run()'s value is the exit code (128 + the signal after one).
/// InputError exits 2 and any other exception 1, each with one line in the log.
template <class App, class Options>
int run_app(const Options& options) {
  std::unique_ptr<App> a;
  std::atomic<App*> running{nullptr};  // what the signal thread may stop
  runtime::SignalWatcher signals([&running](int sig) {
    if (auto* p = running.load()) stop_app(*p, sig);
  });
  try {
    a = std::make_unique<App>(options);
    running.store(a.get());
    if (signals.received() != 0) stop_app(*a, signals.received());  // a signal during start-up
    const int rc = a->run();
    running.store(nullptr);
    if (signals.received() != 0) return 128 + signals.received();
    return rc;
  } catch (const InputError& e) {
    running.store(nullptr);
    spdlog::error("{}", e.what());
    return kExitInput;
  } catch (const std::exception& e) {
    running.store(nullptr);
    spdlog::critical("internal error: {}", e.what());
    return kExitInternal;
  }
}

}  // namespace uavinspect::process
