#include "uavinspect/launcher/live_server.hpp"

// Eigen (through types.hpp) before httplib.h, which brings <resolv.h>: its macro `_res` is a
// parameter name in Eigen's headers.
// clang-format off
#include "uavinspect/base/types.hpp"
#include <httplib.h>
// clang-format on

namespace uavinspect::launcher {

namespace {

constexpr const char* kHost = "127.0.0.1";
constexpr const char* kScheme = "http://";

std::string event(const char* name, const std::string& data, const std::string& id = "") {
  std::string e = "event: ";
  e += name;
  e += "\n";
  if (!id.empty()) e += "id: " + id + "\n";
  return e + "data: " + data + "\n\n";
}

/// The frame to resume at after the event id a reconnecting browser sends (Last-Event-ID).
std::optional<std::size_t> resume_at(const httplib::Request& req) {
  if (!req.has_header("Last-Event-ID")) return std::nullopt;
  const std::string id = req.get_header_value("Last-Event-ID");
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return static_cast<std::size_t>(std::stoull(id)) + 1;
}

}  // namespace

LiveServer::LiveServer(int port) : server_(std::make_unique<httplib::Server>()) {
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a second server (another
  // launcher) could bind the same port and take half of its connections.
  server_->set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  port_ = port == 0 ? server_->bind_to_any_port(kHost)
                    : (server_->bind_to_port(kHost, port) ? port : -1);
  if (port_ <= 0) {
    throw InputError("--view: value '" + std::to_string(port) +
                     "': expected a free TCP port on 127.0.0.1 (0 or none: any free one)");
  }
}

LiveServer::~LiveServer() { stop(std::chrono::milliseconds(0)); }

std::string LiveServer::origin() const {
  return std::string(kScheme) + kHost + ":" + std::to_string(port_);
}

bool LiveServer::allowed_host(const std::string& host) const {
  const std::string p = ":" + std::to_string(port_);
  return host == kHost + p || host == "localhost" + p;
}

void LiveServer::start(std::string page, std::string init) {
  {
    std::lock_guard<std::mutex> lock(m_);
    page_ = std::move(page);
    init_ = std::move(init);
  }
  server_->set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (allowed_host(req.get_header_value("Host")))
      return httplib::Server::HandlerResponse::Unhandled;
    res.status = 403;
    res.set_content("forbidden: the live view answers 127.0.0.1 only\n", "text/plain");
    return httplib::Server::HandlerResponse::Handled;
  });
  server_->Get("/", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(m_);
    res.set_header("Cache-Control", "no-store");
    res.set_content(page_, "text/html; charset=utf-8");
  });
  server_->Get("/events", [this](const httplib::Request& req, httplib::Response& res) {
    auto s = std::make_shared<Stream>();
    if (const auto at = resume_at(req)) {
      s->next = *at;
      s->init_sent = true;  // a reconnecting page has the init already
    }
    res.set_header("Cache-Control", "no-store");
    {
      std::lock_guard<std::mutex> lock(m_);
      ++streams_;
    }
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, s](std::size_t, httplib::DataSink& sink) { return feed(*s, sink); },
        [this](bool) {
          std::lock_guard<std::mutex> lock(m_);
          --streams_;
          cv_.notify_all();
        });
  });
  thread_ = std::thread([this] { server_->listen_after_bind(); });
}

bool LiveServer::feed(Stream& s, httplib::DataSink& sink) {
  std::string out;
  bool finished = false;
  {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait_for(lock, std::chrono::milliseconds(500), [&] {
      return stopping_ || !s.init_sent || s.next < frames_.size() || (end_ && !s.end_sent);
    });
    if (stopping_ && !end_) return false;
    if (!s.init_sent) out += event("init", init_);
    s.init_sent = true;
    for (; s.next < frames_.size(); ++s.next)
      out += event("frame", frames_[s.next], std::to_string(s.next));
    if (end_ && !s.end_sent) {
      out += event("end", *end_);
      s.end_sent = finished = true;
    }
  }
  const auto now = std::chrono::steady_clock::now();
  if (out.empty() && now - s.last_write > std::chrono::seconds(2)) out = ": keep-alive\n\n";
  if (!out.empty()) {
    if (!sink.write(out.data(), out.size())) return false;
    s.last_write = now;
  }
  if (finished) sink.done();
  return true;
}

void LiveServer::push(std::string frame) {
  std::lock_guard<std::mutex> lock(m_);
  frames_.push_back(std::move(frame));
  cv_.notify_all();
}

void LiveServer::end(std::string summary) {
  std::lock_guard<std::mutex> lock(m_);
  end_ = std::move(summary);
  cv_.notify_all();
}

int LiveServer::streams() const {
  std::lock_guard<std::mutex> lock(m_);
  return streams_;
}

void LiveServer::stop(std::chrono::milliseconds timeout) {
  if (!thread_.joinable()) return;
  {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait_for(lock, timeout, [&] { return streams_ == 0; });
    stopping_ = true;
    cv_.notify_all();
  }
  server_->stop();
  thread_.join();
}

}  // namespace uavinspect::launcher
