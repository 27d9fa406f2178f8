// The live view's WebSocket (StatusServer's /live) and its frames (LiveStream): a client gets the
// hello first, then the newest frame, with the ones it could not take counted as dropped; what
// it sends reaches the message handler whole; a state frame says what the step's telemetry says.

#include "tasksync/distributed/live_stream.hpp"

#include <gtest/gtest.h>

#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "runtime/run_helpers.hpp"
#include "tasksync/distributed/live_view.hpp"
#include "tasksync/distributed/status_server.hpp"

namespace tasksync {
namespace {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
using boost::asio::ip::tcp;

/// A /live client on the server's own io_context, driven by polling it.
class LiveClient {
 public:
  LiveClient(boost::asio::io_context& io, unsigned short port) : ws_(io) {
    ws_.next_layer().async_connect({boost::asio::ip::make_address("127.0.0.1"), port}, [this](beast::error_code ec) {
      ASSERT_FALSE(ec) << ec.message();
      ws_.async_handshake("127.0.0.1", "/live", [this](beast::error_code ec2) {
        ASSERT_FALSE(ec2) << ec2.message();
        open = true;
        read();
      });
    });
  }
  void send(const std::string& text) {
    ws_.text(true);
    ws_.async_write(boost::asio::buffer(text), [](beast::error_code ec, std::size_t) { ASSERT_FALSE(ec); });
  }
  bool open = false;
  std::vector<std::string> received;

