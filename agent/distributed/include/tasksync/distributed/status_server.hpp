#pragma once
// A small HTTP status endpoint on localhost (Boost.Beast) for long runs: the coordinator answers
// GET /status (JSON), GET /metrics (Prometheus text format) and the live page from its event
// loop, and upgrades GET /live to a WebSocket that pushes the run's state (docs/live-view.md).

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace tasksync {

class StatusServer {
 public:
  /// The body and content type for a request target ("/status", "/metrics"); an empty body is 404.
  using Handler = std::function<std::pair<std::string, std::string>(const std::string& target)>;
  /// One text frame a /live client sent (the page's operator commands).
  using ClientMessageHandler = std::function<void(std::string_view frame)>;
  /// A client frame longer than this closes that client: the page sends a few dozen bytes.
  static constexpr std::size_t kMaxClientFrame = 4096;

  /// Listens on 127.0.0.1:port (0: any free port). Served while `io` runs or is polled.
  /// @throws ConfigError naming the port when it cannot be had (taken, or privileged).
  StatusServer(boost::asio::io_context& io, unsigned short port);
  unsigned short port() const;

  /// Answers GET requests (none set: 404); set it before `io` runs (bound first, so that a port that cannot be
  /// had is refused before the run writes anything).
  void set_handler(Handler handler);
  /// The first frame every /live client gets (the scene); set it before `io` runs.
  void set_live_hello(std::string hello);
  /// Receives every text frame a /live client sends, whole, in arrival order, on the thread that
  /// runs `io`; frames that are not text are discarded. Without a handler they are read and
  /// discarded. The coordinator sets it once, before `io` runs.
  void set_client_message_handler(ClientMessageHandler handler);
  /// Hands `frame` to every open /live client and returns at once: it never waits on a client.
  /// A client still sending an earlier frame keeps only the newest one queued; the one it replaces
  /// is dropped and counted (frames_dropped).
  void broadcast(std::string frame);
  /// Open /live clients.
  std::size_t live_clients() const;
  /// Frames queued for a client and replaced by a newer one before it could be sent.
  long frames_dropped() const;

  struct LiveClients;  ///< what the server shares with its WebSocket sessions

 private:
  void accept();
  boost::asio::ip::tcp::acceptor acceptor_;
  Handler handler_;
  std::shared_ptr<LiveClients> live_;
};

}  // namespace tasksync
