#pragma once
// A small HTTP status endpoint on localhost (Boost.Beast) for long runs: the coordinator answers
// GET /status (JSON) and GET /metrics (Prometheus text format) from its event loop.

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <functional>
#include <string>

namespace tasksync {

class StatusServer {
 public:
  /// The body and content type for a request target ("/status", "/metrics"); an empty body is 404.
  using Handler = std::function<std::pair<std::string, std::string>(const std::string& target)>;

  /// Listens on 127.0.0.1:port (0: any free port). Served while `io` runs or is polled.
  /// @throws boost::system::system_error when the port cannot be bound.
  StatusServer(boost::asio::io_context& io, unsigned short port, Handler handler);
  unsigned short port() const;

 private:
  void accept();
  boost::asio::ip::tcp::acceptor acceptor_;
  Handler handler_;
};

}  // namespace tasksync