 private:
  void read() {
    ws_.async_read(buffer_, [this](beast::error_code ec, std::size_t) {
      if (ec) return;
      received.push_back(beast::buffers_to_string(buffer_.data()));
      buffer_.consume(buffer_.size());
      read();
    });
  }
  websocket::stream<tcp::socket> ws_;
  beast::flat_buffer buffer_;
};

/// Polls `io` until `done` or about two seconds of polls have passed.
template <typename Done>
bool poll_until(boost::asio::io_context& io, Done done) {
  for (int k = 0; k < 2000 && !done(); ++k) {
    io.run_for(std::chrono::milliseconds(1));
  }
  return done();
}

TEST(StatusServerLive, HelloFirstThenTheNewestFrameAndDropsCounted) {
  boost::asio::io_context io;
  StatusServer server(io, 0);
  server.set_live_hello("hello");
  LiveClient client(io, server.port());
  ASSERT_TRUE(poll_until(io, [&] { return server.live_clients() == 1 && !client.received.empty(); }));
  EXPECT_EQ(client.received.front(), "hello");
  // No polling between: the first frame goes out, the second waits and is replaced by the third.
  server.broadcast("frame 1");
  server.broadcast("frame 2");
  server.broadcast("frame 3");
  EXPECT_EQ(server.frames_dropped(), 1);
  ASSERT_TRUE(poll_until(io, [&] { return client.received.size() == 3; }));
  EXPECT_EQ(client.received[1], "frame 1");
  EXPECT_EQ(client.received[2], "frame 3");
}

TEST(StatusServerLive, ClientFramesReachTheHandlerWhole) {
  boost::asio::io_context io;
  StatusServer server(io, 0);
  std::vector<std::string> heard;
  server.set_client_message_handler([&](std::string_view frame) { heard.emplace_back(frame); });
  LiveClient client(io, server.port());
  ASSERT_TRUE(poll_until(io, [&] { return client.open; }));
  const std::string command = R"({"type":"operator","target":[0.1,-0.25],"active":true})";
  client.send(command);
  ASSERT_TRUE(poll_until(io, [&] { return heard.size() == 1; }));
  EXPECT_EQ(heard.front(), command);
  // Larger than kMaxClientFrame: the server closes that client and hands nothing on.
  client.send(std::string(StatusServer::kMaxClientFrame + 1, 'x'));
  EXPECT_TRUE(poll_until(io, [&] { return server.live_clients() == 0; }));
  EXPECT_EQ(heard.size(), 1u);
}

TEST(LiveView, ServesThePageAtTheRoot) {
  const Scenario s = load_scenario(test::scenario_path("paper-sim-delay25.yaml"), {"duration=0.2"});
  const RunMetrics metrics(s);
  const TelemetryIntake telemetry(s, true, [](std::span<const StepTelemetry>) {});
  const auto [body, type] = live_view("/", s, "live", metrics, telemetry);
  EXPECT_NE(body.find("new WebSocket"), std::string::npos);
  EXPECT_EQ(type, "text/html; charset=utf-8");
}

/// One step of every agent with values that name their place: X = (id, -id) / 10, q_k = id + k / 10,
/// and per incoming link T^ = (sender id * 10 + receiver id) / 1000, weight 1 / receiver id.
std::vector<StepTelemetry> labelled_step(const Scenario& s) {
  const CommunicationGraph graph = s.graph();
  std::vector<StepTelemetry> step(s.agents.size());
  for (std::size_t i = 0; i < step.size(); ++i) {
    StepTelemetry& a = step[i];
    const int id = s.agents[i].id;
    a.agent = id;
    a.step = 1234;
    a.t = 1.234;
    a.x = VecX(2);
    a.x << id / 10.0, -id / 10.0;
    a.xd = VecX(2);
    a.xd << 0.5, 0.25;
    a.q = VecQ(s.agents[i].plant.dof());
    for (int k = 0; k < a.q.size(); ++k) a.q[k] = id + k / 10.0;
    const std::vector<int> incoming = graph.incoming(static_cast<int>(i));
    a.effective_delay = VecLinks(incoming.size());
    a.link_weight = VecLinks(incoming.size());
    for (std::size_t slot = 0; slot < incoming.size(); ++slot) {
      a.effective_delay[slot] = (s.agents[s.links[incoming[slot]].from].id * 10 + id) / 1000.0;
      a.link_weight[slot] = 1.0 / id;
    }
  }
  return step;
}

TEST(LiveStream, StateFrameSaysWhatTheTelemetrySays) {
  const Scenario s = load_scenario(test::scenario_path("paper-sim-delay25.yaml"), {"duration=0.2"});
  LiveStream live(s);
  const auto hello = nlohmann::json::parse(live.hello());
  EXPECT_EQ(hello["type"], "hello");
  ASSERT_EQ(hello["agents"].size(), s.agents.size());
  ASSERT_EQ(hello["links"].size(), s.links.size());

  std::vector<StepTelemetry> step = labelled_step(s);
  step[2].present = false;  // a step agent 3 never sent
  std::string text;
  live.encode(step, "running", text);
  const auto frame = nlohmann::json::parse(text);
  EXPECT_EQ(frame["type"], "state");
  EXPECT_EQ(frame["run"], "running");
  EXPECT_EQ(frame["step"], 1234);
  EXPECT_DOUBLE_EQ(frame["t"].get<double>(), 1.234);
  for (std::size_t i = 0; i < step.size(); ++i) {
    const int id = s.agents[i].id;
    if (!step[i].present) {
      EXPECT_TRUE(frame["q"][i].is_null());
      continue;
    }
    EXPECT_EQ(hello["agents"][i]["id"], id);
    ASSERT_EQ(frame["q"][i].size(), static_cast<std::size_t>(step[i].q.size()));
    for (int k = 0; k < step[i].q.size(); ++k) EXPECT_NEAR(frame["q"][i][k].get<double>(), id + k / 10.0, 1e-4 * id);
    EXPECT_NEAR(frame["x"][i][1].get<double>(), -id / 10.0, 1e-6);
    EXPECT_NEAR(frame["xd"][i][0].get<double>(), 0.5, 1e-9);
  }
  // Pairs in hello's order: |X_b - X_a| = |b - a| sqrt(2) / 10 with X as labelled; null with agent 3.
  for (std::size_t p = 0; p < hello["pairs"].size(); ++p) {
    const int a = hello["pairs"][p][0], b = hello["pairs"][p][1];
    if (a == 3 || b == 3) {
      EXPECT_TRUE(frame["e"][p].is_null());
    } else {
      EXPECT_NEAR(frame["e"][p].get<double>(), std::abs(b - a) * std::sqrt(2.0) / 10.0, 1e-5);
    }
  }
  // Links in hello's order, each with its receiver's T^ and weight.
  for (std::size_t l = 0; l < hello["links"].size(); ++l) {
    const int from = hello["links"][l]["from"], to = hello["links"][l]["to"];
    if (to == 3) {
      EXPECT_TRUE(frame["d"][l].is_null());
      continue;
    }
    EXPECT_NEAR(frame["d"][l].get<double>(), (from * 10 + to) / 1000.0, 1e-7);
    EXPECT_NEAR(frame["w"][l].get<double>(), 1.0 / to, 1e-5);
  }
}

TEST(LiveStream, AtMostOneFramePerPeriod) {
  const Scenario s = load_scenario(test::scenario_path("paper-sim-delay25.yaml"), {"duration=0.2"});
  LiveStream live(s);
  const std::vector<StepTelemetry> step = labelled_step(s);
  std::string frame;
  const auto t0 = LiveStream::SteadyClock::now();
  EXPECT_TRUE(live.encode_due(step, "running", t0, frame));
  EXPECT_FALSE(live.encode_due(step, "running", t0 + LiveStream::kFramePeriod / 2, frame));
  EXPECT_TRUE(live.encode_due(step, "running", t0 + LiveStream::kFramePeriod, frame));
}

}  // namespace
}  // namespace tasksync
