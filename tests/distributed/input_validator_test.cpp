// Input validation of received outputs and run-control messages: every rejection reason from
// real encoded bytes, the counts per link, the rate-limited log, and that valid samples still
// reach the node.

#include "tasksync/distributed/input_validator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <regex>

#include "eigen_compare.hpp"
#include "runtime/run_helpers.hpp"

namespace tasksync {
namespace {

constexpr std::int64_t kWall = 1'700'000'000'000'000'000;  // a CLOCK_REALTIME stamp [ns]
constexpr std::int64_t kLatencyNs = 2'000'000;

std::vector<std::uint8_t> bytes_of(const google::protobuf::MessageLite& message) {
  const std::string s = message.SerializeAsString();
  return {s.begin(), s.end()};
}

/// Samples as the wire carries them: one OutputBatchMsg.
std::vector<std::uint8_t> batch_of(std::initializer_list<wire::AgentOutputMsg> samples) {
  wire::OutputBatchMsg batch;
  for (const wire::AgentOutputMsg& m : samples) *batch.add_samples() = m;
  return bytes_of(batch);
}
std::vector<std::uint8_t> bytes_of(const wire::AgentOutputMsg& sample) { return batch_of({sample}); }

/// Agent 1 of the paper's ring receives from agents 2 and 4; agent 3 is no neighbour of it.
class OutputValidation : public ::testing::Test {
 protected:
  explicit OutputValidation(std::vector<std::string> overrides = {},
                            const std::string& scenario = "paper-sim-delay25.yaml")
      : scenario_(load_scenario(test::scenario_path(scenario), overrides)),
        node_(scenario_, 0, Pacing::kVirtual),
        validator_(scenario_, node_, nullptr) {}  // the log has its own test

  /// A valid output of `sender` at `step`, as a message to alter before encoding.
  wire::AgentOutputMsg output(std::uint32_t sender, long step) const {
    wire::AgentOutputMsg m;
    m.set_sender(sender);
    m.set_step(static_cast<std::uint64_t>(step));
    m.set_send_time(step * scenario_.dt);
    m.set_wall_send_ns(kWall);
    for (double v : {0.5, -1.5}) m.add_r(v);
    for (double v : {1.2, 0.9}) m.add_x(v);
    return m;
  }

  /// Admits `bytes` keyed `key` while the receiver is at step `receiver_step`, taken 2 ms after
  /// the sender's stamp.
  wire::OutputVerdict check(std::uint32_t key, const std::vector<std::uint8_t>& bytes, long receiver_step = 0) {
    if (node_.step() != receiver_step) {
      EXPECT_EQ(node_.begin_step(receiver_step, own_), StepStatus::kOk);
    }
    return validator_.admit(key, bytes, kWall + kLatencyNs);
  }
  const RejectCounts<SampleReject>& rejected(int slot) const { return node_.links()[slot].rejected(); }
  /// The reason `bytes` keyed `key` is dropped for, or "accepted".
  std::string verdict(std::uint32_t key, const std::vector<std::uint8_t>& bytes, long receiver_step = 0) {
    const wire::OutputVerdict v = check(key, bytes, receiver_step);
    return v.accepted() ? "accepted" : to_string(*v.reject);
  }

