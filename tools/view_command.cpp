// `uavinspect view` (alias uavinspect-view): writes one self-contained HTML page that shows a
// results directory in 3D (docs/viewer.md). The work is in tools/viewer/ (a library, which the
// launcher's live view uses too); this file is the command line.
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "uavinspect/base/types.hpp"
#include "viewer.hpp"

namespace uavinspect::tools {

process::Command view_command() {
  return {"view", "uavinspect-view",
          "one self-contained HTML page (opens from disk, no network) showing a results "
          "directory in 3D: mesh, targets, trajectories, Voronoi cells over time",
          [](CLI::App& app) -> std::function<int()> {
            struct Args {
              std::string run_dir, out, three = viewer::kDefaultThreeDir.string();
            };
            auto a = std::make_shared<Args>();
            app.add_option("run_dir", a->run_dir, "results directory (uavinspect sim --out)")
                ->required();
            app.add_option("-o,--out", a->out, "the page to write (default: RUN_DIR/view.html)");
            app.add_option("--three", a->three, "three.js r111 folder (Debian libjs-three)")
                ->capture_default_str();
            return [a] {
              return report_errors("uavinspect-view", [&] {
                const auto written = viewer::write_viewer({a->run_dir, a->out, a->three});
                std::cout << written.string() << "\n";
                return 0;
              });
            };
          }};
}

}  // namespace uavinspect::tools
