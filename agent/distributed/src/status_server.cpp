#include "tasksync/distributed/status_server.hpp"

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "tasksync/scenario/config_node.hpp"

namespace tasksync {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using boost::asio::ip::tcp;

namespace {
class LiveSession;
}

struct StatusServer::LiveClients {
  std::string hello;
  ClientMessageHandler on_message;
  std::vector<std::weak_ptr<LiveSession>> sessions;
  long dropped = 0;
};

namespace {

using Frame = std::shared_ptr<const std::string>;

/// One /live WebSocket client: the hello, then the newest broadcast frame whenever the previous
/// write has finished; what it sends is read and handed to the server's message handler.
class LiveSession : public std::enable_shared_from_this<LiveSession> {
 public:
  LiveSession(tcp::socket socket, std::shared_ptr<StatusServer::LiveClients> live)
      : ws_(std::move(socket)), live_(std::move(live)) {}

  void start(http::request<http::string_body> request) {
    request_ = std::move(request);
    ws_.read_message_max(StatusServer::kMaxClientFrame);
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.text(true);
    ws_.async_accept(request_, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->live_->sessions.push_back(self);
      self->send(std::make_shared<const std::string>(self->live_->hello));
      self->read();
    });
  }

  void send(Frame frame) {
    if (writing_) {
      if (queued_) ++live_->dropped;
      queued_ = std::move(frame);
      return;
    }
    write(std::move(frame));
  }

 private:
  void write(Frame frame) {
    writing_ = true;
    in_flight_ = std::move(frame);
    ws_.async_write(boost::asio::buffer(*in_flight_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      self->in_flight_.reset();
      if (ec || !self->queued_) return;
      self->write(std::exchange(self->queued_, nullptr));
    });
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return;  // closed, or a frame over kMaxClientFrame: the session ends
      if (self->ws_.got_text() && self->live_->on_message) {
        const auto data = self->buffer_.cdata();
        self->live_->on_message(std::string_view(static_cast<const char*>(data.data()), data.size()));
      }
      self->buffer_.consume(self->buffer_.size());
      self->read();
    });
  }

  websocket::stream<tcp::socket> ws_;
  std::shared_ptr<StatusServer::LiveClients> live_;
  http::request<http::string_body> request_;
  beast::flat_buffer buffer_;
  bool writing_ = false;
  Frame in_flight_, queued_;
};

/// One HTTP connection: read a request, answer it and close, or hand GET /live to a LiveSession.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, const StatusServer::Handler& handler, std::shared_ptr<StatusServer::LiveClients> live)
      : socket_(std::move(socket)), handler_(handler), live_(std::move(live)) {}

  void start() {
    http::async_read(socket_, buffer_, request_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return;
      if (websocket::is_upgrade(self->request_) && self->request_.target() == "/live") {
        std::make_shared<LiveSession>(std::move(self->socket_), self->live_)->start(std::move(self->request_));
      } else {
        self->answer();
      }
    });
  }

 private:
  void answer() {
    const auto [body, type] = handler_ ? handler_(std::string(request_.target())) : std::pair<std::string, std::string>{};
    response_.version(request_.version());
    response_.keep_alive(false);
    response_.result(body.empty() ? http::status::not_found : http::status::ok);
    response_.set(http::field::content_type, body.empty() ? "text/plain" : type);
    response_.body() = body.empty() ? "not found: try /, /status, /metrics or /live (WebSocket)\n" : body;
    response_.prepare_payload();
    http::async_write(socket_, response_, [self = shared_from_this()](beast::error_code, std::size_t) {
      beast::error_code ignored;
      self->socket_.shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  tcp::socket socket_;
  const StatusServer::Handler& handler_;
  std::shared_ptr<StatusServer::LiveClients> live_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  http::response<http::string_body> response_;
};

}  // namespace

namespace {

/// The acceptor on 127.0.0.1:port; a port that cannot be had (taken, or privileged) is named.
tcp::acceptor open_acceptor(boost::asio::io_context& io, unsigned short port) {
  try {
    return tcp::acceptor(io, tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
  } catch (const boost::system::system_error& e) {
    throw ConfigError("--status-port " + std::to_string(port) + ": cannot serve 127.0.0.1:" +
                             std::to_string(port) + ": " + e.code().message());
  }
}

}  // namespace

StatusServer::StatusServer(boost::asio::io_context& io, unsigned short port)
    : acceptor_(open_acceptor(io, port)), live_(std::make_shared<LiveClients>()) {
  accept();
}

void StatusServer::set_handler(Handler handler) { handler_ = std::move(handler); }

unsigned short StatusServer::port() const { return acceptor_.local_endpoint().port(); }

void StatusServer::set_live_hello(std::string hello) { live_->hello = std::move(hello); }

void StatusServer::set_client_message_handler(ClientMessageHandler handler) { live_->on_message = std::move(handler); }

void StatusServer::broadcast(std::string frame) {
  auto& sessions = live_->sessions;
  sessions.erase(std::remove_if(sessions.begin(), sessions.end(), [](const auto& s) { return s.expired(); }),
                 sessions.end());
  const Frame shared = std::make_shared<const std::string>(std::move(frame));
  for (const auto& s : sessions) s.lock()->send(shared);
}

std::size_t StatusServer::live_clients() const {
  return static_cast<std::size_t>(std::count_if(live_->sessions.begin(), live_->sessions.end(),
                                                [](const auto& s) { return !s.expired(); }));
}

long StatusServer::frames_dropped() const { return live_->dropped; }

void StatusServer::accept() {
  acceptor_.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (!ec) std::make_shared<Session>(std::move(socket), handler_, live_)->start();
    if (acceptor_.is_open()) accept();
  });
}

}  // namespace tasksync
