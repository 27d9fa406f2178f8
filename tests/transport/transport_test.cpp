// The transport boundary over the in-memory bus and over real Cyclone DDS on loopback.

#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "tasksync/transport/dds_transport.hpp"
#include "tasksync/transport/memory_transport.hpp"

namespace tasksync::transport {
namespace {

struct Collect final : Sink {
  std::vector<std::pair<std::uint32_t, std::vector<std::uint8_t>>> got;
  void on_message(std::uint32_t key, std::span<const std::uint8_t> bytes) override {
    got.push_back({key, {bytes.begin(), bytes.end()}});
  }
};

/// A topic prefix no other test (or concurrent run) uses.
std::string unique_run_id(const char* test) { return std::string(test) + std::to_string(getpid()); }

TEST(MemoryTransport, DeliversInOrderToEveryEndpoint) {
  MemoryBus bus;
  auto a = bus.connect(), b = bus.connect();
  const std::vector<std::uint8_t> one{1, 2, 3}, two{4};
  a->publish(Channel::kOutput, 7, one);
  a->publish(Channel::kOutput, 8, two);
  Collect got;
  EXPECT_EQ(b->take(Channel::kOutput, got), 2);
  ASSERT_EQ(got.got.size(), 2u);
  EXPECT_EQ(got.got[0].first, 7u);
  EXPECT_EQ(got.got[0].second, one);
  EXPECT_EQ(got.got[1].second, two);
  EXPECT_EQ(b->take(Channel::kTelemetry, got), 0);
}

DdsOptions endpoint(const std::string& run_id, bool realtime, bool write, bool read) {
  DdsOptions o;
  o.run_id = run_id;
  o.realtime_outputs = realtime;
  o.output_sender = 5;
  o.output_subscriptions = {5};
  for (int c = 0; c < kChannelCount; ++c) {
    o.write[c] = write;
    o.read[c] = read;
  }
  return o;
}

TEST(DdsTransport, RoundTripOverLoopback) {
  const std::string run = unique_run_id("roundtrip");
  DdsTransport writer(endpoint(run, false, true, false));
  DdsTransport reader(endpoint(run, false, false, true));
  for (int tries = 0; tries < 200 && writer.matched_readers(Channel::kOutput) < 1; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(writer.matched_readers(Channel::kOutput), 1);
  EXPECT_EQ(reader.matched_writers(Channel::kOutput), 1);
  std::vector<std::uint8_t> payload(200);
  for (int k = 0; k < 100; ++k) {
    payload[0] = static_cast<std::uint8_t>(k);
    writer.publish(Channel::kOutput, 5, payload);
  }
  Collect got;
  for (int tries = 0; tries < 200 && got.got.size() < 100; ++tries) {
    reader.wait(std::chrono::milliseconds(10));
    reader.take(Channel::kOutput, got);
  }
  ASSERT_EQ(got.got.size(), 100u);  // reliable keep-all: nothing lost, in order
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(got.got[k].first, 5u);
    EXPECT_EQ(got.got[k].second[0], k);
    EXPECT_EQ(got.got[k].second.size(), 200u);
  }
}

TEST(DdsTransport, RunIdsKeepRunsApart) {
  DdsTransport a(endpoint(unique_run_id("apart_a"), false, true, false));
  DdsTransport b(endpoint(unique_run_id("apart_b"), false, false, true));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(a.matched_readers(Channel::kOutput), 0);
  a.publish(Channel::kOutput, 1, std::vector<std::uint8_t>{1});
  Collect got;
  b.wait(std::chrono::milliseconds(100));
  EXPECT_EQ(b.take(Channel::kOutput, got), 0);
}

TEST(DdsTransport, QosPerChannelAndClock) {
  const std::string run = unique_run_id("qos");
  const DdsTransport realtime(endpoint(run + "rt", true, true, true));
  const QosSummary rt_out = realtime.qos(Channel::kOutput, true);
  EXPECT_FALSE(rt_out.reliable);
  EXPECT_FALSE(rt_out.keep_all);
  EXPECT_EQ(rt_out.depth, kRealtimeOutputDepth);
  const QosSummary telemetry = realtime.qos(Channel::kTelemetry, false);
  EXPECT_TRUE(telemetry.reliable);
  EXPECT_TRUE(telemetry.keep_all);
  const QosSummary control = realtime.qos(Channel::kControl, true);
  EXPECT_TRUE(control.reliable);
  EXPECT_TRUE(control.transient_local);
  const DdsTransport virtual_clock(endpoint(run + "v", false, true, true));
  const QosSummary v_out = virtual_clock.qos(Channel::kOutput, false);
  EXPECT_TRUE(v_out.reliable);
  EXPECT_TRUE(v_out.keep_all);
}

TEST(DdsTransport, LateJoinerGetsTransientLocalControl) {
  const std::string run = unique_run_id("late");
  DdsTransport early(endpoint(run, false, true, false));
  early.publish(Channel::kControl, 0, std::vector<std::uint8_t>{9, 9});
  DdsTransport late(endpoint(run, false, false, true));
  Collect got;
  for (int tries = 0; tries < 200 && got.got.empty(); ++tries) {
    late.wait(std::chrono::milliseconds(10));
    late.take(Channel::kControl, got);
  }
  ASSERT_EQ(got.got.size(), 1u);
  EXPECT_EQ(got.got[0].second, (std::vector<std::uint8_t>{9, 9}));
}

}  // namespace
}  // namespace tasksync::transport
