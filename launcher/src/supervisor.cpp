#include "supervisor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace uavinspect::launcher {

namespace {

sigset_t supervised_signals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGTERM);
  sigaddset(&s, SIGCHLD);
  return s;
}

// fork + exec with the child's output on `out_fd`. Between fork and exec only
// async-signal-safe calls.
pid_t spawn(const std::vector<std::string>& argv, int out_fd, int close_fd, int in_fd,
            int close_in_fd) {
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the launcher died before prctl took effect
    signal(SIGPIPE, SIG_DFL);             // the launcher ignores it (tell()); an exec keeps SIG_IGN
    if (close_fd >= 0) close(close_fd);
    if (close_in_fd >= 0) close(close_in_fd);
    dup2(out_fd, STDOUT_FILENO);
    dup2(out_fd, STDERR_FILENO);
    if (out_fd > STDERR_FILENO) close(out_fd);
    const int in = in_fd >= 0 ? in_fd : open("/dev/null", O_RDONLY);
    if (in >= 0) {
      dup2(in, STDIN_FILENO);
      if (in > STDERR_FILENO) close(in);
    }
    execv(args[0], args.data());
    const char msg[] = "exec failed\n";
    (void)!write(STDERR_FILENO, msg, sizeof msg - 1);
    _exit(127);
  }
  return pid;
}

}  // namespace

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  }
  return "status " + std::to_string(status);
}

Supervisor::Supervisor() {
  signal(SIGPIPE, SIG_IGN);  // a child's stdin closed under tell(): EPIPE, not the launcher's end
  const sigset_t s = supervised_signals();
  pthread_sigmask(SIG_BLOCK, &s, nullptr);
  sigfd_ = signalfd(-1, &s, SFD_CLOEXEC | SFD_NONBLOCK);
  if (sigfd_ < 0) throw std::runtime_error(std::string("signalfd: ") + std::strerror(errno));
}

Supervisor::~Supervisor() {
  kill_all();
  for (Child& c : children_) {
    if (!c.exited && c.pid > 0) {
      waitpid(c.pid, &c.status, 0);
      c.exited = true;
    }
    if (c.fd >= 0) close(c.fd);
    if (c.in_fd >= 0) close(c.in_fd);
  }
  if (sigfd_ >= 0) close(sigfd_);
}

Child& Supervisor::start(const std::string& name, const std::vector<std::string>& argv,
                         const std::string& log_file, bool with_input) {
  if (access(argv.at(0).c_str(), X_OK) != 0) {
    throw std::runtime_error("cannot run " + argv[0] + ": " + std::strerror(errno));
  }
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  int in[2] = {-1, -1};
  if (with_input && pipe2(in, O_CLOEXEC) != 0) {
    close(fds[0]);
    close(fds[1]);
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  }
  const pid_t pid = spawn(argv, fds[1], fds[0], in[0], in[1]);
  close(fds[1]);
  if (in[0] >= 0) close(in[0]);
  if (pid < 0) {
    close(fds[0]);
    if (in[1] >= 0) close(in[1]);
    throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  }
  fcntl(fds[0], F_SETFL, fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  if (in[1] >= 0) fcntl(in[1], F_SETFL, fcntl(in[1], F_GETFL) | O_NONBLOCK);
  Child& c = children_.emplace_back();
  c.name = name;
  c.pid = pid;
  c.fd = fds[0];
  c.in_fd = in[1];
  c.log.open(log_file);
  return c;
}

bool Supervisor::tell(Child& c, const std::string& line) {
  if (c.in_fd < 0 || c.exited) return false;
  const std::string text = line + "\n";
  // A line is far below PIPE_BUF, so the write is whole or nothing (EAGAIN: the pipe is full).
  const ssize_t n = write(c.in_fd, text.data(), text.size());
  return n == static_cast<ssize_t>(text.size());
}

void Supervisor::read_child(Child& c, const LineSink& sink) {
  char buf[4096];
  for (;;) {
    const ssize_t n = read(c.fd, buf, sizeof buf);
    if (n > 0) {
      c.partial.append(buf, static_cast<std::size_t>(n));
      std::size_t pos;
      while ((pos = c.partial.find('\n')) != std::string::npos) {
        const std::string line = c.partial.substr(0, pos);
        c.partial.erase(0, pos + 1);
        c.log << line << '\n';
        sink(c, line);
      }
      continue;
    }
    if (n == 0) {  // end of file: the child closed its output
      if (!c.partial.empty()) {
        c.log << c.partial << '\n';
        sink(c, c.partial);
        c.partial.clear();
      }
      c.log.flush();
      close(c.fd);
      c.fd = -1;
    }
    return;  // EAGAIN or error
  }
}

void Supervisor::reap(const LineSink& sink) {
  for (Child& c : children_) {
    if (c.exited) continue;
    int status = 0;
    const pid_t r = waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) {
      if (c.fd >= 0) read_child(c, sink);  // whatever it printed last
      c.exited = true;
      c.status = status;
    }
  }
}

int Supervisor::poll(std::chrono::milliseconds timeout, const LineSink& sink) {
  std::vector<pollfd> fds;
  fds.push_back({sigfd_, POLLIN, 0});
  std::vector<Child*> who;
  for (Child& c : children_) {
    if (c.fd >= 0) {
      fds.push_back({c.fd, POLLIN, 0});
      who.push_back(&c);
    }
  }
  const int r = ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
  int terminate = 0;
  if (r > 0) {
    for (std::size_t i = 1; i < fds.size(); ++i) {
      if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) read_child(*who[i - 1], sink);
    }
    if (fds[0].revents & POLLIN) {
      signalfd_siginfo si;
      while (read(sigfd_, &si, sizeof si) == static_cast<ssize_t>(sizeof si)) {
        if (si.ssi_signo == SIGINT || si.ssi_signo == SIGTERM)
          terminate = static_cast<int>(si.ssi_signo);
      }
    }
  }
  reap(sink);
  return terminate;
}

void Supervisor::terminate_all() {
  for (Child& c : children_) {
    if (!c.exited && !c.sent_term) {
      kill(c.pid, SIGTERM);
      c.sent_term = true;
    }
  }
}

void Supervisor::kill_all() {
  for (Child& c : children_) {
    if (!c.exited && !c.sent_kill && c.pid > 0) {
      kill(c.pid, SIGKILL);
      c.sent_kill = true;
    }
  }
}

bool Supervisor::all_exited() const {
  for (const Child& c : children_) {
    if (!c.exited) return false;
  }
  return true;
}

const Child* Supervisor::find(const std::string& name) const {
  for (const Child& c : children_) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

int run_and_wait(const std::vector<std::string>& argv, const std::string& log_file,
                 std::chrono::seconds timeout) {
  const int fd = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return -1;
  const pid_t pid = spawn(argv, fd, -1, -1, -1);
  close(fd);
  if (pid < 0) return -1;
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0) return -1;
    if (std::chrono::steady_clock::now() - t0 > timeout) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace uavinspect::launcher
