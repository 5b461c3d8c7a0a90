#pragma once
/// @file results.hpp The results directory every runner writes (docs/results-format.md):
/// summary.json, timeseries.csv, targets.csv, facets.csv, cells_t0.json, object.off.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "uavinspect/mission.hpp"

namespace uavinspect {

/// One set-up stage as timed by the caller (wall clock: these figures differ run to run).
struct StageTime {
  std::string name;
  double wall_s = 0.0, cpu_s = 0.0;  ///< [s] wall and process CPU (user + system) time
  std::size_t items = 0;             ///< work items of the stage (0: a single step)
  std::string counts;                ///< what it produced, as reported
};

struct RunInfo {
  std::string runner = "in-process";  ///< or "distributed-lockstep", "distributed-realtime"
  double wall_seconds = 0.0;          ///< measured by the caller (the core never reads the clock)
  std::string error;                  ///< non-empty when the run ended on an error
  /// Set-up stages (World::build) as the caller timed them, and the peak resident memory
  /// (getrusage ru_maxrss) after set-up and at the end [KiB]; written to summary.json under
  /// "wall_setup" (machine-dependent, like wall_time_s) when `setup` is not empty.
  std::vector<StageTime> setup;
  long peak_rss_kib_setup = 0, peak_rss_kib_end = 0;
};

/// Writes every file of the results directory (created if missing). Each file is written to a
/// temporary name and renamed, so a reader never sees half a file. Throws InputError when the
/// directory cannot be written.
void write_results(const std::filesystem::path& dir, const World& world, const MissionResult& r,
                   const RunInfo& info);

/// summary.json's content, as a JSON text (also used by tests and the launcher).
std::string summary_json(const World& world, const MissionResult& r, const RunInfo& info);

}  // namespace uavinspect
