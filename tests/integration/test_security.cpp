// Issue 13: only the fleet may speak. The fleet directory (keys_init, check_identity) on its own,
// then real missions over Fast DDS on loopback, each on its own domain with every process killed
// at the end: a secured lock-step run equals the unsecured and the in-process one; a rogue
// without a certificate discovers and changes nothing; a rogue with an agent's identity cannot
// speak for another agent; unsecured, the plausibility checks reject its forgeries and the
// mission completes; a capture of a secured run holds no plaintext.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string_view>
#include <thread>
#include <unordered_set>

#include "runtime_fixtures.hpp"
#include "uavinspect/config/config.hpp"
#include "uavinspect/dds/security.hpp"
#include "uavinspect/mission/mission.hpp"
#include "uavinspect/recorder/results.hpp"

namespace uavinspect {
namespace {

using namespace uavinspect::it;
namespace fs = std::filesystem;
using runtime::check_identity;
using runtime::keys_init;
using runtime::KeysOptions;

const std::string kRogue = UAVINSPECT_ROGUE_BIN;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

unsigned mode_of(const fs::path& p) {
  struct stat st {};
  ::stat(p.c_str(), &st);
  return st.st_mode & 07777u;
}

KeysOptions fleet(const fs::path& dir, int agents) {
  KeysOptions o;
  o.dir = dir;
  o.agents = agents;
  return o;
}

TEST(Keys, InitMakesAFleetEveryIdentityAcceptsWithPrivateKeysOfMode0600) {
  TempDir tmp("keys-init");
  const fs::path dir = tmp.path() / "fleet";
  const runtime::KeysReport r = keys_init(fleet(dir, 3));
  // CA (2) + governance (2) + 5 identities x 4 files.
  EXPECT_EQ(r.created.size(), 24u);
  EXPECT_NO_THROW(runtime::check_fleet(dir, 3));
  EXPECT_EQ(mode_of(dir), 0700u);
  EXPECT_EQ(mode_of(dir / "ca.key"), 0600u);
  for (const char* id : {"world", "launcher", "uav-0", "uav-1", "uav-2"}) {
    EXPECT_EQ(mode_of(dir / id / "key.pem"), 0600u) << id;
    EXPECT_EQ(mode_of(dir / id), 0700u) << id;
  }
  // Agent 1 may write only into its own partition, and read the world's and the agents'.
  const std::string perm = slurp(dir / "uav-1" / "permissions.xml");
  EXPECT_NE(perm.find("<subject_name>CN=uav-1,O=uavinspect</subject_name>"), std::string::npos);
  EXPECT_NE(perm.find("<partition>uav-1</partition></partitions>\n        </publish>"),
            std::string::npos)
      << perm;
  EXPECT_EQ(perm.find("<partition>uav-0</partition>"), std::string::npos);
}

TEST(Keys, InitIsIdempotentAndAddsOnlyTheMissingIdentities) {
  TempDir tmp("keys-idem");
  const fs::path dir = tmp.path() / "fleet";
  keys_init(fleet(dir, 2));
  const std::string ca = slurp(dir / "ca.pem"), cert = slurp(dir / "uav-1" / "cert.pem");
  EXPECT_TRUE(keys_init(fleet(dir, 2)).created.empty());
  EXPECT_EQ(runtime::keys_init_command(fleet(dir, 2)), 0);  // what `uavinspect keys init` runs
  EXPECT_EQ(slurp(dir / "ca.pem"), ca);
  // A larger team: the two new agents, signed by the same CA; nothing else is touched.
  const runtime::KeysReport more = keys_init(fleet(dir, 4));
  ASSERT_EQ(more.created.size(), 8u);
  for (const std::string& f : more.created) {
    EXPECT_TRUE(f.rfind("uav-2/", 0) == 0 || f.rfind("uav-3/", 0) == 0) << f;
  }
  EXPECT_EQ(slurp(dir / "ca.pem"), ca);
  EXPECT_EQ(slurp(dir / "uav-1" / "cert.pem"), cert);
  EXPECT_NO_THROW(runtime::check_fleet(dir, 4));
}

TEST(Keys, InitRefusesToOverwriteAnInvalidFleetWithoutForce) {
  TempDir tmp("keys-force");
  const fs::path dir = tmp.path() / "fleet";
  KeysOptions old = fleet(dir, 2);
  old.valid_from = std::chrono::system_clock::now() - std::chrono::hours(24 * 10);
  old.days = 1;
  keys_init(old);
  const std::string ca = slurp(dir / "ca.pem");
  const std::string msg = error_of([&] { keys_init(fleet(dir, 2)); });
  EXPECT_NE(msg.find("certificate expired on"), std::string::npos) << msg;
  EXPECT_NE(msg.find("pass --force"), std::string::npos) << msg;
  EXPECT_EQ(runtime::keys_init_command(fleet(dir, 2)), 2);  // the command's exit code
  EXPECT_EQ(slurp(dir / "ca.pem"), ca);
  KeysOptions renew = fleet(dir, 2);
  renew.force = true;
  EXPECT_EQ(keys_init(renew).created.size(), 20u);
  EXPECT_NE(slurp(dir / "ca.pem"), ca);  // rotation: a new CA
  EXPECT_NO_THROW(runtime::check_fleet(dir, 2));
  // A directory with a stray fleet file but no CA is not a fleet either.
  const fs::path partial = tmp.path() / "partial";
  fs::create_directories(partial / "uav-0");
  std::ofstream(partial / "uav-0" / "cert.pem") << "not a certificate\n";
  const std::string p = error_of([&] { keys_init(fleet(partial, 1)); });
  EXPECT_NE(p.find("uav-0/cert.pem: a fleet file without the fleet's ca.pem"), std::string::npos)
      << p;
}

TEST(Keys, CheckRefusesAReadableKeyAnExpiredOrForeignCertificateAndTampering) {
  TempDir tmp("keys-check");
  const fs::path a = tmp.path() / "a", b = tmp.path() / "b";
  keys_init(fleet(a, 2));
  keys_init(fleet(b, 2));
  // A private key others may read.
  const fs::path key = a / "uav-0" / "key.pem";
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                           fs::perms::others_read);
  EXPECT_EQ(error_of([&] { check_identity(a, "uav-0"); }),
            key.string() +
                ": private key readable by group or others (mode 0644): expected mode "
                "0600 (chmod 600 " +
                key.string() + ")");
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_NO_THROW(check_identity(a, "uav-0"));
  // Expired: the same fleet a year from now.
  const auto later = std::chrono::system_clock::now() + std::chrono::hours(24 * 400);
  const std::string expired = error_of([&] { check_identity(a, "uav-0", later); });
  EXPECT_NE(expired.find("ca.pem: certificate expired on"), std::string::npos) << expired;
  // Another fleet's identity in this fleet's directory.
  for (const char* f : {"cert.pem", "key.pem", "permissions.p7s"}) {
    fs::copy_file(b / "uav-1" / f, a / "uav-1" / f, fs::copy_options::overwrite_existing);
  }
  const std::string foreign = error_of([&] { check_identity(a, "uav-1"); });
  EXPECT_NE(foreign.find((a / "uav-1" / "cert.pem").string() +
                         ": certificate not accepted by the fleet CA"),
            std::string::npos)
      << foreign;
  // Permissions edited after signing (agent 0 granting itself agent 1's partition).
  std::string p7s = slurp(a / "uav-0" / "permissions.p7s");
  const auto at = p7s.find("<partition>uav-0</partition>");
  ASSERT_NE(at, std::string::npos);
  p7s.replace(at, 28, "<partition>uav-1</partition>");
  std::ofstream(a / "uav-0" / "permissions.p7s") << p7s;
  const std::string tampered = error_of([&] { check_identity(a, "uav-0"); });
  EXPECT_NE(tampered.find("signature does not verify against the fleet CA"), std::string::npos)
      << tampered;
  // A missing file names what a fleet needs.
  fs::remove(a / "world" / "cert.pem");
  const std::string missing = error_of([&] { check_identity(a, "world"); });
  EXPECT_NE(missing.find("world/cert.pem: missing: expected the certificate of identity 'world'"),
            std::string::npos)
      << missing;
}

// ---------------------------------------------------------------------------------------------
// Missions over real DDS.

// A short lock-step run of the paper scenario (the starts shifted off the paper's so that no
// other run on this machine sends the same positions; binary fractions, exact in YAML).
std::string attack_yaml(double time_limit, bool complete) {
  std::string y =
      "uavs:\n  count: 5\n  start:\n"
      "    - [10.4375, 20.5625, 15.1875]\n    - [30.3125, 9.4375, 14.0625]\n"
      "    - [40.1875, 17.3125, 10.4375]\n    - [15.5625, 30.1875, 5.3125]\n"
      "    - [25.0625, 20.4375, 10.5625]\n"
      "simulation:\n  time_limit: " +
      std::to_string(time_limit) + "\n";
  if (complete)
    y = "object:\n  scale: 0.5\n  center_in_region: true\ncontrol:\n  law: complete\n" + y;
  return y;
}

struct MissionRun {
  int status = -1;
  fs::path out;
  std::string log;
  nlohmann::json runtime;
  double wall_s = 0.0;
};

// `prefix` (e.g. ip netns exec NS), then uavinspect run CFG --out OUT --domain D, then `extra`.
std::vector<std::string> run_argv(std::vector<std::string> prefix, const fs::path& cfg,
                                  const fs::path& out, int domain,
                                  const std::vector<std::string>& extra) {
  for (const std::string& a : {kLauncher, std::string("run"), cfg.string(), std::string("--out"),
                               out.string(), std::string("--domain"), std::to_string(domain)}) {
    prefix.push_back(a);
  }
  prefix.insert(prefix.end(), extra.begin(), extra.end());
  return prefix;
}

MissionRun launch(const TempDir& tmp, const std::string& tag, const fs::path& cfg, int domain,
                  const std::vector<std::string>& extra, Processes& procs) {
  MissionRun r;
  r.out = tmp.path() / tag;
  std::vector<std::string> options = {"--progress-interval", "1", "--mode", "lockstep",
                                      "--stall-window",      "30"};
  options.insert(options.end(), extra.begin(), extra.end());
  const std::vector<std::string> argv = run_argv({}, cfg, r.out, domain, options);
  const fs::path log = tmp.path() / (tag + ".log");
  const auto t0 = Clock::now();
  r.status = procs.wait(procs.start(argv, log), 600);
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.log = slurp(log);
  std::ifstream f(r.out / "runtime.json");
  if (f) r.runtime = nlohmann::json::parse(f);
  return r;
}

// The in-process run of `cfg`, written like the world writes its results.
fs::path reference(const TempDir& tmp, const fs::path& cfg) {
  const auto world = Scenario::build(load_config(cfg));
  MissionOptions opt;
  opt.stall_window = 30;
  const fs::path sim = tmp.path() / "sim";
  write_results(sim, *world, run_mission(world, opt), RunInfo{});
  return sim;
}

void expect_same_results(const fs::path& got, const fs::path& want, const std::string& what) {
  for (const char* f : {"timeseries.csv", "targets.csv", "facets.csv", "cells_t0.json"}) {
    const std::string a = slurp(got / f);
    EXPECT_FALSE(a.empty()) << what << ": no " << f;
    EXPECT_TRUE(a == slurp(want / f)) << what << ": " << f << " differs";
  }
}

std::int64_t agents_sum(const nlohmann::json& rt, const char* key) {
  std::int64_t s = 0;
  for (const auto& a : rt.at("agents")) {
    if (a.is_object()) s += a.value(key, std::int64_t{0});
  }
  return s;
}

std::int64_t plausibility_sum(const nlohmann::json& rt, const char* reason) {
  std::int64_t s = 0;
  for (const auto& a : rt.at("agents")) {
    if (!a.is_object()) continue;
    for (const auto& d : a.at("plausibility_detail")) s += d.value(reason, std::int64_t{0});
  }
  return s;
}

nlohmann::json rogue_report(const fs::path& file) {
  std::ifstream f(file);
  if (!f) return nullptr;
  return nlohmann::json::parse(f);
}

// A test's scratch directory, the attack config of `time_limit` s and a fleet of 5 agents.
struct AttackSetup {
  explicit AttackSetup(const std::string& tag, double time_limit = 3.0)
      : tmp(tag),
        cfg(tmp.write("attack.yaml", attack_yaml(time_limit, false))),
        keys(tmp.path() / "keys") {
    keys_init(fleet(keys, 5));
  }
  TempDir tmp;
  fs::path cfg, keys;
};

TEST(Security, SecuredLockstepRunEqualsTheUnsecuredOneAndTheInProcessRun) {
  const AttackSetup setup("sec-equal", 3.0);
  const TempDir& tmp = setup.tmp;
  const fs::path& cfg = setup.cfg;
  const fs::path& keys = setup.keys;
  const fs::path sim = reference(tmp, cfg);
  Processes procs;
  const MissionRun plain = launch(tmp, "plain", cfg, test_domain(31), {}, procs);
  const MissionRun secured =
      launch(tmp, "secured", cfg, test_domain(32), {"--secure", keys.string()}, procs);
  ASSERT_EQ(exit_code(plain.status), 3) << plain.log;  // 3 s: incomplete
  ASSERT_EQ(exit_code(secured.status), 3) << secured.log;
  expect_same_results(plain.out, sim, "unsecured");
  expect_same_results(secured.out, sim, "secured");
  for (const MissionRun* r : {&plain, &secured}) {
    EXPECT_TRUE(r->runtime["messages_complete"].get<bool>()) << r->runtime["message_problems"];
    EXPECT_EQ(r->runtime["samples_rejected"], 0) << r->runtime["security_warnings"];
  }
  std::printf(
      "secured / unsecured lock-step wall (world): %.2f s / %.2f s = %.2f\n",
      secured.runtime["wall_seconds"].get<double>(), plain.runtime["wall_seconds"].get<double>(),
      secured.runtime["wall_seconds"].get<double>() / plain.runtime["wall_seconds"].get<double>());
}

TEST(Security, MissionWithAnExpiredOrForeignCertificateFailsToStartWithExitCode2) {
  TempDir tmp("sec-refuse");
  const fs::path cfg = tmp.write("attack.yaml", attack_yaml(1.0, false));
  const fs::path expired = tmp.path() / "expired", other = tmp.path() / "other";
  KeysOptions old = fleet(expired, 5);
  old.valid_from = std::chrono::system_clock::now() - std::chrono::hours(24 * 10);
  old.days = 1;
  keys_init(old);
  keys_init(fleet(other, 5));
  Processes procs;
  const MissionRun r =
      launch(tmp, "expired", cfg, test_domain(33), {"--secure", expired.string()}, procs);
  EXPECT_EQ(exit_code(r.status), 2) << r.log;
  EXPECT_NE(r.log.find("certificate expired on"), std::string::npos) << r.log;
  EXPECT_TRUE(runtime_processes_on(test_domain(33)).empty());
  // One agent's identity from another fleet: that agent (and the launcher) refuse to start.
  const fs::path mixed = tmp.path() / "mixed";
  keys_init(fleet(mixed, 5));
  for (const char* f : {"cert.pem", "key.pem", "permissions.p7s"}) {
    fs::copy_file(other / "uav-3" / f, mixed / "uav-3" / f, fs::copy_options::overwrite_existing);
  }
  const std::string d = std::to_string(test_domain(34));
  const fs::path log = tmp.path() / "agent3.log";
  const int st = procs.wait(procs.start({kAgent, "--config", cfg.string(), "--id", "3", "--domain",
                                         d, "--secure", mixed.string()},
                                        log),
                            60);
  EXPECT_EQ(exit_code(st), 2) << slurp(log);
  EXPECT_NE(slurp(log).find("uav-3/cert.pem: certificate not accepted by the fleet CA"),
            std::string::npos)
      << slurp(log);
  const MissionRun m =
      launch(tmp, "mixed", cfg, test_domain(34), {"--secure", mixed.string()}, procs);
  EXPECT_EQ(exit_code(m.status), 2) << m.log;
}

TEST(Security, RogueWithoutCertificateDiscoversNoEndpointReceivesNothingAndChangesNothing) {
  const AttackSetup setup("sec-nocert", 3.0);
  const TempDir& tmp = setup.tmp;
  const fs::path& cfg = setup.cfg;
  const fs::path& keys = setup.keys;
  const fs::path sim = reference(tmp, cfg);
  const int domain = test_domain(35);
  Processes procs;
  const fs::path report = tmp.path() / "rogue.json";
  // Listens on every topic and partition; forges bitsets as 1, positions as 2, commands as 3.
  const pid_t rogue =
      procs.start({kRogue, "--domain", std::to_string(domain), "--config", cfg.string(), "--out",
                   report.string(), "--duration", "600", "--listen", "--forge-bitsets", "1",
                   "--forge-positions", "2", "--forge-commands", "3"},
                  tmp.path() / "rogue.log");
  const MissionRun r = launch(tmp, "secured", cfg, domain, {"--secure", keys.string()}, procs);
  kill(rogue, SIGTERM);
  ASSERT_NE(procs.wait(rogue, 30), -1) << slurp(tmp.path() / "rogue.log");
  ASSERT_EQ(exit_code(r.status), 3) << r.log;
  expect_same_results(r.out, sim, "secured with a rogue");
  const nlohmann::json j = rogue_report(report);
  ASSERT_FALSE(j.is_null()) << slurp(tmp.path() / "rogue.log");
  EXPECT_EQ(j["writers_discovered"], 0) << j;
  EXPECT_EQ(j["samples_received"], 0) << j;
  EXPECT_GT(j["samples_written"].get<std::int64_t>(), 0) << j;  // it did try
  EXPECT_EQ(r.runtime["samples_rejected"], 0) << r.runtime["security_warnings"];
  std::printf("rogue without a certificate: %s\n", j.dump().c_str());
}

TEST(Security, RogueWithAnAgentsIdentityCannotPublishAsAnotherAgent) {
  const AttackSetup setup("sec-stolen", 3.0);
  const TempDir& tmp = setup.tmp;
  const fs::path& cfg = setup.cfg;
  const fs::path& keys = setup.keys;
  const fs::path sim = reference(tmp, cfg);
  const int domain = test_domain(36);
  Processes procs;
  // Holding uav-2's identity: (a) writers in uav-3's partition, (b) in its own, claiming 3.
  const std::vector<std::string> common = {kRogue,
                                           "--domain",
                                           std::to_string(domain),
                                           "--config",
                                           cfg.string(),
                                           "--duration",
                                           "600",
                                           "--secure",
                                           keys.string(),
                                           "--identity",
                                           "uav-2",
                                           "--period",
                                           "0.1",
                                           "--forge-bitsets",
                                           "3",
                                           "--forge-positions",
                                           "3",
                                           "--forge-commands",
                                           "3"};
  std::vector<std::string> a = common, b = common;
  a.insert(a.end(), {"--partition", "uav-3", "--out", (tmp.path() / "a.json").string()});
  b.insert(b.end(), {"--partition", "uav-2", "--out", (tmp.path() / "b.json").string()});
  const pid_t ra = procs.start(a, tmp.path() / "a.log");
  const pid_t rb = procs.start(b, tmp.path() / "b.log");
  const MissionRun r = launch(tmp, "secured", cfg, domain, {"--secure", keys.string()}, procs);
  kill(ra, SIGTERM);
  kill(rb, SIGTERM);
  procs.wait(ra, 30);
  procs.wait(rb, 30);
  ASSERT_EQ(exit_code(r.status), 3) << r.log;
  expect_same_results(r.out, sim, "secured with a stolen identity");
  const nlohmann::json ja = rogue_report(tmp.path() / "a.json");
  const nlohmann::json jb = rogue_report(tmp.path() / "b.json");
  ASSERT_FALSE(ja.is_null()) << slurp(tmp.path() / "a.log");
  ASSERT_FALSE(jb.is_null()) << slurp(tmp.path() / "b.log");
  // (a) The permissions do not let uav-2 create a writer in uav-3's partition at all.
  EXPECT_EQ(ja["refused"].size(), 3u) << ja;
  EXPECT_EQ(ja["samples_written"], 0) << ja;
  // (b) Written, delivered, and dropped by every reader as not uav-3's, counted and reported.
  EXPECT_TRUE(jb["refused"].empty()) << jb;
  EXPECT_GT(jb["samples_written"].get<std::int64_t>(), 0) << jb;
  EXPECT_GT(agents_sum(r.runtime, "sender_mismatches"), 0) << r.runtime.dump(2);
  EXPECT_GT(r.runtime["sender_mismatches"].get<std::int64_t>(), 0) << r.runtime.dump(2);  // world
  EXPECT_EQ(agents_sum(r.runtime, "plausibility_rejections"), 0);
  EXPECT_NE(r.log.find("warning: samples were dropped"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("claiming 3 via 'uav-2'"), std::string::npos) << r.log;
  std::printf("dropped: agents %lld, world %lld\n",
              static_cast<long long>(agents_sum(r.runtime, "sender_mismatches")),
              static_cast<long long>(r.runtime["sender_mismatches"].get<std::int64_t>()));
}

TEST(Security, UnsecuredPlausibilityRejectsForgedBitsetsAndTeleportsAndTheMissionCompletes) {
  TempDir tmp("sec-plausible");
  const fs::path cfg = tmp.write("small.yaml", attack_yaml(150.0, true));
  const fs::path sim = reference(tmp, cfg);
  const int domain = test_domain(37);
  Processes procs;
  // No security: the rogue writes into the partitions of the senders it claims, so the sender
  // check lets its bitsets and positions through and only plausibility stands in the way.
  const fs::path report = tmp.path() / "rogue.json";
  const pid_t rogue =
      procs.start({kRogue, "--domain", std::to_string(domain), "--config", cfg.string(), "--out",
                   report.string(), "--duration", "900", "--period", "0.05", "--listen",
                   "--forge-bitsets", "1", "--forge-positions", "2", "--forge-commands", "3"},
                  tmp.path() / "rogue.log");
  const MissionRun r = launch(tmp, "plain", cfg, domain, {}, procs);
  kill(rogue, SIGTERM);
  procs.wait(rogue, 30);
  ASSERT_EQ(exit_code(r.status), 0) << r.log;
  EXPECT_DOUBLE_EQ(summary(r.out)["completeness_percent"].get<double>(), 100.0);
  // Nothing forged was used: the run is the in-process one.
  expect_same_results(r.out, sim, "unsecured with a rogue");
  const nlohmann::json j = rogue_report(report);
  ASSERT_FALSE(j.is_null()) << slurp(tmp.path() / "rogue.log");
  EXPECT_GT(j["samples_received"].get<std::int64_t>(), 0) << j;  // unsecured: it hears all
  EXPECT_GT(plausibility_sum(r.runtime, "bitsets_unexplained"), 0) << r.runtime.dump(2);
  EXPECT_GT(plausibility_sum(r.runtime, "positions_jump"), 0) << r.runtime.dump(2);
  // Its commands come from a participant that never said hello as agent 3: dropped.
  EXPECT_GT(r.runtime["sender_mismatches"].get<std::int64_t>(), 0) << r.runtime.dump(2);
  EXPECT_NE(r.log.find("bitsets claiming targets no UAV could have reached"), std::string::npos)
      << r.log;
  std::printf("rejected: bitsets %lld, positions %lld; world dropped %lld commands\n",
              static_cast<long long>(plausibility_sum(r.runtime, "bitsets_unexplained")),
              static_cast<long long>(plausibility_sum(r.runtime, "positions_jump")),
              static_cast<long long>(r.runtime["sender_mismatches"].get<std::int64_t>()));
}

// ---------------------------------------------------------------------------------------------
// Known plaintext: every position a run sends is in its timeseries.csv (%.17g, exact), as the
// three CDR doubles px, py, pz of the position and state samples.

std::unordered_set<std::string> position_needles(const fs::path& run) {
  std::unordered_set<std::string> out;
  for (const auto& row : read_csv(run / "timeseries.csv")) {
    for (std::size_t c = 3; c + 2 < row.size(); c += 9) {
      char b[24];
      std::memcpy(b, &row[c], 8);
      std::memcpy(b + 8, &row[c + 1], 8);
      std::memcpy(b + 16, &row[c + 2], 8);
      out.emplace(b, 24);
    }
  }
  return out;
}

std::int64_t count_needles(const std::string& bytes, const std::unordered_set<std::string>& n) {
  std::int64_t hits = 0;
  for (std::size_t i = 0; i + 24 <= bytes.size(); ++i) {
    if (n.count(std::string(bytes.data() + i, 24))) ++hits;
  }
  return hits;
}

bool have(const char* prog) {
  for (const char* dir : {"/usr/sbin/", "/usr/bin/", "/sbin/", "/bin/"}) {
    if (access((std::string(dir) + prog).c_str(), X_OK) == 0) return true;
  }
  return false;
}

// tcpdump on the loopback interface of a network namespace of this test (nothing else runs
// there), around a run of the launcher inside it over UDP only (no shared memory).
std::string capture(const TempDir& tmp, const std::string& tag, const std::string& ns,
                    const fs::path& cfg, const std::vector<std::string>& extra, MissionRun& run) {
  Processes procs;
  const fs::path pcap = tmp.path() / (tag + ".pcap");
  const pid_t dump = procs.start({"/usr/bin/env", "ip", "netns", "exec", ns, "tcpdump", "-i", "lo",
                                  "-U", "-s", "0", "-w", pcap.string()},
                                 tmp.path() / (tag + ".tcpdump.log"));
  for (int i = 0;
       i < 100 && slurp(tmp.path() / (tag + ".tcpdump.log")).find("listening") == std::string::npos;
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  run.out = tmp.path() / tag;
  std::vector<std::string> options = {"--profile", "uavinspect_loopback_udp"};
  options.insert(options.end(), extra.begin(), extra.end());
  const std::vector<std::string> argv =
      run_argv({"/usr/bin/env", "ip", "netns", "exec", ns}, cfg, run.out, test_domain(38), options);
  run.status = procs.wait(procs.start(argv, tmp.path() / (tag + ".log")), 300);
  run.log = slurp(tmp.path() / (tag + ".log"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(dump, SIGINT);
  procs.wait(dump, 10);
  return slurp(pcap);
}

TEST(Security, LoopbackCaptureOfASecuredRunHoldsNoPlaintextWhileAnUnsecuredOneDoes) {
  if (geteuid() != 0 || !have("ip") || !have("tcpdump")) {
    GTEST_SKIP() << "needs root, iproute2 and tcpdump (a network namespace of its own)";
  }
  const AttackSetup setup("sec-capture", 1.0);
  const TempDir& tmp = setup.tmp;
  const fs::path& cfg = setup.cfg;
  const fs::path& keys = setup.keys;
  const std::string ns = "uavsec" + std::to_string(getpid());
  if (std::system(("ip netns add " + ns).c_str()) != 0) GTEST_SKIP() << "namespaces refused";
  struct Cleanup {
    std::string ns;
    ~Cleanup() { (void)!std::system(("ip netns delete " + ns + " 2>/dev/null").c_str()); }
  } cleanup{ns};
  ASSERT_EQ(std::system(("ip -n " + ns + " link set lo up").c_str()), 0);
  MissionRun plain, secured;
  const std::string a = capture(tmp, "plain", ns, cfg, {}, plain);
  const std::string b = capture(tmp, "secured", ns, cfg, {"--secure", keys.string()}, secured);
  ASSERT_EQ(exit_code(plain.status), 3) << plain.log;
  ASSERT_EQ(exit_code(secured.status), 3) << secured.log;
  const auto needles = position_needles(plain.out);
  ASSERT_EQ(needles, position_needles(secured.out));  // the same run, so the same plaintext
  const std::int64_t in_plain = count_needles(a, needles), in_secured = count_needles(b, needles);
  EXPECT_GT(in_plain, 100) << "the unsecured capture must show the positions";
  EXPECT_EQ(in_secured, 0) << "plaintext positions in the secured capture";
  EXPECT_GT(b.size(), 10000u);  // it did capture the secured run's traffic
  std::printf("capture: unsecured %zu bytes, %lld known positions; secured %zu bytes, %lld\n",
              a.size(), static_cast<long long>(in_plain), b.size(),
              static_cast<long long>(in_secured));
}

// The default profile carries the samples between processes of one host in shared memory:
// snapshots of the run's segments (/dev/shm/fastrtps_*, made after it started) hold the
// positions in clear unsecured, and none under --secure (DDS Security encrypts before any
// transport, shared memory included).
std::string shm_snapshots(const TempDir& tmp, const std::string& tag, const fs::path& cfg,
                          const std::vector<std::string>& extra, MissionRun& run) {
  const auto started = fs::file_time_type::clock::now();
  Processes procs;
  run.out = tmp.path() / tag;
  std::vector<std::string> options = {"--agent-grace", "3"};
  options.insert(options.end(), extra.begin(), extra.end());
  const std::vector<std::string> argv = run_argv({}, cfg, run.out, test_domain(39), options);
  const pid_t l = procs.start(argv, tmp.path() / (tag + ".log"));
  std::string bytes;
  int st = 0;
  while (waitpid(l, &st, WNOHANG) == 0) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("/dev/shm", ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("fastrtps_", 0) != 0 || n.find("_el") != std::string::npos) continue;
      if (fs::last_write_time(e.path(), ec) < started) continue;
      bytes += slurp(e.path());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  run.status = st;
  run.log = slurp(tmp.path() / (tag + ".log"));
  return bytes;
}

TEST(Security, SharedMemoryOfASecuredRunHoldsNoPlaintextWhileAnUnsecuredOneDoes) {
  const AttackSetup setup("sec-shm", 3.0);
  const TempDir& tmp = setup.tmp;
  const fs::path& cfg = setup.cfg;
  const fs::path& keys = setup.keys;
  MissionRun plain, secured;
  const std::string a = shm_snapshots(tmp, "plain", cfg, {}, plain);
  const std::string b = shm_snapshots(tmp, "secured", cfg, {"--secure", keys.string()}, secured);
  ASSERT_EQ(exit_code(plain.status), 3) << plain.log;
  ASSERT_EQ(exit_code(secured.status), 3) << secured.log;
  const auto needles = position_needles(plain.out);
  const std::int64_t in_plain = count_needles(a, needles), in_secured = count_needles(b, needles);
  EXPECT_GT(in_plain, 0) << "the unsecured segments must show the positions";
  EXPECT_EQ(in_secured, 0) << "plaintext positions in the secured run's shared memory";
  EXPECT_GT(b.size(), 0u);
  std::printf("shared memory: unsecured %zu bytes, %lld known positions; secured %zu bytes, %lld\n",
              a.size(), static_cast<long long>(in_plain), b.size(),
              static_cast<long long>(in_secured));
}

}  // namespace
}  // namespace uavinspect
