#pragma once
/// @file live_view.hpp `uavinspect run --view [PORT]` (docs/viewer.md, "Live"): the viewer's
/// page served on 127.0.0.1 (LiveServer), fed with the frames LiveFeed makes from the world's
/// ground truth that the launcher's observer reads. Watching changes nothing in the mission: the
/// world publishes the same samples whether or not anyone reads them.
#include <filesystem>
#include <memory>
#include <string>

#include "uavinspect/launcher/live_feed.hpp"
#include "uavinspect/launcher/live_server.hpp"
#include "uavinspect/launcher/run_options.hpp"
#include "uavinspect/launcher/watch.hpp"
#include "uavinspect/scenario/scenario.hpp"

namespace uavinspect::launcher {

class LiveView {
 public:
  /// Makes the page and the stream's init event for `world` and binds o.view_port (InputError
  /// when it is taken); serving starts at once (the page waits for the mission's frames).
  LiveView(const std::shared_ptr<const Scenario>& world, const RunOptions& o);
  /// "http://127.0.0.1:PORT/"
  [[nodiscard]] std::string url() const { return server_.origin() + "/"; }
  void on_truth(const runtime::TruthMsg& m);
  /// Sends the end event (summary.json, or null when missing), waits up to 2 s for the open
  /// pages to receive it, and stops serving.
  void finish(const std::filesystem::path& summary_file);
  [[nodiscard]] const LiveFeed& feed() const { return feed_; }

 private:
  LiveServer server_;
  LiveFeed feed_;
};

}  // namespace uavinspect::launcher
