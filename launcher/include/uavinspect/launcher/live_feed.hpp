#pragma once
/// @file live_feed.hpp The live view's frames (docs/viewer.md, "Live frames") from the world's
/// ground-truth samples (topic uavinspect/truth), without DDS or HTTP: one `frame` event's JSON
/// per sample, with the Voronoi cells of the true positions every kCellsSeriesStride s of
/// simulated time (as cells_series.json has them), each agent's status and the real-time factor.
#include <cstdint>
#include <string>

#include "uavinspect/geometry/box.hpp"
#include "uavinspect/transport/messages.hpp"

namespace uavinspect::launcher {

class LiveFeed {
 public:
  LiveFeed(const Box& region, int uavs);

  /// The frame for `m`: {"t", "step", "completeness", "H" (null before the first step), "p",
  /// "inspected": [[target, uav, t], ...], "cells" (when a new cells slot began), "agents":
  /// [{"alive", "lost"}, ...], "rtf", "missed"}. "missed" counts the samples and first
  /// inspections this feed never received so far (gaps in seq and first_event).
  std::string frame(const runtime::TruthMsg& m);

  [[nodiscard]] std::uint64_t missed_samples() const { return missed_samples_; }
  [[nodiscard]] std::uint64_t missed_events() const { return missed_events_; }

 private:
  Box region_;
  int uavs_;
  std::uint64_t next_seq_ = 0, missed_samples_ = 0, missed_events_ = 0;
  std::uint32_t next_event_ = 0;
  double cells_slot_ = -1.0;  ///< the kCellsSeriesStride slot of the last cells sent
};

}  // namespace uavinspect::launcher
