// uavinspect-view: writes one self-contained HTML page that shows a results directory in 3D
// (docs/viewer.md). The work is in tools/viewer/ (a library, so that other commands can call
// it); this file is the command line.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "uavinspect/process/app.hpp"
#include "uavinspect/base/types.hpp"
#include "viewer.hpp"

int main(int argc, char** argv) {
  namespace viewer = uavinspect::viewer;
  CLI::App app{
      "uavinspect-view: one self-contained HTML page (opens from disk, no network) showing a\n"
      "results directory in 3D: mesh, targets, trajectories, Voronoi cells over time."};
  std::string run_dir, out, three = viewer::kDefaultThreeDir.string();
  app.add_option("run_dir", run_dir, "results directory (uavinspect-sim --out)")->required();
  app.add_option("-o,--out", out, "the page to write (default: RUN_DIR/view.html)");
  app.add_option("--three", three, "three.js r111 folder (Debian libjs-three)")
      ->capture_default_str();
  if (const auto rc = uavinspect::process::parse(app, argc, argv, "uavinspect-view")) return *rc;
  try {
    const auto written = viewer::write_viewer({run_dir, out, three});
    std::cout << written.string() << "\n";
    return 0;
  } catch (const uavinspect::InputError& e) {
    std::cerr << "uavinspect-view: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "uavinspect-view: error: " << e.what() << "\n";
    return 1;
  }
}
