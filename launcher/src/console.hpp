#pragma once
/// @file console.hpp What the launcher prints on stderr: its own messages through spdlog (the
/// role "uavinspect" and the level in every line, --log-level), each child's lines prefixed with
/// its name and otherwise exactly as the child wrote them, and the progress line, redrawn in
/// place on a terminal and printed every --progress-interval otherwise. The progress line is
/// cleared before any other line so that nothing is printed over it.
#include <string>

namespace uavinspect::launcher {

class Console {
 public:
  explicit Console(bool tty) : tty_(tty) {}
  /// "[NAME] LINE": a child's output line, forwarded as it is.
  void child(const std::string& name, const std::string& line);
  void info(const std::string& text);
  void warn(const std::string& text);
  /// The progress line: in place on a terminal; otherwise only when `periodic`.
  void progress(const std::string& line, bool periodic);
  /// Removes the progress line from a terminal.
  void clear();

 private:
  bool tty_;
  bool shown_ = false;
};

}  // namespace uavinspect::launcher
