#pragma once
/// @file watch.hpp The launcher's view of a mission from the world's status topic
/// (docs/runtime.md, "With the launcher"): who is alive, the agents the world newly declared
/// dead, and the progress line. No DDS here: the launcher feeds it what its status reader took.
#include <cstdint>
#include <string>
#include <vector>

#include "uavinspect/transport/messages.hpp"

namespace uavinspect::launcher {

class MissionWatch {
 public:
  explicit MissionWatch(int agents);

  /// Takes one mission status. Returns a line for each agent it shows newly dead ("agent 2
  /// declared dead by the world at t = 4.20 s"); the alive mask of a waiting world is ignored.
  std::vector<std::string> on_status(const runtime::StatusMsg& s);

  [[nodiscard]] bool has_status() const { return has_status_; }
  [[nodiscard]] const runtime::StatusMsg& last() const { return last_; }
  [[nodiscard]] const std::vector<std::uint8_t>& alive() const { return alive_; }
  [[nodiscard]] int alive_count() const;
  /// Simulated over wall seconds of the world's clock (0 before the first step).
  [[nodiscard]] double real_time_factor() const;
  /// "[launcher] t = 12.35 s | 46.2 % inspected | agents alive 5/5 | real-time factor 1.02x"
  [[nodiscard]] std::string progress_line() const;

 private:
  std::vector<std::uint8_t> alive_;
  runtime::StatusMsg last_;
  bool has_status_ = false;
};

}  // namespace uavinspect::launcher
