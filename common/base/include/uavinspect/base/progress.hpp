#pragma once
/// @file progress.hpp Set-up progress from the core to whoever shows it. The core calls
/// these at stage boundaries and every few work items; it never reads a clock, so progress
/// cannot change a result. An implementation (e.g. the tools' stderr reporter) may time stages.
#include <cstddef>
#include <string>

namespace uavinspect {

class SetupProgress {
 public:
  virtual ~SetupProgress() = default;
  /// Stage `name` starts; `total` work items (0 when it is a single step).
  virtual void begin(const std::string& name, std::size_t total) = 0;
  /// `done` of the current stage's `total` items are finished. Called often; throttle output.
  virtual void advance(std::size_t done) = 0;
  /// The current stage ended; `counts` says in one line what it produced.
  virtual void end(const std::string& counts) = 0;
};

}  // namespace uavinspect
