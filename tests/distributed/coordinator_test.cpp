// The coordinator's phases over the in-memory transport, the agents played by the test: a
// restarted coordinator resumes and says so, and a run-control message that cannot be sent fails
// the run with its summary still written.

#include "tasksync/distributed/coordinator.hpp"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "runtime/run_helpers.hpp"
#include "tasksync/distributed/wire.hpp"
#include "tasksync/transport/memory_transport.hpp"

namespace tasksync {
namespace {

using transport::Channel;

/// Passes everything to `inner`, except that publishing a control message of a `failing` kind
/// throws, as a DDS write that fails does.
class FailingControl final : public transport::Transport {
 public:
  FailingControl(transport::Transport& inner, std::set<wire::RunControlMsg::Kind> failing)
      : inner_(inner), failing_(std::move(failing)) {}
  bool publish(Channel channel, std::uint32_t key, std::span<const std::uint8_t> bytes) override {
    wire::RunControlMsg m;
    if (channel == Channel::kControl && wire::decode_control(bytes, m) && failing_.count(m.kind())) {
      throw std::runtime_error("DDS write on control failed: test");
    }
    return inner_.publish(channel, key, bytes);
  }
  void flush() override { inner_.flush(); }
  int take(Channel channel, transport::Sink& sink) override { return inner_.take(channel, sink); }
  void wait(std::chrono::milliseconds timeout) override { inner_.wait(timeout); }
  int matched_readers(Channel channel) const override { return inner_.matched_readers(channel); }
  int matched_writers(Channel channel) const override { return inner_.matched_writers(channel); }
  transport::SenderStatus sender_status(std::size_t subscription) override { return inner_.sender_status(subscription); }

 private:
  transport::Transport& inner_;
  std::set<wire::RunControlMsg::Kind> failing_;
};

/// The STOP messages seen, by reason.
struct StopSink final : transport::Sink {
  std::vector<std::string> reasons;
  void on_message(std::uint32_t, std::span<const std::uint8_t> bytes, std::int64_t) override {
    wire::RunControlMsg m;
    if (wire::decode_control(bytes, m) && m.kind() == wire::RunControlMsg::STOP) reasons.push_back(m.reason());
  }
};

class CoordinatorTest : public ::testing::Test {
 protected:
  // Delays of eq. 25: a ring of steps longer than a telemetry batch.
  const Scenario s_ = load_scenario(test::scenario_path("paper-sim-delay25.yaml"), {"duration=0.2"});
  ProcessOptions options_;
  transport::MemoryBus bus_;
  std::unique_ptr<transport::MemoryTransport> coordinator_net_ = bus_.connect();
  std::unique_ptr<transport::MemoryTransport> agents_net_ = bus_.connect();
  test::TempDir out_;

  void SetUp() override {
    options_.run_id = "c1";
    options_.timeout = std::chrono::seconds(5);
    ASSERT_GT(max_step_lead(s_, Pacing::kVirtual), wire::kStepsPerTelemetryBatch);
  }

