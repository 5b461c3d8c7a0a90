#include "console.hpp"

#include <cstdio>

#include "uavinspect/process/log.hpp"

namespace uavinspect::launcher {

void Console::clear() {
  if (tty_ && shown_) std::fputs("\r\033[K", stderr);
  shown_ = false;
}

void Console::child(const std::string& name, const std::string& line) {
  clear();
  std::fprintf(stderr, "[%s] %s\n", name.c_str(), line.c_str());
}

void Console::info(const std::string& text) {
  clear();
  spdlog::info("{}", text);
}

void Console::warn(const std::string& text) {
  clear();
  spdlog::warn("{}", text);
}

void Console::progress(const std::string& line, bool periodic) {
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    shown_ = true;
  } else if (periodic) {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
}

}  // namespace uavinspect::launcher
