#pragma once
/// @file transport_cli.hpp The command-line options every DDS process shares (--domain, --qos,
/// --profile, --secure, --inject-loss, --inject-seed, --discovery-server), written once for the
/// agent and the world.
#include <CLI/CLI.hpp>

#include "uavinspect/dds/discovery_server.hpp"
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
  app.add_option("--discovery-server", t.discovery_server,
                 "discover the other processes through the Discovery Server at 127.0.0.1:PORT "
                 "(uavinspect run --discovery server starts one; docs/runtime.md)")
      ->check(CLI::Validator(
          [](std::string& v) {
            try {
              (void)discovery_server_port(v);
              return std::string();
            } catch (const InputError& e) {
              return std::string(e.what());
            }
          },
          "127.0.0.1:PORT"));
}

}  // namespace uavinspect::runtime
