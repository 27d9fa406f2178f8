// The NTP-style clock offset estimate: its arithmetic on constructed exchanges, and the
// coordinator's probing against an agent over real Cyclone DDS on loopback.

#include "tasksync/distributed/clock_sync.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "runtime/run_helpers.hpp"
#include "tasksync/distributed/process_options.hpp"
#include "tasksync/distributed/wire.hpp"
#include "tasksync/scenario/scenario.hpp"
#include "tasksync/transport/dds_transport.hpp"

namespace tasksync {
namespace {

using transport::Channel;

constexpr std::int64_t kMs = 1'000'000;  // [ns]

/// An exchange with the agent's clock `offset` ahead, legs `out` and `back`, turnaround `hold` [ns].
ClockExchange exchange(std::int64_t offset, std::int64_t out, std::int64_t back, std::int64_t hold) {
  ClockExchange e;
  e.t1 = 1'000 * kMs;
  e.t2 = e.t1 + out + offset;
  e.t3 = e.t2 + hold;
  e.t4 = e.t3 - offset + back;
  return e;
}

TEST(ClockSync, SymmetricLegsGiveTheOffsetExactly) {
  const ClockExchange e = exchange(-7 * kMs, 2 * kMs, 2 * kMs, 5 * kMs);
  EXPECT_DOUBLE_EQ(e.offset(), -7e-3);
  EXPECT_DOUBLE_EQ(e.round_trip(), 4e-3);  // the turnaround is not part of it
}

TEST(ClockSync, AsymmetricLegsErrWithinHalfTheRoundTrip) {
  for (const std::int64_t out : {0L, kMs / 10, 3 * kMs, 9 * kMs}) {
    const ClockExchange e = exchange(4 * kMs, out, 9 * kMs - out, kMs);
    EXPECT_NEAR(e.offset() - 4e-3, (out - (9 * kMs - out)) * 0.5e-9, 1e-12);
    EXPECT_LE(std::abs(e.offset() - 4e-3), e.round_trip() / 2 + 1e-12);
  }
}

TEST(ClockSync, KeepsTheExchangeWithTheShortestRoundTrip) {
  ClockEstimate estimate;
  EXPECT_TRUE(std::isnan(estimate.offset));
  estimate.add(exchange(3 * kMs, 1 * kMs, 5 * kMs, 0));  // round trip 6 ms, offset error -2 ms
  estimate.add(exchange(3 * kMs, kMs / 2, kMs / 2, 0));  // 1 ms, exact
  estimate.add(exchange(3 * kMs, 4 * kMs, 0, 0));        // 4 ms, +2 ms
  EXPECT_EQ(estimate.exchanges, 3);
  EXPECT_DOUBLE_EQ(estimate.round_trip, 1e-3);
  EXPECT_DOUBLE_EQ(estimate.offset, 3e-3);
}

TEST(ClockSync, FlagsOnlyAnOffsetBeyondItsBoundAndTheLatencyShare) {
  ClockEstimate e;
  e.offset = 5e-3;
  e.round_trip = 0.2e-3;
  EXPECT_TRUE(clock_offset_suspect(e, 1e-3));     // 5 ms against 1 ms latencies
  EXPECT_FALSE(clock_offset_suspect(e, 100e-3));  // 5 % of 100 ms
  e.offset = -80e-6;
  EXPECT_FALSE(clock_offset_suspect(e, 0.5e-3));  // within +-0.1 ms: could be zero
  EXPECT_FALSE(clock_offset_suspect(e, std::nan("")));
  EXPECT_FALSE(clock_offset_suspect(ClockEstimate{}, 1e-3));
}

// Agent 2's host runs 5 ms ahead; every link's true latency is 1 ms.
TEST(ClockSync, SummaryCorrectsLatenciesAndFlagsTheSkewedAgent) {
  const Scenario s = load_scenario(std::string(TASKSYNC_SCENARIO_DIR) + "/paper-sim-delay25.yaml", {});
  std::vector<ClockEstimate> clocks(4);
  for (ClockEstimate& c : clocks) c.add(exchange(0, kMs / 10, kMs / 10, kMs));
  clocks[1] = {};
  clocks[1].add(exchange(5 * kMs, kMs / 10, kMs / 10, kMs));
  std::vector<LinkResult> latency(s.links.size());
  for (std::size_t k = 0; k < s.links.size(); ++k) {
    const double skew = clocks[s.links[k].to].offset - clocks[s.links[k].from].offset;  // receiver minus sender
    latency[k].latency_p50 = 1e-3 + skew;
    latency[k].latency_p99 = 2e-3 + skew;
    latency[k].latency_max = 3e-3 + skew;
  }
  std::vector<std::string> warnings;
  const SummaryAdditions keys = clock_summary(s, clocks, true, latency, warnings);
  for (std::size_t k = 0; k < s.links.size(); ++k) {
    EXPECT_NEAR(keys.links[k]["network_latency_corrected_p50"].get<double>(), 1e-3, 1e-12) << k;
    EXPECT_NEAR(keys.links[k]["network_latency_corrected_max"].get<double>(), 3e-3, 1e-12) << k;
  }
  EXPECT_DOUBLE_EQ(keys.agents["2"]["clock_offset_s"].get<double>(), 5e-3);
  EXPECT_DOUBLE_EQ(keys.agents["2"]["clock_offset_rtt_s"].get<double>(), 0.2e-3);
  EXPECT_TRUE(keys.agents["2"]["clock_offset_warning"].get<bool>());
  for (const char* id : {"1", "3", "4"}) EXPECT_FALSE(keys.agents[id]["clock_offset_warning"].get<bool>()) << id;
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("agent 2's clock is +5.000 ms off"), std::string::npos) << warnings[0];

