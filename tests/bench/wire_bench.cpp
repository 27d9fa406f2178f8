// What one period of `tasksync agent --clock realtime` does besides the control step
// (docs/performance.md, "The control thread, per period"): encode r_i, publish it over DDS, take
// and validate a neighbour's sample, build and encode the telemetry batch. The setting is
// agent 1 of paper-sim-delay25.yaml (3 links) and its neighbour agent 2; the DDS peer is a
// second process on loopback, as a neighbour is.

#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "tasksync/distributed/input_validator.hpp"
#include "tasksync/distributed/wire.hpp"
#include "tasksync/transport/dds_transport.hpp"

namespace tasksync {
namespace {

constexpr std::int64_t kWallNs = 1'700'000'000'000'000'000;

const Scenario& scenario() {
  static const Scenario s = [] {
    const char* dir = std::getenv("TASKSYNC_SCENARIOS");
    return load_scenario(std::string(dir ? dir : TASKSYNC_SCENARIO_DIR) + "/paper-sim-delay25.yaml");
  }();
  return s;
}

/// The nodes of agents 1 (receiver, index 0) and 2 (its in-neighbour, index 1) after step 0.
struct Pair {
  AgentNode receiver{scenario(), 0, Pacing::kVirtual};
  AgentNode sender{scenario(), 1, Pacing::kVirtual};
  OutputSample receiver_out, sender_out;
  Pair() {
    receiver.begin_step(0, receiver_out);
    sender.begin_step(0, sender_out);
  }
};

void BM_EncodeOutput(benchmark::State& bench) {
  Pair pair;
  wire::Codec codec;
  std::size_t bytes = 0;
  for (auto _ : bench) {
    ++pair.receiver_out.step;
    bytes = wire::encode_output(pair.receiver_out, kWallNs, codec).size();
    benchmark::DoNotOptimize(codec.buffer.data());
  }
  bench.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodeOutput);

/// OutputValidator::admit: parse, validation and filing on the receiver's link, on samples of
/// increasing steps (a link takes each step once) within the reach of the receiver at step 0,
/// encoded beforehand. Receiver and validator are rebuilt, untimed, when the samples run out.
void BM_ValidateOutput(benchmark::State& bench) {
  auto pair = std::make_unique<Pair>();
  const long samples = pair->receiver.bounds().lead(1);
  wire::Codec codec;
  std::vector<std::vector<std::uint8_t>> encoded;
  for (long k = 1; k <= samples; ++k) {
    pair->sender_out.step = k;
    pair->sender_out.send_time = k * scenario().dt;
    const auto bytes = wire::encode_output(pair->sender_out, kWallNs, codec);
    encoded.emplace_back(bytes.begin(), bytes.end());
  }
  const auto key = static_cast<std::uint32_t>(pair->sender_out.sender);
  auto validator = std::make_unique<wire::OutputValidator>(scenario(), pair->receiver, nullptr);
  long k = 0, rejected = 0;
  for (auto _ : bench) {
    if (k == samples) {
      bench.PauseTiming();
      validator.reset();
      pair = std::make_unique<Pair>();
      validator = std::make_unique<wire::OutputValidator>(scenario(), pair->receiver, nullptr);
      k = 0;
      bench.ResumeTiming();
    }
    if (!validator->admit(key, encoded[k], kWallNs).accepted()) ++rejected;
    benchmark::DoNotOptimize(validator->accepted().front().sample.r.data());
    ++k;
  }
  if (rejected > 0) bench.SkipWithError("the validator rejected a sample");
}
BENCHMARK(BM_ValidateOutput);

/// One telemetry batch: kStepsPerTelemetryBatch appended steps and the batch's encoding, i.e.
/// what 20 periods add up to.
void BM_TelemetryBatch(benchmark::State& bench) {
  Pair pair;
  pair.receiver.receive(pair.receiver.slot_of(pair.sender.id()), pair.sender_out);
  StepTelemetry telemetry;
  pair.receiver.finish_step(0, false, telemetry);
  wire::Codec codec;
  std::size_t bytes = 0;
  for (auto _ : bench) {
    for (int i = 0; i < wire::kStepsPerTelemetryBatch; ++i) wire::append_step(telemetry, codec);
    bytes = wire::encode_batch(codec).size();
    benchmark::DoNotOptimize(codec.buffer.data());
  }
  bench.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_TelemetryBatch);

// ---- DDS on loopback, real-time QoS (best-effort keep-last), peer in another process ----------

transport::DdsOptions endpoint(const std::string& run_id, bool write) {
  transport::DdsOptions o;
  o.run_id = run_id;
  o.realtime_outputs = true;
  o.output_sender = 2;
  o.output_subscriptions = {2};
  o.write[static_cast<int>(transport::Channel::kOutput)] = write;
  o.read[static_cast<int>(transport::Channel::kOutput)] = !write;
  return o;
}

/// A forked process that reads (or writes one sample every `period`) on the output topic until
/// it is killed; it dies with the benchmark.
class Peer {
 public:
  Peer(const std::string& run_id, bool write, std::chrono::microseconds period) {
    pid_ = fork();
    if (pid_ != 0) return;
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    transport::DdsTransport net(endpoint(run_id, write));
    struct Discard final : transport::Sink {
      void on_message(std::uint32_t, std::span<const std::uint8_t>, std::int64_t) override {}
    } discard;
    const std::vector<std::uint8_t> payload(56, 0x2a);
    for (;;) {
      if (write) {
        net.publish(transport::Channel::kOutput, 2, payload);
        std::this_thread::sleep_for(period);
      } else {
        net.wait(std::chrono::milliseconds(100));
        net.take(transport::Channel::kOutput, discard);
      }
    }
  }
  ~Peer() {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;

 private:
  pid_t pid_;
};

std::string run_id(const char* what) { return std::string("bench_") + what + "_" + std::to_string(getpid()); }

/// Waits for discovery; false after 10 s.
bool matched(const transport::DdsTransport& net, bool as_writer) {
  for (int tries = 0; tries < 1000; ++tries) {
    const auto c = transport::Channel::kOutput;
    if ((as_writer ? net.matched_readers(c) : net.matched_writers(c)) > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

/// One publish of an encoded r_i (the size the agent sends) to a reader in another process.
void BM_DdsPublish(benchmark::State& bench) {
  const std::string run = run_id("publish");
  const Peer reader(run, false, {});
  transport::DdsTransport net(endpoint(run, true));
  if (!matched(net, true)) return bench.SkipWithError("no reader matched");
  Pair pair;
  wire::Codec codec;
  const auto bytes = wire::encode_output(pair.sender_out, kWallNs, codec);
  for (auto _ : bench) benchmark::DoNotOptimize(net.publish(transport::Channel::kOutput, 2, bytes));
}
BENCHMARK(BM_DdsPublish)->UseRealTime();

/// One take with one sample waiting, as at 1 kHz: a writer in another process publishes every
/// 1 ms, and the loop waits (untimed) until a sample has arrived.
void BM_DdsTakeOne(benchmark::State& bench) {
  const std::string run = run_id("take");
  const Peer writer(run, true, std::chrono::microseconds(1000));
  transport::DdsTransport net(endpoint(run, false));
  if (!matched(net, false)) return bench.SkipWithError("no writer matched");
  struct Count final : transport::Sink {
    long n = 0;
    void on_message(std::uint32_t, std::span<const std::uint8_t> bytes, std::int64_t) override {
      n += !bytes.empty();
    }
  } sink;
  long takes = 0;
  for (auto _ : bench) {
    bench.PauseTiming();
    net.wait(std::chrono::milliseconds(100));
    bench.ResumeTiming();
    net.take(transport::Channel::kOutput, sink);
    ++takes;
  }
  bench.counters["samples_per_take"] = static_cast<double>(sink.n) / static_cast<double>(takes);
}
BENCHMARK(BM_DdsTakeOne)->UseRealTime()->Iterations(2000);

}  // namespace
}  // namespace tasksync

BENCHMARK_MAIN();
