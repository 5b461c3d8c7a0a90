#pragma once
/// @file results.hpp The results directory every runner writes (docs/results-format.md):
/// summary.json, timeseries.csv, targets.csv, facets.csv, cells_t0.json, object.off.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "uavinspect/recorder/recorder.hpp"

namespace uavinspect {

struct RunInfo {
  std::string runner = "in-process";  ///< or "distributed-lockstep", "distributed-realtime"
  double wall_seconds = 0.0;          ///< measured by the caller (the core never reads the clock)
  std::string error;                  ///< non-empty when the run ended on an error
  /// In-process runs over a faulty bus: the clock mode and fault model, and what the bus did
  /// (summary.json "network"; left out when empty, so an ideal run's summary is unchanged).
  std::string network;
  std::map<std::string, std::int64_t> network_counters;
};

/// Writes every file of the results directory (created if missing). Each file is written to a
/// temporary name and renamed, so a reader never sees half a file. Throws InputError when the
/// directory cannot be written.
void write_results(const std::filesystem::path& dir, const Scenario& world, const MissionResult& r,
                   const RunInfo& info);

/// summary.json's content, as a JSON text (also used by tests and the launcher).
std::string summary_json(const Scenario& world, const MissionResult& r, const RunInfo& info);

}  // namespace uavinspect
