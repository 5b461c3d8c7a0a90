#include "uavinspect/transport/sequence.hpp"

namespace uavinspect::runtime {

LinkCounters& LinkCounters::operator+=(const LinkCounters& o) {
  received += o.received;
  gaps += o.gaps;
  late += o.late;
  duplicates += o.duplicates;
  filtered += o.filtered;
  return *this;
}

std::uint32_t SequenceTracker::on(std::uint32_t seq, LinkCounters& c) {
  ++c.received;
  if (!started_) {
    started_ = true;
    high_ = first_ = seq;
    return 0;
  }
  if (seq < first_) {  // written before the first one seen, and overtaken by it
    ++c.late;
    return 0;
  }
  if (seq > high_) {
    const std::uint32_t skipped = seq - high_ - 1;
    for (std::uint32_t s = high_ + 1; s < seq && seq - s <= kWindow; ++s) missing_.insert(s);
    high_ = seq;
    while (!missing_.empty() && high_ - *missing_.begin() > kWindow) {
      missing_.erase(missing_.begin());
    }
    c.gaps += skipped;
    return skipped;
  }
  if (missing_.erase(seq) > 0) {
    ++c.late;
    --c.gaps;
  } else {
    ++c.duplicates;
  }
  return 0;
}

void SequenceTracker::filtered(std::uint32_t n, LinkCounters& c) {
  for (std::uint32_t s = high_ - 1; n > 0 && s > 0; --s, --n) {
    if (missing_.erase(s) == 0) break;
    --c.gaps;
    ++c.filtered;
  }
}

LinkCounters total(const LinkTable& t) {
  LinkCounters sum;
  for (const auto& [peer, c] : t) sum += c;
  return sum;
}

}  // namespace uavinspect::runtime
