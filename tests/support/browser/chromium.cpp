#include "chromium.hpp"

#include <fcntl.h>
#include <openssl/evp.h>
#include <png.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <unordered_set>

namespace uavinspect::test {
namespace {

using nlohmann::json;

/// The flags of a headless run that reaches no network: WebGL through SwiftShader (CPU), no
/// sandbox (the tests run as root), nothing in the background (updates, sync, QUIC).
std::vector<std::string> browser_args(const std::string& exe, const fs::path& profile, int w,
                                      int h) {
  return {exe,
          "--headless",
          "--no-sandbox",
          "--use-gl=angle",
          "--use-angle=swiftshader",
          "--enable-unsafe-swiftshader",
          "--disable-background-networking",
          "--disable-component-update",
          "--disable-sync",
          "--disable-default-apps",
          "--disable-extensions",
          "--no-first-run",
          "--no-default-browser-check",
          "--disable-quic",
          "--disable-dev-shm-usage",
          "--mute-audio",
          "--allow-file-access-from-files",
          "--window-size=" + std::to_string(w) + "," + std::to_string(h),
          "--user-data-dir=" + profile.string(),
          "--remote-debugging-pipe",
          "about:blank"};
}

/// Moves fd to a number >= 10 (so that dup2 onto 3 and 4 cannot clobber the other pipe end).
int high_fd(int fd) {
  const int out = fcntl(fd, F_DUPFD_CLOEXEC, 10);
  close(fd);
  return out;
}

}  // namespace

std::string chromium_path() {
  const char* env = std::getenv("UAVINSPECT_CHROMIUM");
  return env && *env ? env : "/usr/bin/chromium";
}

Chromium::Chromium(const std::string& exe, const fs::path& profile_dir, int width, int height) {
  std::error_code ec;
  fs::remove_all(profile_dir, ec);
  fs::create_directories(profile_dir);
  int to[2], from[2];  // to: we write, the browser reads on fd 3; from: it writes on fd 4
  if (pipe(to) != 0 || pipe(from) != 0)
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  const int to_read = high_fd(to[0]), to_write = high_fd(to[1]);
  const int from_read = high_fd(from[0]), from_write = high_fd(from[1]);
  const std::vector<std::string> args = browser_args(exe, profile_dir, width, height);
  const std::string log = (profile_dir / "chromium.log").string();
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  if (pid_ == 0) {
    setpgid(0, 0);                     // its own group: killed as one
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // and with the test process, whatever happens to it
    if (getppid() != parent) _exit(127);
    dup2(to_read, 3);
    dup2(from_write, 4);
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) {
      dup2(out, 1);
      dup2(out, 2);
    }
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, 0);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  setpgid(pid_, pid_);  // (also in the child: whichever runs first)
  close(to_read);
  close(from_write);
  to_browser_ = to_write;
  from_browser_ = from_read;
  try {
    const json targets = call("Target.getTargets", json::object(), 60.0);
    std::string page;
    for (const json& t : targets.at("targetInfos")) {
      if (t.at("type") == "page") page = t.at("targetId").get<std::string>();
    }
    if (page.empty()) throw std::runtime_error("chromium opened no page");
    session_ = call("Target.attachToTarget", {{"targetId", page}, {"flatten", true}})
                   .at("sessionId")
                   .get<std::string>();
    for (const char* domain : {"Runtime.enable", "Page.enable", "Log.enable", "Network.enable"}) {
      call(domain);
    }
    call("Emulation.setDeviceMetricsOverride",
         {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}});
  } catch (...) {
    stop();
    throw;
  }
}

Chromium::~Chromium() { stop(); }

