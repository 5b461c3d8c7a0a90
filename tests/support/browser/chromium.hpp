#pragma once
/// @file chromium.hpp Headless Chromium (Debian's chromium) driven over the Chrome DevTools
/// protocol on a pipe (--remote-debugging-pipe: JSON messages separated by NUL on fds 3 and 4),
/// for tests of pages: no network, no WebSocket, no extra package. Every wait is bounded; the
/// browser runs in its own process group, dies with the test process (PR_SET_PDEATHSIG) and is
/// killed with its group when the object goes.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace uavinspect::test {

namespace fs = std::filesystem;

/// The browser the tests use: $UAVINSPECT_CHROMIUM, else /usr/bin/chromium.
std::string chromium_path();

class Chromium {
 public:
  /// Starts `exe` headless (SwiftShader WebGL, no background networking) with a fresh profile in
  /// `profile_dir` (removed first), opens one page of width x height CSS pixels and attaches to it.
  Chromium(const std::string& exe, const fs::path& profile_dir, int width, int height);
  ~Chromium();
  Chromium(const Chromium&) = delete;
  Chromium& operator=(const Chromium&) = delete;

  /// A CDP command on the page; returns its "result". Throws std::runtime_error on an error
  /// answer or when no answer came within timeout_s.
  nlohmann::json call(const std::string& method,
                      const nlohmann::json& params = nlohmann::json::object(),
                      double timeout_s = 30.0);
  /// Navigates and waits for the load event.
  void navigate(const std::string& url, double timeout_s = 60.0);
  /// Evaluates a JavaScript expression (a promise is awaited) and returns its value as JSON.
  /// Throws std::runtime_error with the exception's text when it throws.
  nlohmann::json evaluate(const std::string& expression, double timeout_s = 30.0);
  /// Waits until `expression` is true (polled every 50 ms); false on timeout or when the page
  /// reported an error meanwhile.
  bool wait_until(const std::string& expression, double timeout_s);
  /// The page as PNG bytes.
  std::string screenshot_png(double timeout_s = 60.0);

  /// Console messages of level error, uncaught exceptions and browser log errors (e.g. a
  /// refused resource), in the order they came.
  [[nodiscard]] const std::vector<std::string>& errors() const { return errors_; }
  /// Every URL the page asked for (Network.requestWillBeSent).
  [[nodiscard]] const std::vector<std::string>& requests() const { return requests_; }
  /// Every console message, "type: text".
  [[nodiscard]] const std::vector<std::string>& console() const { return console_; }

 private:
  using Clock = std::chrono::steady_clock;
  int send(const std::string& method, const nlohmann::json& params, bool on_page);
  nlohmann::json wait_answer(int id, Clock::time_point deadline);
  bool read_message(nlohmann::json& msg, Clock::time_point deadline);
  void handle_event(const nlohmann::json& msg);
  void stop();

  pid_t pid_ = -1;
  int to_browser_ = -1, from_browser_ = -1;
  std::string buffer_;
  int next_id_ = 1;
  std::string session_;
  bool loaded_ = false;
  std::vector<std::string> errors_, requests_, console_;
};

/// Decodes base64 (as CDP sends binary data).
std::string base64_decode(const std::string& text);

/// What a PNG shows inside a rectangle: its size, the number of distinct colours and of pixels
/// farther than `tolerance` (any channel) from `background` (0xRRGGBB).
struct PngContent {
  int width = 0, height = 0;
  std::size_t distinct_colours = 0;
  std::size_t non_background = 0, pixels = 0;
};
/// Throws std::runtime_error when `png` is not a PNG. The rectangle is clipped to the image.
PngContent png_content(const std::string& png, unsigned background, int tolerance, int x0, int y0,
                       int width, int height);

}  // namespace uavinspect::test
