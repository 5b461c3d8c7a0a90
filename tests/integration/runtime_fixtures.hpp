#pragma once
// Helpers of the runtime integration tests (test_runtime.cpp): the programs under test, configs
// written with only the keys a test changes, temporary directories, started processes that are
// always killed, free DDS domains, and readers for the results and the agents' --stats files.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "uavinspect/dds/participant.hpp"

namespace uavinspect::it {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

inline const std::string kLauncher = UAVINSPECT_LAUNCHER_BIN;
inline const std::string kWorld = UAVINSPECT_WORLD_BIN;
inline const std::string kAgent = UAVINSPECT_AGENT_BIN;

// The paper's scenario with a shorter time limit.
inline std::string paper_yaml(double time_limit) {
  return "simulation:\n  time_limit: " + std::to_string(time_limit) + "\n";
}
// A half-size stand-in (78 x 39 x 13 m, centred) with the complete law: short enough to finish.
inline std::string small_complete_yaml(double time_limit) {
  return "object:\n  scale: 0.5\n  center_in_region: true\ncontrol:\n  law: complete\n"
         "simulation:\n  time_limit: " +
         std::to_string(time_limit) + "\n";
}

// Real-time rate arguments for a test that runs at `rate` simulated s per wall s. A sanitizer
// build is several times slower, and the failsafe's command validity is 3 simulated steps, so
// scripts/sanitize sets UAVINSPECT_IT_SLOWDOWN=k to run every real-time test at rate / k: what
// the sanitizers check (memory, races) does not depend on the rate. Unset: the test's own rate.
inline std::vector<std::string> rate_args(double rate) {
  const char* env = std::getenv("UAVINSPECT_IT_SLOWDOWN");
  double k = 1.0;
  if (env != nullptr) {
    char* end = nullptr;
    k = std::strtod(env, &end);
    if (end == env || *end != '\0' || !(k >= 1.0 && k <= 100.0)) {
      ADD_FAILURE() << "UAVINSPECT_IT_SLOWDOWN: value '" << env
                    << "': expected a number in [1, 100]";
      k = 1.0;
    }
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", rate / k);
  return {"--rate", buf};
}
// `a` followed by `b`: a command line with more arguments.
inline std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = fs::temp_directory_path() / ("uavinspect-it-" + tag + "-" + std::to_string(getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {  // kept when the test failed, or always with UAVINSPECT_IT_KEEP set (to read logs)
    if (!::testing::Test::HasFailure() && std::getenv("UAVINSPECT_IT_KEEP") == nullptr) {
      fs::remove_all(path_);
    }
  }
  [[nodiscard]] const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
    return path_ / name;
  }

 private:
  fs::path path_;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A domain of its own for each test: derived from the pid and the test's index, then probed.
inline int test_domain(int index) {
  int d = 1 + static_cast<int>(
                  (static_cast<unsigned>(getpid()) * 7u + static_cast<unsigned>(index) * 53u) %
                  static_cast<unsigned>(runtime::kMaxDomain));
  for (int i = 0; i < runtime::kMaxDomain && !runtime::domain_free_locally(d); ++i) {
    d = d % runtime::kMaxDomain + 1;
  }
  return d;
}

// Every process a test starts; the destructor kills what is left (and its process group).
class Processes {
 public:
  ~Processes() {
    for (pid_t p : pids_) {
      if (p > 0 && kill(p, 0) == 0) {
        kill(-p, SIGKILL);
        kill(p, SIGKILL);
      }
      int st;
      waitpid(p, &st, 0);
    }
  }
  pid_t start(const std::vector<std::string>& argv, const fs::path& out) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
      setpgid(0, 0);
      const int fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      execv(args[0], args.data());
      _exit(127);
    }
    pids_.push_back(pid);
    return pid;
  }
  // Waits at most `timeout_s`; returns the waitpid status, or -1 on timeout (then kills it).
  int wait(pid_t pid, double timeout_s) {
    const auto t0 = Clock::now();
    int st = 0;
    while (std::chrono::duration<double>(Clock::now() - t0).count() < timeout_s) {
      if (waitpid(pid, &st, WNOHANG) == pid) {
        forget(pid);
        return st;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(-pid, SIGKILL);
    kill(pid, SIGKILL);
    waitpid(pid, &st, 0);
    forget(pid);
    return -1;
  }

 private:
  void forget(pid_t pid) { pids_.erase(std::remove(pids_.begin(), pids_.end(), pid), pids_.end()); }
  std::vector<pid_t> pids_;
};

inline int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

// Processes of ours still alive on `domain` (cmdline has our binary and "--domain D").
inline std::vector<pid_t> runtime_processes_on(int domain) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = slurp(e.path() / "cmdline");
    const std::string exe = cmd.substr(0, cmd.find('\0'));
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    const std::string base = fs::path(exe).filename().string();
    if (base != "uavinspect-agent" && base != "uavinspect-world") continue;
    if (cmd.find("--domain " + std::to_string(domain) + " ") == std::string::npos) continue;
    const std::string stat = slurp(e.path() / "stat");
    const auto rp = stat.rfind(')');
    if (rp != std::string::npos && rp + 2 < stat.size() && stat[rp + 2] == 'Z') continue;  // zombie
    out.push_back(std::stoi(name));
  }
  return out;
}

inline pid_t find_agent(int domain, int id) {
  for (pid_t p : runtime_processes_on(domain)) {
    std::string cmd = slurp("/proc/" + std::to_string(p) + "/cmdline");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    if (cmd.find("uavinspect-agent") != std::string::npos &&
        cmd.find("--id " + std::to_string(id) + " ") != std::string::npos) {
      return p;
    }
  }
  return -1;
}

// The simulated time of the launcher's latest progress line, -1 when none.
inline double progress_time(const std::string& log) {
  const auto at = log.rfind("[launcher] t = ");
  if (at == std::string::npos) return -1.0;
  return std::stod(log.substr(at + 15));
}

// The live view's port from the launcher's log ("live view: http://127.0.0.1:PORT/"); waits at
// most `timeout_s`; -1 when it never came.
inline int live_view_port(const fs::path& log, double timeout_s) {
  const std::string mark = "live view: http://127.0.0.1:";
  const auto t0 = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - t0).count() < timeout_s) {
    const std::string text = slurp(log);
    const auto at = text.find(mark);
    if (at != std::string::npos && text.find('/', at + mark.size()) != std::string::npos) {
      return std::stoi(text.substr(at + mark.size()));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return -1;
}

// The world's summary.json, or null.
inline nlohmann::json summary(const fs::path& dir) {
  std::ifstream f(dir / "summary.json");
  if (!f) return nullptr;
  return nlohmann::json::parse(f);
}

// ---------------------------------------------------------------------------------------------

inline std::vector<std::vector<double>> read_csv(const fs::path& p) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::vector<double> row;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(std::move(row));
  }
  return rows;
}

