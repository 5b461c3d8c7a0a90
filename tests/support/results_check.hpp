#pragma once
/// @file results_check.hpp Whether a results directory is complete and readable
/// (docs/results-format.md): every file there, none half-written, every file parsed, and the
/// files agreeing with each other and with summary.json. Used on directories of runs that were
/// stopped from outside (partial results).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "files.hpp"

namespace uavinspect::test {

/// The rows of a CSV file with a header line, split at commas (as text).
inline std::vector<std::vector<std::string>> csv_rows(const std::filesystem::path& f,
                                                      std::string* header = nullptr) {
  std::istringstream in(read_file(f));
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);
  if (header != nullptr) *header = line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::istringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) row.push_back(cell);
    rows.push_back(std::move(row));
  }
  return rows;
}

/// Checks the directory (gtest failures) and returns its summary.json (null when unreadable).
inline nlohmann::json check_results_dir(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  for (const char* f : {"summary.json", "timeseries.csv", "targets.csv", "facets.csv",
                        "cells_t0.json", "cells_series.json", "object.off"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << dir << ": no " << f;
  }
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_NE(e.path().extension(), ".tmp") << "half-written file left: " << e.path();
  }
  const nlohmann::json s = nlohmann::json::parse(read_file(dir / "summary.json"), nullptr, false);
  if (s.is_discarded()) {
    ADD_FAILURE() << dir << ": summary.json does not parse";
    return nullptr;
  }
  const auto n = s["uav_count"].get<std::size_t>();
  const auto steps = s["steps"].get<std::int64_t>();
  const auto series = csv_rows(dir / "timeseries.csv");
  // One row per step 0 .. steps-1 and one for the end (docs/results-format.md).
  EXPECT_EQ(series.size(), static_cast<std::size_t>(steps + 1));
  for (const auto& row : series) EXPECT_EQ(row.size(), 3 + 9 * n);
  if (!series.empty()) {
    EXPECT_NEAR(std::stod(series.back()[0]), s["end_time_s"].get<double>(), 1e-9);
    EXPECT_NEAR(100.0 * std::stod(series.back()[1]), s["completeness_percent"].get<double>(), 1e-9);
  }
  const auto targets = csv_rows(dir / "targets.csv");
  EXPECT_EQ(targets.size(), s["targets"].get<std::size_t>());
  std::size_t inspected = 0;
  for (const auto& row : targets) {
    EXPECT_EQ(row.size(), 14u);
    if (row.size() == 14u && std::stod(row[11]) >= 0) ++inspected;
  }
  if (!targets.empty()) {
    EXPECT_NEAR(100.0 * static_cast<double>(inspected) / static_cast<double>(targets.size()),
                s["completeness_percent"].get<double>(), 1e-9);
  }
  EXPECT_FALSE(csv_rows(dir / "facets.csv").empty());
  const auto cells = nlohmann::json::parse(read_file(dir / "cells_t0.json"), nullptr, false);
  EXPECT_TRUE(!cells.is_discarded() && cells.size() == n) << "cells_t0.json";
  const auto frames = nlohmann::json::parse(read_file(dir / "cells_series.json"), nullptr, false);
  EXPECT_TRUE(!frames.is_discarded() && !frames["frames"].empty() &&
              frames["frames"].back()["row"].get<std::size_t>() + 1 == series.size())
      << "cells_series.json";
  EXPECT_EQ(read_file(dir / "object.off").rfind("OFF\n", 0), 0u) << "object.off";
  return s;
}

}  // namespace uavinspect::test