  // An agent that never answered: null offset, named when the exchange took place.
  clocks[3] = {};
  warnings.clear();
  const SummaryAdditions silent = clock_summary(s, clocks, true, latency, warnings);
  EXPECT_TRUE(silent.agents["4"]["clock_offset_s"].is_null());
  EXPECT_TRUE(silent.links[6]["network_latency_corrected_p50"].is_null());  // 4->1
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[1].find("agent 4 answered no clock probe"), std::string::npos) << warnings[1];
}

/// The coordinator's end (probes out on kControl, replies in on kStatus) or an agent's.
transport::DdsOptions control_endpoint(const std::string& run_id, bool coordinator) {
  transport::DdsOptions o;
  o.run_id = run_id;
  o.write[static_cast<int>(coordinator ? Channel::kControl : Channel::kStatus)] = true;
  o.read[static_cast<int>(coordinator ? Channel::kStatus : Channel::kControl)] = true;
  return o;
}

/// Answers the probes for agent `id` as `tasksync agent` does before START, until `stop`, and
/// counts the probes for other agents.
class Responder final : public transport::Sink {
 public:
  Responder(const std::string& run_id, std::uint32_t id, std::atomic<bool>& stop)
      : run_id_(run_id), id_(id), net_(control_endpoint(run_id, false)), thread_([this, &stop] {
          while (!stop) {
            net_.wait(std::chrono::milliseconds(5));
            net_.take(Channel::kControl, *this);
          }
        }) {}
  ~Responder() override { thread_.join(); }
  void on_message(std::uint32_t, std::span<const std::uint8_t> bytes, std::int64_t arrival_ns) override {
    const std::int64_t t2 = arrival_ns;
    wire::RunControlMsg m;
    if (!wire::decode_control(bytes, m) || m.run_id() != run_id_ || m.kind() != wire::RunControlMsg::CLOCK_PROBE) {
      return;
    }
    if (m.agent() != id_) {
      ++probes_for_others;
      return;
    }
    net_.publish(Channel::kStatus, id_, wire::encode_control(clock_reply(m, t2, realtime_ns())));
    net_.flush();
  }
  transport::DdsTransport& net() { return net_; }
  std::atomic<int> probes_for_others{0};

 private:
  std::string run_id_;
  std::uint32_t id_;
  transport::DdsTransport net_;
  std::thread thread_;
};

TEST(ClockSync, ProbesOverDdsOnOneHostFindNoOffsetBeyondTheBound) {
  const std::string run = "clock" + std::to_string(getpid());
  std::atomic<bool> stop{false};
  transport::DdsTransport coordinator(control_endpoint(run, true));
  {
    Responder agent(run, 3, stop);
    for (int tries = 0; tries < 300 && (coordinator.matched_readers(Channel::kControl) < 1 ||
                                        agent.net().matched_readers(Channel::kStatus) < 1);
         ++tries) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    // Agent 5 does not exist.
    const Scenario scenario = load_scenario(test::scenario_path("paper-sim-base.yaml"));
    wire::ControlValidator validator(scenario, run, false, nullptr);
    const std::vector<ClockEstimate> e = probe_clocks(coordinator, run, validator, {3, 5},
                                                      {.rounds = 6, .reply_timeout = std::chrono::milliseconds(200)});
    stop = true;
    ASSERT_EQ(e.size(), 2u);
    EXPECT_EQ(e[0].exchanges, 6);
    EXPECT_GT(e[0].round_trip, 0.0);
    // One clock: the estimate's error is the offset itself, bounded by half the round trip.
    EXPECT_LE(std::abs(e[0].offset), e[0].round_trip / 2) << e[0].offset << " s, rtt " << e[0].round_trip << " s";
    EXPECT_EQ(e[1].exchanges, 0);
    EXPECT_TRUE(std::isnan(e[1].offset));
    EXPECT_EQ(agent.probes_for_others, 2);  // after two unanswered probes it is left alone
  }
}

}  // namespace
}  // namespace tasksync