  Scenario scenario_;
  AgentNode node_;
  wire::OutputValidator validator_;
  OutputSample own_;
};

TEST_F(OutputValidation, AcceptsValidSamplesOnTheirLinkAndTheyReachTheNode) {
  // Encoded as the agents encode them.
  OutputSample s;
  s.sender = 2;
  s.step = 0;
  s.send_time = 0.0;
  s.r = Eigen::Vector2d(0.5, -1.5);
  s.x = Eigen::Vector2d(1.2, 0.9);
  wire::Codec codec;
  const auto encoded = wire::encode_output(s, kWall, codec);
  const wire::OutputVerdict v = check(2, std::vector<std::uint8_t>(encoded.begin(), encoded.end()));
  ASSERT_TRUE(v.accepted());
  EXPECT_EQ(node_.links()[v.slot].sender(), 2);
  ASSERT_EQ(validator_.accepted().size(), 1u);
  const OutputSample& sample = validator_.accepted()[0].sample;
  EXPECT_EQ(sample.sender, 2);
  EXPECT_EQ(sample.step, 0);
  EXPECT_EQ(validator_.accepted()[0].wall_send_ns, kWall);
  EXPECT_TRUE(test::matrices_near(sample.r, s.r, 0.0));
  EXPECT_TRUE(test::matrices_near(sample.x, s.x, 0.0));
  EXPECT_EQ(node_.links()[v.slot].newest_step(), 0);  // filed on its link

  for (long k = 1; k <= 3; ++k) {
    for (std::uint32_t sender : {2u, 4u}) {
      ASSERT_EQ(verdict(sender, bytes_of(output(sender, k)), k), "accepted") << sender << " step " << k;
    }
  }
  const LinkResult from_2 = node_.links()[0].result(), from_4 = node_.links()[1].result();
  EXPECT_EQ(from_2.received + from_4.received, 7);
  EXPECT_TRUE(node_.has_received_through(3));
  EXPECT_EQ(rejected(0).total() + rejected(1).total(), 0);
  // Each accepted sample's publish-to-take latency is kept on its link.
  EXPECT_DOUBLE_EQ(from_2.latency_max, kLatencyNs * 1e-9);
  EXPECT_NEAR(from_4.latency_p50, kLatencyNs * 1e-9, 0.03 * kLatencyNs * 1e-9);
}

TEST_F(OutputValidation, RejectsUnknownSendersAndNonNeighboursWithoutALink) {
  EXPECT_EQ(verdict(9, bytes_of(output(9, 0))), "unknown_sender");
  EXPECT_EQ(verdict(0, bytes_of(output(0, 0))), "unknown_sender");  // the coordinator sends no outputs
  EXPECT_EQ(verdict(3, bytes_of(output(3, 0))), "not_neighbour");   // an agent, but 3 -> 1 is no link
  EXPECT_EQ(check(3, bytes_of(output(3, 0))).slot, -1);
  EXPECT_EQ(validator_.rejected_unattributed()[SampleReject::kUnknownSender], 2);
  EXPECT_EQ(validator_.rejected_unattributed()[SampleReject::kNotNeighbour], 2);
  EXPECT_EQ(rejected(0).total() + rejected(1).total(), 0);
}

TEST_F(OutputValidation, CapsTheSizeBeforeParsing) {
  // The longest encoding of every field fits the cap with room to spare.
  wire::AgentOutputMsg longest = output(2, 0);
  longest.set_sender(std::numeric_limits<std::uint32_t>::max());
  longest.set_step(std::numeric_limits<std::uint64_t>::max());
  longest.set_send_time(1.0);  // 0.0 is the default, which proto3 does not encode
  longest.set_wall_send_ns(-1);
  for (int i = 0; i < kMaxIncomingLinks; ++i) longest.add_hears(std::numeric_limits<std::uint32_t>::max());
  EXPECT_EQ(bytes_of(longest).size(), wire::max_batch_bytes(2, false, 1));
  wire::OutputBatchMsg full;
  for (long k = 0; k < kMaxOutputBatch; ++k) *full.add_samples() = longest;
  EXPECT_EQ(bytes_of(full).size(), wire::max_batch_bytes(2, false, kMaxOutputBatch));
  EXPECT_EQ(validator_.size_cap(), wire::max_batch_bytes(2, false, kMaxOutputBatch) + 64);

  wire::AgentOutputMsg big = output(2, 0);
  for (int i = 0; i < 400; ++i) big.add_r(0.0);  // would parse (and fail the dimension)
  EXPECT_EQ(verdict(2, bytes_of(big)), "oversized");
  std::vector<std::uint8_t> padded = bytes_of(output(2, 0));
  padded.resize(validator_.size_cap() + 1, 0);
  EXPECT_EQ(verdict(2, padded), "oversized");
  padded.resize(validator_.size_cap());  // at the cap it is parsed: zero bytes are no valid tag
  EXPECT_EQ(verdict(2, padded), "malformed");
}

TEST_F(OutputValidation, RejectsGarbageAndTruncations) {
  EXPECT_EQ(verdict(2, {0xff, 0xff, 0xff, 0xff, 0x0f}), "malformed");
  std::vector<std::uint8_t> truncated = bytes_of(output(2, 0));
  truncated.resize(truncated.size() - 3);
  EXPECT_EQ(verdict(2, truncated), "malformed");
  EXPECT_EQ(verdict(2, {}), "malformed");  // parses, as a batch of no samples
  EXPECT_EQ(verdict(2, batch_of({wire::AgentOutputMsg()})), "sender_mismatch");  // one sample, all defaults
  EXPECT_EQ(rejected(0)[SampleReject::kMalformed], 3);
}

// A batch is checked sample by sample, in order: the good ones are filed, each bad one is
// counted; a batch longer than any sender sends is dropped whole.
TEST_F(OutputValidation, ChecksEverySampleOfABatch) {
  wire::AgentOutputMsg bad = output(2, 3);
  bad.set_r(0, std::numeric_limits<double>::quiet_NaN());
  const wire::OutputVerdict v =
      check(2, batch_of({output(2, 1), output(2, 2), bad, output(2, 2), output(4, 4), output(2, 5)}));
  EXPECT_EQ(v.filed, 3);
  EXPECT_EQ(v.dropped, 3);
  ASSERT_EQ(validator_.accepted().size(), 3u);
  EXPECT_EQ(validator_.accepted()[1].sample.step, 2);
  EXPECT_EQ(validator_.accepted()[2].sample.step, 5);
  EXPECT_EQ(node_.links()[0].newest_step(), 5);
  EXPECT_EQ(rejected(0)[SampleReject::kNonFinite], 1);
  EXPECT_EQ(rejected(0)[SampleReject::kStaleStep], 1);
  EXPECT_EQ(rejected(0)[SampleReject::kSenderMismatch], 1);

  wire::OutputBatchMsg too_long;
  for (long k = 0; k <= kMaxOutputBatch; ++k) *too_long.add_samples() = output(2, 6 + k);
  EXPECT_EQ(verdict(2, bytes_of(too_long)), "malformed");
  EXPECT_EQ(node_.links()[0].newest_step(), 5);
}

TEST_F(OutputValidation, RejectsASenderOtherThanTheKey) {
  EXPECT_EQ(verdict(2, bytes_of(output(4, 0))), "sender_mismatch");
  EXPECT_EQ(verdict(4, bytes_of(output(3, 0))), "sender_mismatch");
}

TEST_F(OutputValidation, RejectsTheWrongDimension) {
  wire::AgentOutputMsg m = output(2, 0);
  m.add_r(0.0);
  EXPECT_EQ(verdict(2, bytes_of(m)), "wrong_dimension");
  m = output(2, 0);
  m.mutable_x()->RemoveLast();
  EXPECT_EQ(verdict(2, bytes_of(m)), "wrong_dimension");
}

TEST_F(OutputValidation, RejectsNonFiniteValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  wire::AgentOutputMsg m = output(2, 0);
  m.set_r(1, nan);
  EXPECT_EQ(verdict(2, bytes_of(m)), "non_finite");
  m = output(2, 0);
  m.set_x(0, -inf);
  EXPECT_EQ(verdict(2, bytes_of(m)), "non_finite");
  m = output(2, 0);
  m.set_send_time(inf);
  EXPECT_EQ(verdict(2, bytes_of(m)), "non_finite");
  m.set_send_time(nan);
  EXPECT_EQ(verdict(2, bytes_of(m)), "non_finite");
  EXPECT_EQ(rejected(0)[SampleReject::kNonFinite], 4);
}

TEST_F(OutputValidation, RejectsValuesBeyondTheDefaultBound) {
  ASSERT_EQ(scenario_.wire_max_abs_value, 1e3);
  wire::AgentOutputMsg m = output(2, 0);
  m.set_r(0, 1e3);  // the bound itself is allowed
  EXPECT_EQ(verdict(2, bytes_of(m)), "accepted");
  m = output(2, 1);
  m.set_x(1, -1e3 - 1e-9);
  EXPECT_EQ(verdict(2, bytes_of(m)), "out_of_bound");
}

class OutputValidationTightBound : public OutputValidation {
 protected:
  OutputValidationTightBound() : OutputValidation({"wire.max_abs_value=2.0"}) {}
};

TEST_F(OutputValidationTightBound, TheBoundComesFromTheScenario) {
  EXPECT_EQ(scenario_.wire_max_abs_value, 2.0);
  wire::AgentOutputMsg m = output(2, 0);
  m.set_r(0, 2.5);
  EXPECT_EQ(verdict(2, bytes_of(m)), "out_of_bound");
  m.set_r(0, -2.0);
  EXPECT_EQ(verdict(2, bytes_of(m)), "accepted");
}

TEST_F(OutputValidation, RejectsAReferenceTheScenarioDoesNotShare) {
  wire::AgentOutputMsg m = output(2, 0);
  for (double v : {0.1, -0.2, 1.0, 0.0}) m.add_reference(v);
  EXPECT_EQ(verdict(2, bytes_of(m)), "wrong_dimension");
}

/// Agent 1 is operator-target.yaml's leader, and every agent shares a reference [o (2); h; tau].
class OutputValidationSharedReference : public OutputValidation {
 protected:
  OutputValidationSharedReference() : OutputValidation({}, "operator-target.yaml") {}
  wire::AgentOutputMsg output_with(std::uint32_t sender, long step, std::initializer_list<double> reference) const {
    wire::AgentOutputMsg m = output(sender, step);
    for (double v : reference) m.add_reference(v);
    return m;
  }
};

TEST_F(OutputValidationSharedReference, AcceptsAReferenceOfMPlusTwoAndItReachesTheNode) {
  ASSERT_TRUE(scenario_.operator_spec.shares_reference());
  EXPECT_EQ(verdict(2, bytes_of(output_with(2, 0, {0.1, -0.2, 1.0, 0.0}))), "accepted");
  ASSERT_EQ(validator_.accepted().size(), 1u);
  EXPECT_TRUE(test::matrices_near(validator_.accepted()[0].sample.reference, Eigen::Vector4d(0.1, -0.2, 1.0, 0.0), 0.0));
  // The cap counts the reference: its longest encoding is 2 + 8 (m + 2) bytes more.
  wire::AgentOutputMsg longest = output_with(2, 0, {0.1, -0.2, 1.0, 0.0});
  longest.set_sender(std::numeric_limits<std::uint32_t>::max());
  longest.set_step(std::numeric_limits<std::uint64_t>::max());
  longest.set_send_time(1.0);
  longest.set_wall_send_ns(-1);
  for (int i = 0; i < kMaxIncomingLinks; ++i) longest.add_hears(std::numeric_limits<std::uint32_t>::max());
  EXPECT_EQ(bytes_of(longest).size(), wire::max_batch_bytes(2, true, 1));
  EXPECT_EQ(wire::max_batch_bytes(2, true, 1), wire::max_batch_bytes(2, false, 1) + 2 + 8 * 4);
  EXPECT_EQ(validator_.size_cap(), wire::max_batch_bytes(2, true, kMaxOutputBatch) + 64);
}

TEST_F(OutputValidationSharedReference, DropsAMissingWrongSizedNonFiniteOrOutOfRangeReference) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(verdict(2, bytes_of(output(2, 0))), "wrong_dimension");
  EXPECT_EQ(verdict(2, bytes_of(output_with(2, 0, {0.1, -0.2, 1.0}))), "wrong_dimension");
  EXPECT_EQ(verdict(2, bytes_of(output_with(2, 0, {0.1, -0.2, 1.0, 0.0, 0.0}))), "wrong_dimension");
  EXPECT_EQ(verdict(2, bytes_of(output_with(2, 0, {nan, -0.2, 1.0, 0.0}))), "non_finite");
  EXPECT_EQ(verdict(2, bytes_of(output_with(2, 0, {0.1, inf, 0.0, 0.0}))), "non_finite");
  EXPECT_EQ(verdict(2, bytes_of(output_with(2, 0, {0.1, -0.2, nan, 0.0}))), "non_finite");
  EXPECT_EQ(verdict(2, bytes_of(output_with(2, 0, {0.1, -0.2, 0.0, -inf}))), "non_finite");
  EXPECT_EQ(verdict(2, bytes_of(output_with(2, 0, {2e3, -0.2, 0.0, 0.0}))), "out_of_bound");
  EXPECT_EQ(verdict(2, bytes_of(output_with(2, 0, {0.1, -0.2, 1.5, 0.0}))), "out_of_bound");  // h in [0, 1]
  EXPECT_EQ(verdict(2, bytes_of(output_with(2, 0, {0.1, -0.2, -0.1, 0.0}))), "out_of_bound");
  EXPECT_EQ(verdict(2, bytes_of(output_with(2, 0, {0.1, -0.2, 1.0, 0.5}))), "out_of_bound");  // tau after t = 0
  EXPECT_EQ(rejected(0)[SampleReject::kWrongDimension], 3);
  EXPECT_EQ(rejected(0)[SampleReject::kNonFinite], 4);
  EXPECT_EQ(rejected(0)[SampleReject::kOutOfBound], 4);
  EXPECT_EQ(node_.links()[0].newest_step(), -1);  // none was filed
}

TEST_F(OutputValidation, RejectsWallStampsThatAreNoRealtimeClock) {
  wire::AgentOutputMsg m = output(2, 0);
  m.set_wall_send_ns(0);
  EXPECT_EQ(verdict(2, bytes_of(m)), "bad_wall_stamp");
  m.set_wall_send_ns(std::numeric_limits<std::int64_t>::min());  // now - stamp would overflow
  EXPECT_EQ(verdict(2, bytes_of(m)), "bad_wall_stamp");
}

TEST_F(OutputValidation, RejectsStepsPastTheRunOrOutOfReach) {
  const long lead = node_.bounds().lead(wire::agent_index(scenario_, 2));
  EXPECT_EQ(verdict(2, bytes_of(output(2, lead + 1)), 0), "step_out_of_range");
  EXPECT_EQ(verdict(2, bytes_of(output(2, lead + 1)), 1), "accepted");
  EXPECT_EQ(verdict(2, bytes_of(output(2, scenario_.steps() + 1)), scenario_.steps()), "step_out_of_range");
  wire::AgentOutputMsg m = output(2, 0);
  m.set_step(std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(verdict(2, bytes_of(m), scenario_.steps()), "step_out_of_range");
  // A far-future step was not accepted, so the genuine next sample still is.
  EXPECT_EQ(verdict(2, bytes_of(output(2, lead + 2)), 2), "accepted");
}

TEST_F(OutputValidation, RejectsReplayedAndOldSteps) {
  ASSERT_EQ(verdict(2, bytes_of(output(2, 5)), 5), "accepted");
  EXPECT_EQ(verdict(2, bytes_of(output(2, 5)), 5), "stale_step");  // replayed
  EXPECT_EQ(verdict(2, bytes_of(output(2, 3)), 5), "stale_step");  // older
  EXPECT_EQ(verdict(4, bytes_of(output(4, 3)), 5), "accepted");    // freshness is per link
  EXPECT_EQ(verdict(2, bytes_of(output(2, 6)), 6), "accepted");
  EXPECT_EQ(rejected(0)[SampleReject::kStaleStep], 2);
}

TEST_F(OutputValidation, RejectsOldSendTimesAndTimesThatAreNotTheStep) {
  ASSERT_EQ(verdict(2, bytes_of(output(2, 5)), 5), "accepted");
  wire::AgentOutputMsg m = output(2, 6);
  m.set_send_time(4 * scenario_.dt);  // newer step, older send time
  EXPECT_EQ(verdict(2, bytes_of(m), 6), "stale_send_time");
  m.set_send_time(5 * scenario_.dt);
  EXPECT_EQ(verdict(2, bytes_of(m), 6), "stale_send_time");
  m.set_send_time(6.5 * scenario_.dt);  // newer, but not t_6
  EXPECT_EQ(verdict(2, bytes_of(m), 6), "time_mismatch");
  m = output(4, 0);
  m.set_send_time(-1.0);
  EXPECT_EQ(verdict(4, bytes_of(m)), "time_mismatch");
}

TEST_F(OutputValidation, CountsEveryDropOnItsLinkByReason) {
  std::uint64_t messages = 0;
  auto send = [&](std::uint32_t key, const std::vector<std::uint8_t>& bytes, long k) {
    ++messages;
    return check(key, bytes, k).accepted();
  };
  long accepted = 0;
  for (long k = 0; k < 50; ++k) {
    accepted += send(2, bytes_of(output(2, k)), k);
    send(2, bytes_of(output(2, k)), k);         // a duplicate of each
    send(2, {0x0a, 0x80}, k);                   // garbage
    send(3, bytes_of(output(3, k)), k);         // not a neighbour
    accepted += send(4, bytes_of(output(4, k)), k);
  }
  EXPECT_EQ(accepted, 100);
  const RejectCounts<SampleReject>& on_2 = rejected(0);
  EXPECT_EQ(on_2[SampleReject::kStaleStep], 50);
  EXPECT_EQ(on_2[SampleReject::kMalformed], 50);
  EXPECT_EQ(on_2.total(), 100);
  EXPECT_EQ(rejected(1).total(), 0);
  EXPECT_EQ(validator_.rejected_unattributed()[SampleReject::kNotNeighbour], 50);
  EXPECT_EQ(accepted + on_2.total() + validator_.rejected_unattributed().total(), static_cast<long>(messages));
}

TEST_F(OutputValidation, LogsTheFirstDropOfEachReasonThenAtALimitedRate) {
  char* text = nullptr;
  std::size_t size = 0;
  std::FILE* log = open_memstream(&text, &size);
  ASSERT_NE(log, nullptr);
  wire::OutputValidator validator(scenario_, node_, log);
  for (int i = 0; i < 100; ++i) {
    validator.admit(2, std::vector<std::uint8_t>{0xff, 0xff, 0xff, 0xff, 0x0f}, kWall);
    validator.admit(9, bytes_of(output(9, 0)), kWall);
  }
  std::fclose(log);
  const std::string logged(text, size);
  std::free(text);
  // The log's one line format: ISO time, process, level, message.
  EXPECT_TRUE(std::regex_search(logged, std::regex("^\\d{4}-\\d\\d-\\d\\dT\\d\\d:\\d\\d:\\d\\d\\.\\d{3}Z [^ ]+ warn: "
                                                   "dropped an output keyed 2 \\(5 bytes\\): malformed: does not parse\n")))
      << logged;
  const std::string unknown =
      "dropped an output keyed 9 (" + std::to_string(bytes_of(output(9, 0)).size()) + " bytes): unknown_sender:";
  EXPECT_NE(logged.find(unknown), std::string::npos) << logged;
  // At most one line per reason per second: however slowly this loop ran, far fewer than 200.
  const auto lines = std::count(logged.begin(), logged.end(), '\n');
  EXPECT_GE(lines, 2);
  EXPECT_LT(lines, 20) << logged;
  EXPECT_EQ(rejected(0)[SampleReject::kMalformed], 100);  // every one counted
  EXPECT_EQ(validator.rejected_unattributed()[SampleReject::kUnknownSender], 100);
}

TEST(RejectCounts, RoundTripThroughAReport) {
  RejectCounts<SampleReject> counts;
  counts.add(SampleReject::kStaleStep, 3);
  counts.add(SampleReject::kOversized);
  wire::LinkStatsMsg stats;
  wire::put_counts(counts, *stats.mutable_invalid_by_reason());
  EXPECT_EQ(stats.invalid_by_reason().size(), RejectCounts<SampleReject>::kReasons);
  (*stats.mutable_invalid_by_reason())["from_a_newer_version"] = 7;  // ignored
  RejectCounts<SampleReject> back;
  back.add_named(stats.invalid_by_reason());
  EXPECT_EQ(back[SampleReject::kStaleStep], 3);
  EXPECT_EQ(back[SampleReject::kOversized], 1);
  EXPECT_EQ(back.total(), 4);
  const nlohmann::json json = back.to_json();
  EXPECT_EQ(json.size(), RejectCounts<SampleReject>::kReasons);
  EXPECT_EQ(json["stale_step"], 3);
  EXPECT_EQ(json["time_mismatch"], 0);
}

TEST(RejectLog, LogsTheFirstOfEachReasonThenAtMostOncePerInterval) {
  RejectLog<SampleReject> log(1.0);
  EXPECT_EQ(log.admit(SampleReject::kMalformed, 10.0), 0);  // the first one
  EXPECT_EQ(log.admit(SampleReject::kMalformed, 10.1), -1);
  EXPECT_EQ(log.admit(SampleReject::kMalformed, 10.9), -1);
  EXPECT_EQ(log.admit(SampleReject::kStaleStep, 10.9), 0);  // reasons are limited apart
  EXPECT_EQ(log.admit(SampleReject::kMalformed, 11.0), 2);  // a second later, with the unlogged
  EXPECT_EQ(log.admit(SampleReject::kMalformed, 11.5), -1);
  EXPECT_EQ(log.admit(SampleReject::kMalformed, 20.0), 1);
  EXPECT_EQ(log.admit(SampleReject::kMalformed, 30.0), 0);
}

/// Run control as agent 1 and the coordinator see it, run id "r1".
class ControlValidation : public ::testing::Test {
 protected:
  ControlValidation() : scenario_(load_scenario(test::scenario_path("paper-sim-delay25.yaml"))) {}

  static wire::RunControlMsg message(wire::RunControlMsg::Kind kind, std::uint32_t agent = 0) {
    wire::RunControlMsg m;
    m.set_kind(kind);
    m.set_agent(agent);
    m.set_run_id("r1");
    return m;
  }
  std::string verdict(std::uint32_t key, const std::vector<std::uint8_t>& bytes, bool realtime = false) {
    wire::ControlValidator validator(scenario_, "r1", realtime, nullptr);
    wire::RunControlMsg out;
    if (validator.check(key, bytes, out)) return "accepted";
    for (std::size_t i = 0; i < RejectCounts<ControlReject>::kReasons; ++i) {
      if (validator.rejected()[static_cast<ControlReject>(i)] == 1) return to_string(static_cast<ControlReject>(i));
    }
    return "dropped without a reason";
  }

  Scenario scenario_;
};

TEST_F(ControlValidation, AcceptsTheRunProtocol) {
  EXPECT_EQ(verdict(2, bytes_of(message(wire::RunControlMsg::READY, 2))), "accepted");
  wire::RunControlMsg start = message(wire::RunControlMsg::START);
  EXPECT_EQ(verdict(0, bytes_of(start)), "accepted");  // virtual clock: no start time
  start.set_start_wall_ns(kWall);
  EXPECT_EQ(verdict(0, bytes_of(start), true), "accepted");
  wire::RunControlMsg stop = message(wire::RunControlMsg::STOP);
  stop.set_reason("ok");
  EXPECT_EQ(verdict(0, bytes_of(stop)), "accepted");
  wire::RunControlMsg probe = message(wire::RunControlMsg::CLOCK_PROBE, 3);
  probe.set_probe_seq(1);
  probe.set_probe_t1_ns(kWall);
  EXPECT_EQ(verdict(0, bytes_of(probe)), "accepted");
  wire::RunControlMsg reply = message(wire::RunControlMsg::CLOCK_REPLY, 3);
  reply.set_probe_t1_ns(kWall);
  reply.set_probe_t2_ns(kWall + 10);
  reply.set_probe_t3_ns(kWall + 20);
  EXPECT_EQ(verdict(3, bytes_of(reply)), "accepted");
}

TEST_F(ControlValidation, RejectsOversizedAndMalformedMessages) {
  wire::RunControlMsg stop = message(wire::RunControlMsg::STOP);
  stop.set_reason(std::string(wire::kControlSizeCap, 'x'));
  EXPECT_EQ(verdict(0, bytes_of(stop)), "oversized");
  EXPECT_EQ(verdict(0, {0x08}), "malformed");  // a tag without its value
  EXPECT_EQ(verdict(0, {0xff, 0xff, 0xff}), "malformed");
}

TEST_F(ControlValidation, RejectsUnknownKindsAndOtherRuns) {
  EXPECT_EQ(verdict(0, {}), "unknown_kind");  // KIND_UNSPECIFIED
  // kind 42, run id "r1": proto3 keeps unknown enum values
  EXPECT_EQ(verdict(0, {0x08, 42, 0x1a, 2, 'r', '1'}), "unknown_kind");
  wire::RunControlMsg m = message(wire::RunControlMsg::STOP);
  m.set_run_id("another-run");
  EXPECT_EQ(verdict(0, bytes_of(m)), "wrong_run");
  m.set_run_id("\xff\xfe");  // not UTF-8: a bytes field, so no Protobuf log line, just another run
  EXPECT_EQ(verdict(0, bytes_of(m)), "wrong_run");
}

TEST_F(ControlValidation, RejectsWrongSenders) {
  EXPECT_EQ(verdict(3, bytes_of(message(wire::RunControlMsg::START))), "wrong_sender");  // an agent starting
  EXPECT_EQ(verdict(2, bytes_of(message(wire::RunControlMsg::STOP))), "wrong_sender");
  EXPECT_EQ(verdict(0, bytes_of(message(wire::RunControlMsg::READY, 0))), "wrong_sender");
  EXPECT_EQ(verdict(9, bytes_of(message(wire::RunControlMsg::READY, 9))), "unknown_sender");
  EXPECT_EQ(verdict(2, bytes_of(message(wire::RunControlMsg::READY, 3))), "sender_mismatch");
}

TEST_F(ControlValidation, RejectsBadFields) {
  EXPECT_EQ(verdict(0, bytes_of(message(wire::RunControlMsg::START)), true), "bad_field");  // no t = 0
  wire::RunControlMsg m = message(wire::RunControlMsg::START);
  m.set_start_wall_ns(-5);
  EXPECT_EQ(verdict(0, bytes_of(m)), "bad_field");
  EXPECT_EQ(verdict(0, bytes_of(message(wire::RunControlMsg::STOP, 2))), "bad_field");
  m = message(wire::RunControlMsg::STOP);
  m.set_reason("ok\x1b[2J");  // a terminal escape, for the agents' logs
  EXPECT_EQ(verdict(0, bytes_of(m)), "bad_field");
  m = message(wire::RunControlMsg::READY, 2);
  m.set_start_wall_ns(kWall);
  EXPECT_EQ(verdict(2, bytes_of(m)), "bad_field");
  m = message(wire::RunControlMsg::CLOCK_PROBE, 9);  // to no agent
  m.set_probe_t1_ns(kWall);
  EXPECT_EQ(verdict(0, bytes_of(m)), "bad_field");
  m = message(wire::RunControlMsg::CLOCK_REPLY, 2);
  m.set_probe_t1_ns(kWall);
  m.set_probe_t2_ns(std::numeric_limits<std::int64_t>::min());  // t2 - t1 would overflow
  m.set_probe_t3_ns(kWall);
  EXPECT_EQ(verdict(2, bytes_of(m)), "bad_field");
}


// Operator commands go from the coordinator to the leader (agent 1 of operator-target), keyed by
// the leader's id: an instance of their own on the control topic, apart from START's key 0.
TEST_F(ControlValidation, OperatorCommandsAreKeyedByTheirLeader) {
  scenario_ = load_scenario(test::scenario_path("operator-target.yaml"));
  wire::RunControlMsg m = message(wire::RunControlMsg::OPERATOR, 1);
  m.mutable_command()->set_active(true);
  m.mutable_command()->add_target(1.3);
  m.mutable_command()->add_target(0.95);
  EXPECT_EQ(wire::control_key(m), 1u);
  EXPECT_EQ(verdict(1, bytes_of(m)), "accepted");
  EXPECT_EQ(verdict(0, bytes_of(m)), "wrong_sender");  // START's instance
  EXPECT_EQ(verdict(2, bytes_of(m)), "wrong_sender");
  m.set_agent(2);  // addressed to a follower, under its key
  EXPECT_EQ(verdict(2, bytes_of(m)), "bad_field");
  EXPECT_EQ(wire::control_key(message(wire::RunControlMsg::START)), 0u);
}

}  // namespace
}  // namespace tasksync
