// Protobuf encoding round trips, and the validation Protobuf itself does not do. Received outputs
// and run control: input_validator_test.cpp.

#include "tasksync/distributed/wire.hpp"

#include <gtest/gtest.h>

#include "eigen_compare.hpp"
#include "runtime/run_helpers.hpp"

namespace tasksync {
namespace {

TEST(Wire, TelemetryRoundTripChecksTheScenario) {
  const Scenario s = load_scenario(test::scenario_path("paper-sim-sync.yaml"));
  AgentNode node(s, 0, Pacing::kLockStep);
  OutputSample out;
  ASSERT_EQ(node.begin_step(0, out), StepStatus::kOk);
  StepTelemetry step;
  node.finish_step(0, true, step);
  wire::Codec codec;
  wire::append_step(step, codec);
  step.step = 1;
  wire::append_step(step, codec);
  ASSERT_EQ(wire::batch_size(codec), 2);
  const auto bytes = wire::encode_batch(codec);
  EXPECT_EQ(wire::batch_size(codec), 0);
  const std::vector<std::uint8_t> copy(bytes.begin(), bytes.end());
  wire::Codec receiver;
  ASSERT_TRUE(wire::parse_telemetry(copy, receiver));
  ASSERT_EQ(receiver.telemetry.batch().steps_size(), 2);
  StepTelemetry back;
  const CommunicationGraph graph = s.graph();
  ASSERT_TRUE(wire::decode_step(receiver.telemetry.batch().steps(1), s, graph, back));
  EXPECT_EQ(back.agent, 1);
  EXPECT_EQ(back.step, 1);
  EXPECT_TRUE(test::matrices_near(back.q, step.q, 0.0));
  EXPECT_TRUE(test::matrices_near(back.theta_hat, step.theta_hat, 0.0));
  wire::StepTelemetryMsg wrong = receiver.telemetry.batch().steps(0);
  wrong.set_agent(2);  // agent 2 has two joints, not three
  EXPECT_FALSE(wire::decode_step(wrong, s, graph, back));
  wrong.set_agent(1);
  wrong.set_step(s.steps() + 1);  // beyond the run
  EXPECT_FALSE(wire::decode_step(wrong, s, graph, back));
  wrong.set_step(1);
  wrong.set_status(static_cast<wire::StepStatusMsg>(7));  // no status this build knows
  EXPECT_FALSE(wire::decode_step(wrong, s, graph, back));
  wrong.set_status(wire::STEP_SINGULAR);
  ASSERT_TRUE(wire::decode_step(wrong, s, graph, back));
  EXPECT_EQ(back.status, StepStatus::kSingular);
  EXPECT_FALSE(wire::parse_telemetry(std::vector<std::uint8_t>{}, receiver));  // neither batch nor report
}

// An agent's account of a link reaches the coordinator whole: every field of the one type.
TEST(Wire, LinkStatisticsRoundTrip) {
  LinkResult r;
  r.sent = 999;  // the sender's to report: not carried
  r.received = 17;
  r.late_dropped = 3;
  r.duplicates = 2;
  r.reordered = 5;
  r.invalid.add(SampleReject::kStaleStep, 4);
  r.invalid.add(SampleReject::kMalformed);
  r.delay_p50 = 0.1;
  r.delay_p99 = 0.2;
  r.delay_max = 0.3;
  r.latency_p50 = -4e-5;  // a clock offset can make it negative
  r.latency_p99 = 5e-5;
  r.latency_max = 6e-5;
  r.effective_p50 = 0.11;
  r.effective_max = 0.31;
  r.effective_rate_max = 0.7;
  r.gaps = 6;
  r.health = {1, 2, 3, 4, 0.25, {}, 40};
  r.health.events = {{LinkEvent::Kind::kDeadlineMissed, 1.5, DropCause::kNone},
                     {LinkEvent::Kind::kDropped, 1.75, DropCause::kPeer},
                     {LinkEvent::Kind::kReadmitted, 3.0, DropCause::kNone}};

  wire::LinkStatsMsg stats;
  wire::put_link({r, {7, 8, 9}}, stats);
  EXPECT_EQ(stats.invalid(), 5u);
  const auto [back, sender] = wire::get_link(wire::LinkStatsMsg(stats));
  EXPECT_EQ(back.sent, 0);
  EXPECT_EQ(back.received, 17);
  EXPECT_EQ(back.late_dropped, 3);
  EXPECT_EQ(back.duplicates, 2);
  EXPECT_EQ(back.reordered, 5);
  EXPECT_EQ(back.invalid.to_json(), r.invalid.to_json());
  EXPECT_EQ(back.delay_p50, 0.1);
  EXPECT_EQ(back.delay_p99, 0.2);
  EXPECT_EQ(back.delay_max, 0.3);
  EXPECT_EQ(back.latency_p50, -4e-5);
  EXPECT_EQ(back.latency_p99, 5e-5);
  EXPECT_EQ(back.latency_max, 6e-5);
  EXPECT_EQ(back.effective_p50, 0.11);
  EXPECT_EQ(back.effective_max, 0.31);
  EXPECT_EQ(back.effective_rate_max, 0.7);
  EXPECT_EQ(back.gaps, 6);
  EXPECT_EQ(back.health.deadline_missed, 1);
  EXPECT_EQ(back.health.recovered, 2);
  EXPECT_EQ(back.health.dropped, 3);
  EXPECT_EQ(back.health.readmitted, 4);
  EXPECT_EQ(back.health.dropped_seconds, 0.25);
  EXPECT_EQ(back.health.events_total, 40);
  ASSERT_EQ(back.health.events.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.health.events[i].kind, r.health.events[i].kind) << i;
    EXPECT_EQ(back.health.events[i].t, r.health.events[i].t) << i;
    EXPECT_EQ(back.health.events[i].cause, r.health.events[i].cause) << i;
  }
  EXPECT_EQ(sender.deadline_missed, 7);
  EXPECT_EQ(sender.liveliness_lost, 8);
  EXPECT_EQ(sender.arrivals_overflowed, 9);

  // An event of a kind or cause this build does not know is left out, not cast.
  stats.mutable_health()->mutable_events(0)->set_kind(static_cast<wire::LinkEventMsg::Kind>(9));
  stats.mutable_health()->mutable_events(1)->set_cause(static_cast<wire::LinkEventMsg::Cause>(-1));
  EXPECT_EQ(wire::get_link(stats).result.health.events.size(), 1u);
}

TEST(Wire, ControlRoundTrip) {
  wire::RunControlMsg start;
  start.set_kind(wire::RunControlMsg::START);
  start.set_run_id("abc");
  start.set_start_wall_ns(99);
  wire::RunControlMsg back;
  ASSERT_TRUE(wire::decode_control(wire::encode_control(start), back));
  EXPECT_EQ(back.kind(), wire::RunControlMsg::START);
  EXPECT_EQ(back.start_wall_ns(), 99);
  EXPECT_FALSE(wire::decode_control({}, back));  // no kind
}

}  // namespace
}  // namespace tasksync
