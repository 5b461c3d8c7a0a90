#pragma once
/// @file observer.hpp The launcher's DDS reader: a participant like any other on the run's
/// domain that reads the world's mission status (progress line, dead agents) and its ground
/// truth for the live view (docs/topics.md, uavinspect/status and uavinspect/truth). It only
/// reads, so watching changes nothing in the mission.
#include <memory>
#include <vector>

#include "uavinspect/launcher/run_options.hpp"
#include "uavinspect/transport/messages.hpp"

namespace uavinspect::launcher {

class Observer {
 public:
  /// Joins `domain` with the options' QoS profile (already loaded); `agents` sizes the peers.
  Observer(const RunOptions& o, int domain, int agents);
  ~Observer();
  Observer(const Observer&) = delete;
  Observer& operator=(const Observer&) = delete;
  /// Appends what arrived since the last call, oldest first (truth only with --view).
  void take(std::vector<runtime::StatusMsg>& status, std::vector<runtime::TruthMsg>& truth);

 private:
  struct Entities;
  std::unique_ptr<Entities> e_;
};

}  // namespace uavinspect::launcher
