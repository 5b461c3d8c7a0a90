#pragma once
/// @file transport_cli.hpp The command-line options every DDS process shares (--domain, --qos,
/// --profile, --secure, --inject-loss, --inject-seed), written once for the agent and the world.
#include <CLI/CLI.hpp>

#include "uavinspect/dds/participant.hpp"
#include "uavinspect/process/app.hpp"

namespace uavinspect::runtime {

inline void add_transport_options(CLI::App& app, TransportOptions& t) {
  app.add_option("--domain", t.domain, "DDS domain id")
      ->capture_default_str()
      ->check(process::integer_in(0, kMaxDomain));
  app.add_option("--qos", t.qos_file,
                 "Fast DDS XML profile file (default: the compiled-in config/qos.xml)");
  app.add_option("--profile", t.profile, "participant profile")->capture_default_str();
  app.add_option("--secure", t.secure_dir,
                 "run with DDS Security from this fleet directory (uavinspect keys init; "
                 "docs/security.md)");
  app.add_option("--inject-loss", t.inject_loss,
                 "test only: drop this fraction of the datagrams sent, with Fast DDS's test UDP "
                 "transport instead of shared memory and UDP (docs/runtime.md)")
      ->check(process::non_negative_number())
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--inject-seed", t.inject_seed, "test only: seed of --inject-loss");
}

}  // namespace uavinspect::runtime
