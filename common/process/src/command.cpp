#include "uavinspect/process/command.hpp"

#include "uavinspect/process/app.hpp"

namespace uavinspect::process {

int run_alone(const Command& c, int argc, char** argv) {
  CLI::App app{c.alias + ": " + c.summary};
  const std::function<int()> go = c.define(app);
  if (const auto rc = parse(app, argc, argv, c.alias)) return *rc;
  return go();
}

int run_subcommands(const std::string& prog, const std::string& about,
                    const std::vector<Command>& commands, int argc, char** argv) {
  CLI::App app{about};
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, std::function<int()>>> subs;
  for (const Command& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.summary);
    subs.emplace_back(sub, c.define(*sub));
  }
  if (const auto rc = parse(app, argc, argv, prog)) return *rc;
  for (const auto& [sub, go] : subs) {
    if (sub->parsed()) return go();
  }
  return kExitInternal;  // require_subcommand(1) makes this unreachable
}

}  // namespace uavinspect::process
