// uavinspect: the one entry point (docs/runtime.md), git-style:
//   uavinspect run CONFIG [--agents N] [--mode lockstep|realtime] [--out DIR] [--view [PORT]] ...
//   uavinspect sim [CONFIG] [--out DIR] ...     (= uavinspect-sim)
//   uavinspect plot RUN_DIR... [--out DIR]      (= uavinspect-plot)
//   uavinspect view RUN_DIR [--out FILE.html]   (= uavinspect-view)
// `uavinspect --help` lists the subcommands, `uavinspect NAME --help` gives one's options. Each
// subcommand is a process::Command defined once (the aliases run the same ones); a new one (e.g.
// `keys`) is one more entry in the list below.
#include <memory>

#include "commands.hpp"
#include "launch.hpp"
#include "uavinspect/process/app.hpp"

namespace {

using namespace uavinspect;

/// `uavinspect run`: the distributed mission (launch.hpp).
process::Command run_command() {
  return {"run", "", "start the world simulator and the agents over Fast DDS, wait for the end",
          [](CLI::App& app) -> std::function<int()> {
            auto o = std::make_shared<launcher::RunOptions>();
            auto view = std::make_shared<CLI::Option*>(nullptr);
            launcher::add_run_options(app, *o, *view);
            return [o, view] {
              o->view = (*view)->count() > 0;
              try {
                log::init("uavinspect", o->log_level);
                launcher::Launch launch(*o);
                return launch.run();
              } catch (const InputError& e) {
                spdlog::error("{}", e.what());
                return process::kExitInput;
              } catch (const std::exception& e) {
                spdlog::critical("internal error: {}", e.what());
                return process::kExitInternal;
              }
            };
          }};
}

}  // namespace

int main(int argc, char** argv) {
  return process::run_subcommands(
      "uavinspect",
      "uavinspect: multi-UAV inspection of a 3D structure (docs/runtime.md, docs/viewer.md)",
      {run_command(), tools::sim_command(), tools::plot_command(), tools::view_command()}, argc,
      argv);
}
