#pragma once
/// @file supervisor.hpp Child processes of the launcher: started with fork + exec in their own
/// process group (a terminal's Ctrl-C reaches only the launcher, which then stops them in order)
/// and with PR_SET_PDEATHSIG, so they get SIGTERM if the launcher itself dies; stdout and stderr
/// go to a pipe the launcher reads, prefixes and forwards, and copies to a per-process log.
/// Signals reach the launcher through a signalfd (SIGINT, SIGTERM, SIGCHLD are blocked).
#include <sys/types.h>

#include <chrono>
#include <deque>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace uavinspect::launcher {

struct Child {
  std::string name;  ///< "world", "agent 3"
  pid_t pid = -1;
  int fd = -1;          ///< read end of the child's stdout+stderr pipe, -1 when closed
  int in_fd = -1;       ///< write end of the child's stdin pipe (start(..., true)), else -1
  std::string partial;  ///< an incomplete last line
  std::ofstream log;
  bool exited = false;
  int status = 0;  ///< waitpid() status when exited
  bool sent_term = false, sent_kill = false;
};

/// A line-oriented sink for the children's output (the launcher prints it prefixed).
using LineSink = std::function<void(const Child&, const std::string& line)>;

class Supervisor {
 public:
  /// Blocks SIGINT, SIGTERM and SIGCHLD in the calling thread and opens the signalfd. Construct
  /// it before any other thread exists so every thread inherits the mask.
  Supervisor();
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Starts `argv[0]` with `argv`; its output is logged to `log_file`. Its stdin is /dev/null,
  /// or with `with_input` a pipe the launcher writes with tell(). Throws std::runtime_error
  /// when the program cannot be started.
  Child& start(const std::string& name, const std::vector<std::string>& argv,
               const std::string& log_file, bool with_input = false);
  /// Writes `line` and a newline to the child's stdin pipe, without blocking; false when the
  /// child has none, has exited or its pipe is full (the line is dropped).
  bool tell(Child& c, const std::string& line);
  /// Waits up to `timeout` for output, exits or signals; forwards complete output lines to
  /// `sink`, reaps exited children. Returns the termination signal received (SIGINT / SIGTERM)
  /// or 0.
  int poll(std::chrono::milliseconds timeout, const LineSink& sink);
  /// Sends SIGTERM to every running child (once each).
  void terminate_all();
  /// Sends SIGKILL to every child still running.
  void kill_all();
  [[nodiscard]] bool all_exited() const;
  [[nodiscard]] std::deque<Child>& children() { return children_; }
  [[nodiscard]] const Child* find(const std::string& name) const;

 private:
  void reap(const LineSink& sink);
  void read_child(Child& c, const LineSink& sink);

  int sigfd_ = -1;
  std::deque<Child> children_;  ///< deque: references stay valid
};

/// Describes a waitpid() status: "exit code 3", "killed by signal 9 (Killed)".
std::string describe_status(int status);

/// Runs a program to completion with a timeout (SIGKILL after it), output to `log_file`;
/// returns its waitpid() status or -1 when it could not start. Used for `fastdds shm clean`.
int run_and_wait(const std::vector<std::string>& argv, const std::string& log_file,
                 std::chrono::seconds timeout);

}  // namespace uavinspect::launcher
