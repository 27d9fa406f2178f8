// Protobuf encoding round trips, and the validation Protobuf itself does not do.

#include "tasksync/distributed/wire.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "eigen_compare.hpp"
#include "runtime/run_helpers.hpp"

namespace tasksync {
namespace {

OutputSample sample() {
  OutputSample s;
  s.sender = 3;
  s.step = 1234;
  s.send_time = 1.234;
  s.r = Eigen::Vector2d(0.5, -1.5);
  s.x = Eigen::Vector2d(1.2, 0.9);
  return s;
}

TEST(Wire, OutputRoundTrip) {
  wire::Codec codec;
  const auto bytes = wire::encode_output(sample(), 42, codec);
  const std::vector<std::uint8_t> copy(bytes.begin(), bytes.end());
  OutputSample out;
  std::int64_t wall = 0;
  ASSERT_TRUE(wire::decode_output(copy, 2, codec, out, &wall));
  EXPECT_EQ(out.sender, 3);
  EXPECT_EQ(out.step, 1234);
  EXPECT_EQ(out.send_time, 1.234);
  EXPECT_EQ(wall, 42);
  EXPECT_TRUE(test::matrices_near(out.r, sample().r, 0.0));
  EXPECT_TRUE(test::matrices_near(out.x, sample().x, 0.0));
}

TEST(Wire, RejectsInvalidOutputs) {
  wire::Codec codec;
  OutputSample out;
  auto encoded = [&](OutputSample s) {
    const auto bytes = wire::encode_output(s, 0, codec);
    return std::vector<std::uint8_t>(bytes.begin(), bytes.end());
  };
  EXPECT_FALSE(wire::decode_output(encoded(sample()), 3, codec, out));  // wrong task dimension
  OutputSample bad = sample();
  bad.r[1] = std::nan("");
  EXPECT_FALSE(wire::decode_output(encoded(bad), 2, codec, out));
  bad = sample();
  bad.send_time = -1.0;
  EXPECT_FALSE(wire::decode_output(encoded(bad), 2, codec, out));
  std::vector<std::uint8_t> truncated = encoded(sample());
  truncated.resize(truncated.size() - 3);
  EXPECT_FALSE(wire::decode_output(truncated, 2, codec, out));
  const std::vector<std::uint8_t> garbage{0xff, 0xff, 0xff, 0xff, 0x0f};
  EXPECT_FALSE(wire::decode_output(garbage, 2, codec, out));
  EXPECT_FALSE(wire::decode_output({}, 2, codec, out));  // empty: parses, but has no r
}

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
