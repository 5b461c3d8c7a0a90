#pragma once
/// @file sequence.hpp Loss and delay made visible: every writer numbers its samples per link
/// (PositionMsg, BitsetMsg per recipient, CommandMsg, StateMsg per UAV: `seq`, 1, 2, ...), and
/// each reader keeps, per link, how many samples arrived, how many never did (gaps in the
/// numbers) and how many arrived after a later one (late). docs/runtime.md, "Loss and delay".
#include <cstdint>
#include <map>
#include <set>
#include <string>

namespace uavinspect::runtime {

/// What one reader saw of one writer.
struct LinkCounters {
  std::int64_t received = 0;    ///< samples taken (duplicates included)
  std::int64_t gaps = 0;        ///< numbers skipped and not filled since (samples lost)
  std::int64_t late = 0;        ///< samples that arrived after one with a higher number
  std::int64_t duplicates = 0;  ///< a number seen twice
  std::int64_t filtered = 0;    ///< skipped numbers the reader judged filtered, not lost
  LinkCounters& operator+=(const LinkCounters& o);
};

/// Classifies the sequence numbers of one link as they arrive. The first number seen starts the
/// link (a reader that joins late does not count what came before; a lower one that arrives
/// after it is late). A late sample that fills a gap takes it back off `gaps`; gaps further back
/// than kWindow numbers stay counted.
class SequenceTracker {
 public:
  static constexpr std::uint32_t kWindow = 256;
  /// Returns the number of numbers skipped by `seq` (0 when in order, late or duplicate).
  std::uint32_t on(std::uint32_t seq, LinkCounters& c);
  /// The last `n` skipped numbers were filtered by the writer, not lost (positions outside the
  /// reader's box): moves them from `gaps` to `filtered`.
  void filtered(std::uint32_t n, LinkCounters& c);

 private:
  bool started_ = false;
  std::uint32_t high_ = 0, first_ = 0;
  std::set<std::uint32_t> missing_;
};

/// Links by peer id, for the figures of one reader and one topic.
using LinkTable = std::map<int, LinkCounters>;
/// The sum over a table.
LinkCounters total(const LinkTable& t);

}  // namespace uavinspect::runtime
