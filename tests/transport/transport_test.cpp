// The transport boundary over the in-memory bus and over real Cyclone DDS on loopback.

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <thread>

#include "tasksync/transport/dds_transport.hpp"
#include "tasksync/transport/memory_transport.hpp"

extern char** environ;

namespace tasksync::transport {
namespace {

struct Collect final : Sink {
  std::vector<std::pair<std::uint32_t, std::vector<std::uint8_t>>> got;
  std::vector<std::int64_t> arrivals;  ///< each message's arrival stamp [ns]
  void on_message(std::uint32_t key, std::span<const std::uint8_t> bytes, std::int64_t arrival_ns) override {
    got.push_back({key, {bytes.begin(), bytes.end()}});
    arrivals.push_back(arrival_ns);
  }
};

/// Throws on the message whose first byte is `poison`, after noting it as every other.
struct ThrowOn final : Sink {
  explicit ThrowOn(std::uint8_t poison) : poison(poison) {}
  std::uint8_t poison;
  std::vector<std::uint8_t> firsts;  ///< first byte of each message handed over
  void on_message(std::uint32_t, std::span<const std::uint8_t> bytes, std::int64_t) override {
    firsts.push_back(bytes[0]);
    if (bytes[0] == poison) throw std::runtime_error("the sink fails");
  }
};

std::vector<std::uint8_t> firsts(const Collect& c) {
  std::vector<std::uint8_t> out;
  for (const auto& [key, bytes] : c.got) out.push_back(bytes[0]);
  return out;
}

/// Messages 0..4 on `channel` from `writer`; sinks at `reader` throw on 2, then on 3: each take()
/// passes the exception on and hands what follows to the next take(), which still works after.
void check_sink_that_throws(Transport& writer, Transport& reader, Channel channel = Channel::kTelemetry) {
  for (std::uint8_t k = 0; k < 5; ++k) ASSERT_TRUE(writer.publish(channel, 5, std::vector<std::uint8_t>{k}));
  writer.flush();
  ThrowOn on_2(2);
  bool threw = false;
  for (int tries = 0; tries < 200 && !threw; ++tries) {
    reader.wait(std::chrono::milliseconds(10));
    try {
      reader.take(channel, on_2);
    } catch (const std::runtime_error&) {
      threw = true;
    }
  }
  ASSERT_TRUE(threw);
  EXPECT_EQ(on_2.firsts, (std::vector<std::uint8_t>{0, 1, 2}));
  ThrowOn on_3(3);
  EXPECT_THROW(reader.take(channel, on_3), std::runtime_error);
  EXPECT_EQ(on_3.firsts, (std::vector<std::uint8_t>{3}));
  ASSERT_TRUE(writer.publish(channel, 5, std::vector<std::uint8_t>{5}));
  writer.flush();
  Collect rest;
  for (int tries = 0; tries < 200 && rest.got.size() < 2; ++tries) {
    reader.wait(std::chrono::milliseconds(10));
    reader.take(channel, rest);
  }
  EXPECT_EQ(firsts(rest), (std::vector<std::uint8_t>{4, 5}));
}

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

// A message arrives when it is published: it carries the bus clock's time of the publish.
TEST(MemoryTransport, StampsArrivalAtPublish) {
  MemoryBus bus;
  std::int64_t now_ns = 1'000;
  bus.set_clock([&] { return now_ns; });
  auto a = bus.connect(), b = bus.connect();
  a->publish(Channel::kOutput, 7, std::vector<std::uint8_t>{1});
  now_ns = 5'000;
  a->publish(Channel::kControl, 7, std::vector<std::uint8_t>{2});
  now_ns = 9'000;  // taken later: the stamps stay
  Collect output, control;
  b->take(Channel::kOutput, output);
  b->take(Channel::kControl, control);
  EXPECT_EQ(output.arrivals, (std::vector<std::int64_t>{1'000}));
  EXPECT_EQ(control.arrivals, (std::vector<std::int64_t>{5'000}));
}

// As over DDS: an endpoint reads the outputs of the senders it subscribes to, everything on the
// other channels, and counts the others as matched; the peers hook runs on take and wait.
TEST(MemoryTransport, SubscriptionsMatchesAndThePeersHook) {
  MemoryBus bus;
  auto agent = bus.connect({2, 4});
  EXPECT_EQ(agent->matched_writers(Channel::kOutput), 0);
  auto peer = bus.connect();
  EXPECT_EQ(agent->matched_readers(Channel::kTelemetry), 1);
  int hook_runs = 0;
  bus.set_peers([&] {
    ++hook_runs;
    for (const std::uint32_t sender : {2u, 3u, 4u}) peer->publish(Channel::kOutput, sender, std::vector<std::uint8_t>{1});
    Collect ignored;
    peer->take(Channel::kOutput, ignored);  // not re-entered
  });
  agent->wait(std::chrono::milliseconds(1));
  EXPECT_EQ(hook_runs, 1);
  Collect got;
  EXPECT_EQ(agent->take(Channel::kOutput, got), 4);  // the hook ran again first: twice 2 and 4
  EXPECT_EQ(hook_runs, 2);
  for (const auto& [key, bytes] : got.got) EXPECT_NE(key, 3u);
  EXPECT_TRUE(agent->sender_status(1).alive);
  agent->set_sender_status(1, {false, {0, 1}});
  EXPECT_FALSE(agent->sender_status(1).alive);
  EXPECT_THROW(agent->sender_status(2), std::out_of_range);
}

TEST(MemoryTransport, SinkThatThrowsLosesNothingAfterIt) {
  MemoryBus bus;
  auto a = bus.connect(), b = bus.connect();
  check_sink_that_throws(*a, *b);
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

/// Waits (2 s at most) until `writer`'s endpoints on `channels` have each matched a reader.
bool matched(const DdsTransport& writer, std::initializer_list<Channel> channels) {
  for (int tries = 0; tries < 200; ++tries) {
    if (std::all_of(channels.begin(), channels.end(), [&](Channel c) { return writer.matched_readers(c) >= 1; })) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(DdsTransport, RoundTripOverLoopback) {
  const std::string run = unique_run_id("roundtrip");
  DdsTransport writer(endpoint(run, false, true, false));
  DdsTransport reader(endpoint(run, false, false, true));
  ASSERT_TRUE(matched(writer, {Channel::kOutput}));
  EXPECT_EQ(writer.matched_readers(Channel::kOutput), 1);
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
  for (const Channel c : {Channel::kControl, Channel::kStatus}) {  // a restarted process reads the last of each
    const QosSummary control = realtime.qos(c, true);
    EXPECT_TRUE(control.reliable);
    EXPECT_TRUE(control.transient_local);
  }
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

TEST(DdsTransport, SinkThatThrowsLosesNothingAfterIt) {
  const std::string run = unique_run_id("throwing_sink");
  DdsTransport writer(endpoint(run, false, true, false));
  DdsTransport reader(endpoint(run, false, false, true));
  ASSERT_TRUE(matched(writer, {Channel::kTelemetry}));
  check_sink_that_throws(writer, reader);
}

// A writer that outpaces the sink cannot keep take() from returning: one take() hands over at
// most kMaxTakePerReader and leaves the rest, in order and whole, for the next ones. Before the
// bound, the coordinator's take() of 128 agents' telemetry never returned under the virtual
// clock, and its live view went unserved for the whole run.
TEST(DdsTransport, TakeReturnsWhileAWriterOutpacesTheSink) {
  const std::string run = unique_run_id("outpaced_sink");
  DdsTransport writer(endpoint(run, false, true, false));
  DdsTransport reader(endpoint(run, false, false, true));
  ASSERT_TRUE(matched(writer, {Channel::kTelemetry}));
  std::atomic<bool> stop = false, writer_done = false;
  std::uint32_t published = 0;
  std::thread writing([&] {
    // Until told, or 20 s: long enough that a take() which drains a live writer ends after it.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!stop && std::chrono::steady_clock::now() < give_up) {
      std::vector<std::uint8_t> counter(4);
      std::memcpy(counter.data(), &published, 4);
      if (writer.publish(Channel::kTelemetry, 1, counter)) ++published;
    }
    writer.flush();
    writer_done = true;
  });
  // While `slow` and the writer runs, 100 us a message: far slower than the writer.
  struct Counters final : Sink {
    explicit Counters(const std::atomic<bool>& writer_done) : writer_done(writer_done) {}
    const std::atomic<bool>& writer_done;
    bool slow = false;
    std::vector<std::uint32_t> got;
    void on_message(std::uint32_t, std::span<const std::uint8_t> bytes, std::int64_t) override {
      std::uint32_t k;
      std::memcpy(&k, bytes.data(), 4);
      got.push_back(k);
      if (slow && !writer_done) std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  } sink(writer_done);
  for (int tries = 0; tries < 200 && sink.got.empty(); ++tries) {
    reader.wait(std::chrono::milliseconds(10));
    reader.take(Channel::kTelemetry, sink);
  }
  ASSERT_FALSE(sink.got.empty());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the writer gets ahead
  sink.slow = true;
  const int one_take = reader.take(Channel::kTelemetry, sink);
  const bool writer_was_running = !writer_done;
  sink.slow = false;
  stop = true;
  writing.join();
  EXPECT_TRUE(writer_was_running) << "take() returned only after the writer had stopped";
  EXPECT_LE(one_take, DdsTransport::kMaxTakePerReader);
  // Nothing lost: the rest arrives in order in the next takes.
  for (int tries = 0; tries < 1000 && sink.got.size() < published; ++tries) {
    reader.wait(std::chrono::milliseconds(10));
    reader.take(Channel::kTelemetry, sink);
  }
  ASSERT_EQ(sink.got.size(), published);
  for (std::uint32_t k = 0; k < published; ++k) ASSERT_EQ(sink.got[k], k);
}

// Real-time outputs are stamped by the reader's listener when they arrive, not when taken: taken
// 50 ms after they were published, every stamp still lies within a few ms of its publish.
TEST(DdsTransport, RealtimeOutputsAreStampedOnArrival) {
  const std::string run = unique_run_id("arrival_stamp");
  DdsTransport writer(endpoint(run, true, true, false));
  DdsTransport reader(endpoint(run, true, false, true));
  ASSERT_TRUE(matched(writer, {Channel::kOutput}));
  std::vector<std::int64_t> before, after;  // each publish's bounds [ns]
  for (std::uint8_t k = 0; k < 5; ++k) {
    before.push_back(realtime_ns());
    ASSERT_TRUE(writer.publish(Channel::kOutput, 5, std::vector<std::uint8_t>{k}));
    after.push_back(realtime_ns());
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  Collect got;
  const std::int64_t taken_ns = realtime_ns();
  for (int tries = 0; tries < 200 && got.got.size() < 5; ++tries) {
    reader.take(Channel::kOutput, got);
    reader.wait(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(got.got.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(got.got[k].second[0], k);
    EXPECT_GE(got.arrivals[k], before[k]) << k;
    EXPECT_LE(got.arrivals[k], after[k] + 3'000'000) << k;  // 3 ms, against a take >= 50 ms late
    EXPECT_LT(got.arrivals[k], taken_ns) << k;
  }
}

// The arrival queue holds the newest kRealtimeOutputDepth samples of a sender that are not taken,
// and counts the ones it pushed out; an arrival wakes wait().
TEST(DdsTransport, ArrivalQueueKeepsTheNewestAndCountsTheOverflow) {
  const std::string run = unique_run_id("arrival_overflow");
  DdsTransport writer(endpoint(run, true, true, false));
  DdsTransport reader(endpoint(run, true, false, true));
  ASSERT_TRUE(matched(writer, {Channel::kOutput}));
  constexpr int kExtra = 10;
  for (int k = 0; k < kRealtimeOutputDepth + kExtra; ++k) {
    ASSERT_TRUE(writer.publish(Channel::kOutput, 5, std::vector<std::uint8_t>{static_cast<std::uint8_t>(k)}));
  }
  const auto waited_from = std::chrono::steady_clock::now();
  reader.wait(std::chrono::seconds(20));
  EXPECT_LT(std::chrono::steady_clock::now() - waited_from, std::chrono::seconds(10)) << "wait() missed the arrivals";
  for (int tries = 0; tries < 200 && reader.sender_status(0).counters.arrivals_overflowed < kExtra; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(reader.sender_status(0).counters.arrivals_overflowed, kExtra);
  Collect got;
  for (int tries = 0; tries < 200 && got.got.size() < static_cast<std::size_t>(kRealtimeOutputDepth); ++tries) {
    reader.take(Channel::kOutput, got);
  }
  ASSERT_EQ(got.got.size(), static_cast<std::size_t>(kRealtimeOutputDepth));
  for (int k = 0; k < kRealtimeOutputDepth; ++k) EXPECT_EQ(got.got[k].second[0], k + kExtra) << k;
  EXPECT_EQ(reader.take(Channel::kOutput, got), 0);
}

TEST(DdsTransport, SinkThatThrowsOnRealtimeOutputsLosesNothingAfterIt) {
  const std::string run = unique_run_id("throwing_sink_rt");
  DdsTransport writer(endpoint(run, true, true, false));
  DdsTransport reader(endpoint(run, true, false, true));
  ASSERT_TRUE(matched(writer, {Channel::kOutput}));
  check_sink_that_throws(writer, reader, Channel::kOutput);
}

/// A reader in another process (stalled_reader.cpp) that matches `run`'s telemetry and control
/// writers, then stops: it acknowledges nothing from then on. Killed when this goes.
class StalledReader {
 public:
  explicit StalledReader(const std::string& run) {
    std::string bin = TASKSYNC_STALLED_READER_BIN;
    std::vector<char*> args{bin.data(), const_cast<char*>(run.c_str()), nullptr};
    if (posix_spawn(&pid_, args[0], nullptr, nullptr, args.data(), environ) != 0) pid_ = -1;
  }
  ~StalledReader() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  StalledReader(const StalledReader&) = delete;
  StalledReader& operator=(const StalledReader&) = delete;
  /// Waits until the process has stopped itself (it matched both writers): false if it ended.
  bool stopped() {
    int status = 0;
    if (pid_ <= 0 || waitpid(pid_, &status, WUNTRACED) != pid_) return false;
    if (WIFSTOPPED(status)) return true;
    pid_ = -1;  // reaped
    return false;
  }

 private:
  pid_t pid_ = -1;
};

/// A writer of telemetry and control that never waits for room on telemetry, and a stalled
/// reader of both in another process.
struct StalledRun {
  explicit StalledRun(const char* test)
      : writer([&] {
          DdsOptions o = endpoint(unique_run_id(test), false, true, false);
          o.telemetry_blocking = 0.0;
          return o;
        }()),
        reader(unique_run_id(test)) {}
  /// The reader has stopped, and the writer knows it as matched on both channels.
  bool stalled() { return reader.stopped() && matched(writer, {Channel::kTelemetry, Channel::kControl}); }
  DdsTransport writer;
  StalledReader reader;
};

TEST(DdsTransport, TelemetryWithNoRoomIsDropped) {
  StalledRun run("telemetry_no_room");
  ASSERT_TRUE(run.stalled());
  const std::vector<std::uint8_t> payload(16 * 1024);
  int sent = 0;
  while (sent < 1000 && run.writer.publish(Channel::kTelemetry, 1, payload)) ++sent;
  EXPECT_LT(sent, 1000) << "16 MB unacknowledged and still room";
  EXPECT_FALSE(run.writer.publish(Channel::kTelemetry, 1, payload));
}

// Cyclone never blocks a keep-last writer, and control's is one: a stalled reader cannot make a
// control publish fail for want of room (a keep-all one would throw here after 10 s).
TEST(DdsTransport, ControlToStalledReaderIsNotDropped) {
  StalledRun run("control_stalled");
  ASSERT_TRUE(run.stalled());
  const std::vector<std::uint8_t> payload(16 * 1024);
  // A new key each time, so that no message replaces an unacknowledged one of its key.
  int sent = 0;
  for (std::uint32_t key = 0; key < 100; ++key) sent += run.writer.publish(Channel::kControl, key, payload);
  EXPECT_EQ(sent, 100);
}

TEST(DdsTransport, ControlThatCannotBeSentThrows) {
  DdsOptions o = endpoint(unique_run_id("control_oversize"), false, true, false);
  // Cyclone refuses to send samples above MaxSampleSize.
  o.config = loopback_config();
  o.config.replace(o.config.find("</Domain>"), 0, "<Internal><MaxSampleSize>1024 B</MaxSampleSize></Internal>");
  DdsTransport writer(o);
  EXPECT_TRUE(writer.publish(Channel::kControl, 1, std::vector<std::uint8_t>(100)));
  std::string error;
  try {
    writer.publish(Channel::kControl, 1, std::vector<std::uint8_t>(4096));
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("DDS write on control failed: "), std::string::npos) << error;
}

}  // namespace
}  // namespace tasksync::transport
