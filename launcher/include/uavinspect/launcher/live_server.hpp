#pragma once
/// @file live_server.hpp The live view's HTTP server (cpp-httplib, Debian's libcpp-httplib-dev):
/// bound to 127.0.0.1 only, it serves the page at / and a Server-Sent-Events stream at /events
/// (docs/viewer.md, "Live"): `init` once, then every `frame` so far and each new one as it comes,
/// then `end`. Each frame carries its index as the event id, so a browser that reconnects
/// (EventSource sends Last-Event-ID) continues where it stopped. Requests whose Host is not
/// 127.0.0.1:PORT or localhost:PORT are refused (403), so another site cannot read the page
/// through a name that resolves to 127.0.0.1.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace httplib {
class Server;
class DataSink;
}  // namespace httplib

namespace uavinspect::launcher {

class LiveServer {
 public:
  /// Binds 127.0.0.1:`port` (0: a free port). Throws InputError naming --view when it cannot.
  explicit LiveServer(int port);
  ~LiveServer();
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  [[nodiscard]] int port() const { return port_; }
  /// "http://127.0.0.1:PORT"
  [[nodiscard]] std::string origin() const;
  /// Starts serving `page` at / and the stream at /events, which begins with `init` (JSON).
  void start(std::string page, std::string init);
  /// Appends one frame event (JSON) for every stream.
  void push(std::string frame);
  /// The `end` event (JSON): every stream sends it after the last frame and closes.
  void end(std::string summary);
  /// Waits until every open stream sent the end event, at most `timeout`; then stops serving.
  void stop(std::chrono::milliseconds timeout);
  /// Streams connected now.
  [[nodiscard]] int streams() const;

 private:
  struct Stream {
    std::size_t next = 0;  ///< the next frame to send
    bool init_sent = false, end_sent = false;
    std::chrono::steady_clock::time_point last_write = std::chrono::steady_clock::now();
  };
  /// Sends what `s` has not sent yet (waits up to 0.5 s for news); false ends the stream.
  bool feed(Stream& s, httplib::DataSink& sink);
  bool allowed_host(const std::string& host) const;

  std::unique_ptr<httplib::Server> server_;
  int port_ = 0;
  std::thread thread_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::string page_, init_;
  std::vector<std::string> frames_;
  std::optional<std::string> end_;
  bool stopping_ = false;
  int streams_ = 0;
};

}  // namespace uavinspect::launcher
