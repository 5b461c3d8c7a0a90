// uavinspect-agent: one UAV's controller as its own process (docs/runtime.md).
//   uavinspect-agent --config FILE --id I [--domain D] [--agents N] [--debug-log FILE] ...
// Its only inputs are its measured state (from the world simulator) and its Voronoi neighbours'
// positions and bitsets; its outputs are its command, position and bitset.
#include <CLI/CLI.hpp>

#include "dds_agent.hpp"
#include "uavinspect/dds/transport_cli.hpp"
#include "uavinspect/process/app.hpp"

int main(int argc, char** argv) {
  using namespace uavinspect;
  agent::AgentOptions o;
  CLI::App app{"uavinspect-agent: one UAV of the distributed inspection (Fast DDS)"};
  app.add_option("--config", o.config_file, "scenario YAML (docs/config.md)")->required();
  app.add_option("--id", o.id, "this UAV's id, 0..N-1")->required();
  runtime::add_transport_options(app, o.transport);
  app.add_option("--agents", o.agents, "override uavs.count (the first N start positions)")
      ->check(process::integer_in(1, kMaxUavs));
  app.add_option("--debug-log", o.debug_log,
                 "write each step's cell and every received bitset to this CSV file");
  app.add_option("--stats", o.stats_file,
                 "write the end-of-run counters to this JSON file (the launcher merges them into "
                 "runtime.json)");
  app.add_option("--startup-timeout", o.startup_timeout,
                 "wait this long for the world and the peers [s]")
      ->capture_default_str()
      ->check(uavinspect::process::positive_number());
  app.add_option("--ack-timeout", o.ack_timeout,
                 "lock-step wait for acknowledgements and for position replies [s]")
      ->capture_default_str()
      ->check(uavinspect::process::positive_number());
  process::add_lockstep_delivery(app, o.lockstep_delivery);
  std::string level = "info";
  process::add_log_level(app, level);
  if (const auto rc = process::parse(app, argc, argv, "uavinspect-agent")) return *rc;
  log::init("uavinspect-agent " + std::to_string(o.id), level);
  return process::run_app<agent::AgentApp>(o);
}