void Chromium::stop() {
  if (pid_ <= 0) return;
  // Ask politely, then kill the whole group after at most 5 s.
  if (to_browser_ >= 0) {
    const std::string msg = json{{"id", next_id_++}, {"method", "Browser.close"}}.dump();
    [[maybe_unused]] const ssize_t n = write(to_browser_, msg.c_str(), msg.size() + 1);
  }
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  int status = 0;
  bool exited = false;
  while (Clock::now() < deadline) {
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(-pid_, SIGKILL);  // the renderer, GPU and utility processes too
  if (!exited) waitpid(pid_, &status, 0);
  pid_ = -1;
  for (int* fd : {&to_browser_, &from_browser_}) {
    if (*fd >= 0) close(*fd);
    *fd = -1;
  }
}

int Chromium::send(const std::string& method, const json& params, bool on_page) {
  const int id = next_id_++;
  json msg = {{"id", id}, {"method", method}, {"params", params}};
  if (on_page && !session_.empty()) msg["sessionId"] = session_;
  const std::string text = msg.dump();
  const char* p = text.c_str();
  std::size_t left = text.size() + 1;  // with the NUL separator
  while (left > 0) {
    const ssize_t n = write(to_browser_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("chromium: cannot send " + method + " (browser gone?)");
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return id;
}

bool Chromium::read_message(json& msg, Clock::time_point deadline) {
  while (true) {
    const std::size_t end = buffer_.find('\0');
    if (end != std::string::npos) {
      msg = json::parse(buffer_.substr(0, end));
      buffer_.erase(0, end + 1);
      return true;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) return false;
    pollfd pfd{from_browser_, POLLIN, 0};
    const int r = poll(&pfd, 1, static_cast<int>(std::min<long>(left.count(), 1000)));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    char chunk[1 << 16];
    const ssize_t n = read(from_browser_, chunk, sizeof chunk);
    if (n <= 0) throw std::runtime_error("chromium: the browser closed the pipe (crashed?)");
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

void Chromium::handle_event(const json& msg) {
  const std::string method = msg.value("method", "");
  const json& p = msg.contains("params") ? msg["params"] : json::object();
  if (method == "Runtime.consoleAPICalled") {
    std::string text;
    for (const json& a : p.value("args", json::array())) {
      text += (text.empty() ? "" : " ") +
              (a.contains("value")
                   ? (a["value"].is_string() ? a["value"].get<std::string>() : a["value"].dump())
                   : a.value("description", a.value("type", "")));
    }
    const std::string type = p.value("type", "");
    console_.push_back(type + ": " + text);
    if (type == "error" || type == "assert") errors_.push_back("console." + type + ": " + text);
  } else if (method == "Runtime.exceptionThrown") {
    const json& d = p.value("exceptionDetails", json::object());
    std::string text = d.value("text", "exception");
    if (d.contains("exception")) text += " " + d["exception"].value("description", "");
    errors_.push_back("uncaught: " + text);
  } else if (method == "Log.entryAdded") {
    const json& e = p.value("entry", json::object());
    if (e.value("level", "") == "error")
      errors_.push_back("log: " + e.value("text", "") + " " + e.value("url", ""));
  } else if (method == "Network.requestWillBeSent") {
    requests_.push_back(p.value("request", json::object()).value("url", ""));
  } else if (method == "Page.loadEventFired") {
    loaded_ = true;
  }
}

json Chromium::wait_answer(int id, Clock::time_point deadline) {
  json msg;
  while (read_message(msg, deadline)) {
    if (msg.contains("id") && msg["id"] == id) {
      if (msg.contains("error")) throw std::runtime_error("chromium: " + msg["error"].dump());
      return msg.value("result", json::object());
    }
    handle_event(msg);
  }
  throw std::runtime_error("chromium: no answer to command " + std::to_string(id) + " in time");
}

json Chromium::call(const std::string& method, const json& params, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  return wait_answer(send(method, params, true), deadline);
}

void Chromium::navigate(const std::string& url, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  loaded_ = false;
  const json r = wait_answer(send("Page.navigate", {{"url", url}}, true), deadline);
  if (r.contains("errorText"))
    throw std::runtime_error("chromium: " + url + ": " + r["errorText"].dump());
  json msg;
  while (!loaded_) {
    if (!read_message(msg, deadline))
      throw std::runtime_error("chromium: " + url + ": no load event in time");
    handle_event(msg);
  }
}

json Chromium::evaluate(const std::string& expression, double timeout_s) {
  const json r = call("Runtime.evaluate",
                      {{"expression", expression}, {"returnByValue", true}, {"awaitPromise", true}},
                      timeout_s);
  if (r.contains("exceptionDetails")) {
    const json& d = r["exceptionDetails"];
    std::string text = d.value("text", "exception");
    if (d.contains("exception")) text += " " + d["exception"].value("description", "");
    throw std::runtime_error("javascript: " + text);
  }
  return r.at("result").value("value", json());
}

bool Chromium::wait_until(const std::string& expression, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  while (Clock::now() < deadline) {
    if (!errors_.empty()) return false;
    if (evaluate("!!(" + expression + ")") == true) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

std::string Chromium::screenshot_png(double timeout_s) {
  const json r = call("Page.captureScreenshot", {{"format", "png"}}, timeout_s);
  return base64_decode(r.at("data").get<std::string>());
}

std::string base64_decode(const std::string& text) {
  std::string out(text.size() / 4 * 3 + 3, '\0');
  const int n = EVP_DecodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                reinterpret_cast<const unsigned char*>(text.data()),
                                static_cast<int>(text.size()));
  if (n < 0) throw std::runtime_error("base64: invalid data");
  std::size_t size = static_cast<std::size_t>(n);
  for (std::size_t k = text.size(); k > 0 && text[k - 1] == '='; --k) --size;  // padding
  out.resize(size);
  return out;
}

PngContent png_content(const std::string& png, unsigned background, int tolerance, int x0, int y0,
                       int width, int height) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, png.data(), png.size())) {
    throw std::runtime_error(std::string("png: ") + image.message);
  }
  image.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> rgb(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr)) {
    throw std::runtime_error(std::string("png: ") + image.message);
  }
  PngContent c;
  c.width = static_cast<int>(image.width);
  c.height = static_cast<int>(image.height);
  const int bg[3] = {static_cast<int>(background >> 16 & 0xff),
                     static_cast<int>(background >> 8 & 0xff), static_cast<int>(background & 0xff)};
  std::unordered_set<unsigned> colours;
  for (int y = std::max(0, y0); y < std::min(c.height, y0 + height); ++y) {
    for (int x = std::max(0, x0); x < std::min(c.width, x0 + width); ++x) {
      const unsigned char* p =
          &rgb[3 * (static_cast<std::size_t>(y) * image.width + static_cast<std::size_t>(x))];
      colours.insert(static_cast<unsigned>(p[0]) << 16 | static_cast<unsigned>(p[1]) << 8 | p[2]);
      ++c.pixels;
      for (int k = 0; k < 3; ++k) {
        if (std::abs(p[k] - bg[k]) > tolerance) {
          ++c.non_background;
          break;
        }
      }
    }
  }
  c.distinct_colours = colours.size();
  return c;
}

}  // namespace uavinspect::test
