#include "tasksync/distributed/status_server.hpp"

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <memory>

namespace tasksync {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
using boost::asio::ip::tcp;

/// One connection: read a request, answer it, close.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, const StatusServer::Handler& handler) : socket_(std::move(socket)), handler_(handler) {}

  void start() {
    http::async_read(socket_, buffer_, request_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (!ec) self->answer();
    });
  }

 private:
  void answer() {
    const auto [body, type] = handler_(std::string(request_.target()));
    response_.version(request_.version());
    response_.keep_alive(false);
    response_.result(body.empty() ? http::status::not_found : http::status::ok);
    response_.set(http::field::content_type, body.empty() ? "text/plain" : type);
    response_.body() = body.empty() ? "not found: try /status or /metrics\n" : body;
    response_.prepare_payload();
    http::async_write(socket_, response_, [self = shared_from_this()](beast::error_code, std::size_t) {
      beast::error_code ignored;
      self->socket_.shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  tcp::socket socket_;
  const StatusServer::Handler& handler_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  http::response<http::string_body> response_;
};

}  // namespace

StatusServer::StatusServer(boost::asio::io_context& io, unsigned short port, Handler handler)
    : acceptor_(io, tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port)), handler_(std::move(handler)) {
  accept();
}

unsigned short StatusServer::port() const { return acceptor_.local_endpoint().port(); }

void StatusServer::accept() {
  acceptor_.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (!ec) std::make_shared<Session>(std::move(socket), handler_)->start();
    if (acceptor_.is_open()) accept();
  });
}

}  // namespace tasksync
