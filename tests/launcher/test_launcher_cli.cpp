// The `uavinspect` binary's command line: one entry point with git-style subcommands (sim, run,
// plot, view) whose aliases (uavinspect-sim, -plot, -view) are the same code, and every bad
// invocation of `uavinspect run` refused before anything starts: exit 2, one line naming the
// option, the value and what was expected, and no child process (no world.log).
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "files.hpp"

namespace uavinspect {
namespace {

namespace fs = std::filesystem;

const std::string kLauncher = UAVINSPECT_LAUNCHER_BIN;

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("uavinspect-cli-" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

fs::path config() {
  const fs::path c = scratch() / "short.yaml";
  test::write_file(c, "simulation:\n  time_limit: 1.0\n");
  return c;
}

test::Outcome launcher(const std::string& args) {
  return test::run_command("'" + kLauncher + "' " + args + " </dev/null");
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n' ? 1 : 0;
  return n;
}

TEST(LauncherCli, HelpListsTheSubcommandsAndEachOnesOptions) {
  const test::Outcome top = launcher("--help");
  EXPECT_EQ(top.exit_code, 0) << top.output;
  for (const char* sub : {"run", "sim", "plot", "view", "keys"}) {
    EXPECT_NE(top.output.find(std::string("  ") + sub), std::string::npos) << sub << "\n"
                                                                           << top.output;
  }
  const test::Outcome run = launcher("run --help");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  for (const char* opt : {"--agents", "--mode", "--view", "--log-level", "--world-arg"}) {
    EXPECT_NE(run.output.find(opt), std::string::npos) << opt << "\n" << run.output;
  }
  const test::Outcome sim = launcher("sim --help");
  EXPECT_EQ(sim.exit_code, 0);
  EXPECT_NE(sim.output.find("--faults"), std::string::npos) << sim.output;
  EXPECT_NE(launcher("view --help").output.find("--three"), std::string::npos);
  EXPECT_NE(launcher("plot --help").output.find("--label"), std::string::npos);
}

TEST(LauncherCli, TheAliasesRunTheSameCode) {
  // The embedded default config, once through each entry point.
  const test::Outcome sub = launcher("sim --print-default-config");
  const test::Outcome alias =
      test::run_command(std::string("'") + UAVINSPECT_SIM_EXE + "' --print-default-config");
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_EQ(alias.exit_code, 0);
  EXPECT_EQ(sub.output, alias.output);
  EXPECT_NE(sub.output.find("uavs:"), std::string::npos) << sub.output;
  // The same error text and code for a bad command line of one tool under both names.
  const test::Outcome bad_sub = launcher("view");
  const test::Outcome bad_alias = test::run_command(std::string("'") + UAVINSPECT_VIEW_EXE + "'");
  EXPECT_EQ(bad_sub.exit_code, 2);
  EXPECT_EQ(bad_alias.exit_code, 2);
  EXPECT_NE(bad_sub.output.find("run_dir is required"), std::string::npos) << bad_sub.output;
  EXPECT_NE(bad_alias.output.find("run_dir is required"), std::string::npos) << bad_alias.output;
  EXPECT_NE(bad_sub.output.find("(run uavinspect view --help)"), std::string::npos)
      << bad_sub.output;
}

/// A TCP port on 127.0.0.1 held by this process for the test's life.
class HeldPort {
 public:
  HeldPort() {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    socklen_t len = sizeof a;
    if (bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || listen(fd_, 1) != 0 ||
        getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
      ADD_FAILURE() << "cannot hold a port";
    }
    port_ = ntohs(a.sin_port);
  }
  ~HeldPort() { close(fd_); }
  [[nodiscard]] int port() const { return port_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

struct Bad {
  std::string args;      // after "run CONFIG --out DIR"
  std::string expected;  // in the one line
};

TEST(LauncherCli, EveryBadInvocationOfRunExitsTwoWithOneLineBeforeAnythingStarts) {
  const HeldPort held;
  const fs::path file = scratch() / "a-file";
  test::write_file(file, "x");
  const std::vector<Bad> table = {
      {"--agents 0", "--agents: value '0': expected an integer >= 1"},
      {"--agents -3", "--agents: value '-3': expected an integer >= 1"},
      {"--agents many", "--agents: value 'many': expected an integer >= 1"},
      {"--mode fast", "--mode: fast not in {lockstep,realtime}"},
      {"--dynamics rocket", "--dynamics: rocket not in {double-integrator,quadrotor}"},
      {"--lockstep-delivery fast", "--lockstep-delivery: fast not in {acknowledged,ordered}"},
      {"--rate 0", "--rate: value '0': expected a number > 0"},
      {"--step-timeout -1", "--step-timeout: value '-1': expected a number > 0"},
      {"--startup-timeout nan", "--startup-timeout: value 'nan': expected a number > 0"},
      {"--heartbeat-timeout 0", "--heartbeat-timeout: value '0': expected a number > 0"},
      {"--stall-window -2", "--stall-window: value '-2': expected a number >= 0"},
      {"--kill-timeout x", "--kill-timeout: value 'x': expected a number >= 0"},
      {"--progress-interval 0", "--progress-interval: value '0': expected a number > 0"},
      {"--domain 999", "--domain: value '999': expected an integer in [0, 232]"},
      {"--domain -1", "--domain: value '-1': expected an integer >= 0"},
      {"--log-level loud", "--log-level: loud not in {trace,debug,info,warn,error,off}"},
      {"--view 70000", "--view: Value 70000 not in range 0 to 65535"},
      {"--view " + std::to_string(held.port()), "--view: value '" + std::to_string(held.port()) +
                                                    "': expected a free TCP port on 127.0.0.1"},
      {"--world-bin /no/such/world",
       "--world-bin: value '/no/such/world': expected an executable file"},
      {"--agent-bin " + file.string(),
       "--agent-bin: value '" + file.string() + "': expected an executable file"},
      {"--qos /no/such/qos.xml",
       "--qos: value '/no/such/qos.xml': expected a readable Fast DDS XML profile file"},
      {"--profile nope", "--profile: value 'nope': expected a participant profile"},
      {"--bogus", "The following argument was not expected: --bogus"},
      {"--discovery maybe", "--discovery: maybe not in {simple,server,auto}"},
      {"--discovery server --profile uavinspect_multihost",
       "--discovery: value 'server': expected simple or auto with --profile uavinspect_multihost"},
      {"--discovery server --secure /no/such/fleet",
       "--discovery: value 'server': expected simple or auto with --secure"},
      {"--secure /no/such/fleet", "/no/such/fleet"},
  };
  const fs::path cfg = config();
  for (const Bad& b : table) {
    const fs::path out = scratch() / "out";
    fs::remove_all(out);
    const test::Outcome o =
        launcher("run " + test::q(cfg) + " --out " + test::q(out) + " " + b.args);
    EXPECT_EQ(o.exit_code, 2) << b.args << "\n" << o.output;
    EXPECT_NE(o.output.find(b.expected), std::string::npos) << b.args << "\n" << o.output;
    EXPECT_EQ(lines(o.output), 1U) << b.args << "\n" << o.output;
    EXPECT_FALSE(fs::exists(out / "logs" / "world.log")) << b.args << ": a child was started";
  }
  // The results directory: under a regular file, it cannot be made; found before the mission.
  const test::Outcome o = launcher("run " + test::q(cfg) + " --out " + test::q(file / "out"));
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("--out: value '" + (file / "out").string() +
                          "': expected a writable directory"),
            std::string::npos)
      << o.output;
  EXPECT_EQ(lines(o.output), 1U) << o.output;
  // A missing config and no config at all.
  const test::Outcome missing =
      launcher("run /no/such/config.yaml --out " + test::q(scratch() / "o2"));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("/no/such/config.yaml"), std::string::npos) << missing.output;
  EXPECT_EQ(lines(missing.output), 1U) << missing.output;
  const test::Outcome none = launcher("run");
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_NE(none.output.find("config is required (run uavinspect run --help)"), std::string::npos)
      << none.output;
  const test::Outcome nothing = launcher("");
  EXPECT_EQ(nothing.exit_code, 2) << nothing.output;
  EXPECT_EQ(lines(nothing.output), 1U) << nothing.output;
  fs::remove_all(scratch());
}

// `uavinspect keys init` (docs/security.md): writes a fleet once, then is a no-op; refuses a
// directory that is not a valid fleet without --force; bad arguments exit 2 with one line.
TEST(LauncherCli, KeysInitIsIdempotentRefusesToOverwriteWithoutForceAndChecksItsArguments) {
  const fs::path dir = scratch() / "fleet";
  fs::remove_all(dir);
  const test::Outcome first = launcher("keys init " + test::q(dir) + " --agents 2");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("wrote 20 files"), std::string::npos) << first.output;
  EXPECT_TRUE(fs::exists(dir / "uav-1" / "cert.pem"));
  const test::Outcome again = launcher("keys init " + test::q(dir) + " --agents 2");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("nothing to do"), std::string::npos) << again.output;
  // A broken fleet (its CA certificate overwritten): refused, named, left as it was; --force makes
  // a new one.
  test::write_file(dir / "ca.pem", "not a certificate\n");
  const test::Outcome refused = launcher("keys init " + test::q(dir) + " --agents 2");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--force"), std::string::npos) << refused.output;
  EXPECT_EQ(lines(refused.output), 1U) << refused.output;
  EXPECT_EQ(test::read_file(dir / "ca.pem"), "not a certificate\n");
  const test::Outcome forced = launcher("keys init " + test::q(dir) + " --agents 2 --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_NE(test::read_file(dir / "ca.pem"), "not a certificate\n");
  for (const char* bad : {"keys", "keys init", "keys init DIR", "keys init DIR --agents 0",
                          "keys init DIR --agents 2 --days 0"}) {
    const test::Outcome o = launcher(bad);
    EXPECT_EQ(o.exit_code, 2) << bad << "\n" << o.output;
    EXPECT_EQ(lines(o.output), 1U) << bad << "\n" << o.output;
  }
}

}  // namespace
}  // namespace uavinspect