  void control(wire::RunControlMsg::Kind kind, int agent_id) {
    wire::RunControlMsg m;
    m.set_kind(kind);
    m.set_run_id(options_.run_id);
    m.set_agent(static_cast<std::uint32_t>(agent_id));
    if (kind == wire::RunControlMsg::RUNNING) m.set_start_wall_ns(1'000'000'000);
    agents_net_->publish(Channel::kStatus, static_cast<std::uint32_t>(agent_id), wire::encode_control(m));
  }
  /// Every agent's telemetry of every step (its first step, repeated), a batch of each agent in
  /// turn as a running group sends them, then the final reports.
  void whole_run() {
    std::vector<StepTelemetry> first(s_.agents.size());
    for (std::size_t i = 0; i < s_.agents.size(); ++i) {
      AgentNode node(s_, static_cast<int>(i), Pacing::kLockStep);
      OutputSample out;
      ASSERT_EQ(node.begin_step(0, out), StepStatus::kOk);
      node.finish_step(0, false, first[i]);
    }
    wire::Codec codec;
    for (long batch = 0; batch <= s_.steps(); batch += wire::kStepsPerTelemetryBatch) {
      for (StepTelemetry& step : first) {
        for (long k = batch; k < batch + wire::kStepsPerTelemetryBatch && k <= s_.steps(); ++k) {
          step.step = k;
          step.t = k * s_.dt;
          wire::append_step(step, codec);
        }
        agents_net_->publish(Channel::kTelemetry, static_cast<std::uint32_t>(step.agent), wire::encode_batch(codec));
      }
    }
    for (const StepTelemetry& step : first) {
      wire::AgentReportMsg report;
      report.set_agent(static_cast<std::uint32_t>(step.agent));
      report.set_ok(true);
      agents_net_->publish(Channel::kTelemetry, report.agent(), wire::encode_report(report, codec));
    }
  }
  /// Runs the coordinator over `net`; returns its exit status and fills `stderr_text`.
  int run(transport::Transport& net, std::string& stderr_text) {
    RunRecorder recorder(s_, out_.path());
    Coordinator coordinator(s_, options_, net, recorder, [](std::chrono::milliseconds) { return false; }, false);
    ::testing::internal::CaptureStderr();
    const int status = coordinator.run(Coordinator::SteadyClock::now());
    stderr_text = ::testing::internal::GetCapturedStderr();
    return status;
  }
  nlohmann::json summary() const { return test::read_json(out_.path() / "summary.json"); }
  std::vector<std::string> stops() {
    StopSink sink;
    agents_net_->take(Channel::kControl, sink);
    return sink.reasons;
  }
};

TEST_F(CoordinatorTest, ARestartedCoordinatorResumesAndPrintsTheRestartWarning) {
  control(wire::RunControlMsg::RUNNING, 2);
  whole_run();
  std::string err;
  EXPECT_EQ(run(*coordinator_net_, err), 0) << err;
  const nlohmann::json s = summary();
  EXPECT_EQ(s["status"], "ok");
  // Every agent's first batch was its steps 0-19: recording starts two batches on, at step 40.
  EXPECT_EQ(s["coordinator_gap"], nlohmann::json::parse("[0.0, 0.039]"));
  EXPECT_EQ(s["steps"], s_.steps() + 1 - 40);
  EXPECT_NE(err.find("resuming"), std::string::npos) << err;
  EXPECT_NE(err.find(" warn: this coordinator was restarted mid-run: it recorded from t = 0.04"),
            std::string::npos)
      << err;
  EXPECT_EQ(stops(), std::vector<std::string>{"ok"});
}

TEST_F(CoordinatorTest, AStopThatCannotBeSentFailsTheRunAndTheSummaryIsStillWritten) {
  control(wire::RunControlMsg::RUNNING, 1);
  whole_run();
  FailingControl net(*coordinator_net_, {wire::RunControlMsg::STOP});
  std::string err;
  EXPECT_EQ(run(net, err), 1);
  const nlohmann::json s = summary();
  EXPECT_EQ(s["status"], "failed");
  EXPECT_EQ(s["error"], "STOP was not sent: DDS write on control failed: test");
  EXPECT_EQ(s["steps"], s_.steps() + 1 - 40);  // what was recorded is kept
  EXPECT_NE(err.find("run failed: STOP was not sent"), std::string::npos) << err;
  EXPECT_TRUE(stops().empty());
}

TEST_F(CoordinatorTest, AStartThatCannotBeSentFailsTheRunAndNamesBothErrors) {
  for (const AgentSpec& a : s_.agents) control(wire::RunControlMsg::READY, a.id);
  FailingControl net(*coordinator_net_, {wire::RunControlMsg::CLOCK_PROBE, wire::RunControlMsg::START,
                                         wire::RunControlMsg::STOP});
  std::string err;
  EXPECT_EQ(run(net, err), 1);
  const nlohmann::json s = summary();
  EXPECT_EQ(s["status"], "failed");
  EXPECT_EQ(s["error"], "the run was not started: DDS write on control failed: test; "
                        "STOP was not sent: DDS write on control failed: test");
  EXPECT_EQ(s["steps"], 0);
  EXPECT_EQ(err.find("START"), std::string::npos) << err;  // no START line for scripts to act on
}

TEST_F(CoordinatorTest, AgentsNotReadyInTimeFailTheRunAndAreNamed) {
  control(wire::RunControlMsg::READY, 3);
  options_.timeout = std::chrono::seconds(0);
  std::string err;
  EXPECT_EQ(run(*coordinator_net_, err), 1);
  EXPECT_EQ(summary()["error"], "agents not ready after 0 s: 1, 2, 4");
  EXPECT_EQ(stops(), std::vector<std::string>{"failed"});
}

}  // namespace
}  // namespace tasksync