// An agent's end-of-run counters: the file it writes with --stats (the launcher passes
// DIR/logs/agent-I.stats.json); -1 for a counter the file lacks.
struct AgentFigures {
  std::int64_t steps = -1, positions_received = -1, box_changes = -1, ack_timeouts = -1;
  std::int64_t queries = -1, query_timeouts = -1, unverified_steps = -1, certain_box_misses = -1;
  std::int64_t write_refusals = -1, lost_writes = -1, late_samples = -1;
  std::string delivery;  ///< the agent's lock-step delivery (ordered, acknowledged)
};

inline AgentFigures agent_figures(const fs::path& stats) {
  const nlohmann::json j = nlohmann::json::parse(slurp(stats));
  const auto get = [&](const char* key) { return j.value(key, std::int64_t{-1}); };
  AgentFigures f;
  f.steps = get("steps");
  f.positions_received = get("positions_received");
  f.box_changes = get("box_changes");
  f.ack_timeouts = get("ack_timeouts");
  f.write_refusals = get("write_refusals");
  f.lost_writes = get("lost_writes");
  f.queries = get("queries");
  f.query_timeouts = get("query_timeouts");
  f.unverified_steps = get("unverified_steps");
  f.certain_box_misses = get("certain_box_misses");
  f.late_samples = get("late_samples");
  f.delivery = j.value("lockstep_delivery", std::string());
  return f;
}

}  // namespace uavinspect::it
