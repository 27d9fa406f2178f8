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
  AgentNode node(s, 0);
  OutputSample out;
  ASSERT_EQ(node.begin_step(0, out), StepStatus::kOk);
  node.receive(out);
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
  ASSERT_TRUE(wire::decode_step(receiver.telemetry.batch().steps(1), s, back));
  EXPECT_EQ(back.agent, 1);
  EXPECT_EQ(back.step, 1);
  EXPECT_TRUE(test::matrices_near(back.q, step.q, 0.0));
  EXPECT_TRUE(test::matrices_near(back.theta_hat, step.theta_hat, 0.0));
  wire::StepTelemetry wrong = receiver.telemetry.batch().steps(0);
  wrong.set_agent(2);  // agent 2 has two joints, not three
  EXPECT_FALSE(wire::decode_step(wrong, s, back));
  wrong.set_agent(1);
  wrong.set_step(s.steps() + 1);  // beyond the run
  EXPECT_FALSE(wire::decode_step(wrong, s, back));
  EXPECT_FALSE(wire::parse_telemetry(std::vector<std::uint8_t>{}, receiver));  // neither batch nor report
}

TEST(Wire, ControlRoundTrip) {
  wire::RunControl start;
  start.set_kind(wire::RunControl::START);
  start.set_run_id("abc");
  start.set_start_wall_ns(99);
  wire::RunControl back;
  ASSERT_TRUE(wire::decode_control(wire::encode_control(start), back));
  EXPECT_EQ(back.kind(), wire::RunControl::START);
  EXPECT_EQ(back.start_wall_ns(), 99);
  EXPECT_FALSE(wire::decode_control({}, back));  // no kind
}

}  // namespace
}  // namespace tasksync
