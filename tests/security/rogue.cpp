// A rogue participant for the security and fault tests: joins a run's DDS domain and topics,
// poses as agent --impersonate on its output topic and attacks (--attacks): `forge` valid-looking
// r_i samples, `garbage` random bytes on the output and telemetry topics, `stop` fake STOPs on the
// coordinator's run-control topic,
// `oversized` outputs past the receivers' size cap, `replay` real outputs of the impersonated agent
// sent again 50 samples later. It reads every channel. On SIGTERM, after --seconds or after
// --rounds, it prints what it managed as JSON on stdout: what it published per attack, `taken`
// counts what it read from others and `matched_*_max` the most other participants' endpoints it
// matched on a channel (DDS hands a participant its own samples and matches its own endpoints
// too; those are not counted). Exit status 3 when DDS refuses to create its participant or
// endpoints.

#include <signal.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "tasksync/distributed/process_options.hpp"
#include "tasksync/distributed/security.hpp"
#include "tasksync/distributed/wire.hpp"
#include "tasksync/transport/dds_transport.hpp"

namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

/// The marks of the rogue's own samples: X exactly at this point [m] on every axis (no simulated
/// arm lands on it, yet it is in range), garbage that starts with these bytes, its STOP's reason.
constexpr double kOwnPosition = 1.0;
constexpr std::uint8_t kGarbageMark[] = {0xde, 0xad, 0xbe, 0xef};
constexpr const char* kOwnReason = "rogue";

bool own_sample(std::span<const std::uint8_t> bytes) {
  if (bytes.size() >= sizeof kGarbageMark &&
      std::equal(std::begin(kGarbageMark), std::end(kGarbageMark), bytes.begin())) {
    return true;
  }
  tasksync::wire::OutputBatchMsg outputs;
  if (outputs.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) && outputs.samples_size() > 0 &&
      outputs.samples(0).x_size() > 0 &&
      std::all_of(outputs.samples(0).x().begin(), outputs.samples(0).x().end(),
                  [](double x) { return x == kOwnPosition; })) {
    return true;
  }
  tasksync::wire::RunControlMsg control;
  return tasksync::wire::decode_control(bytes, control) && control.reason() == kOwnReason;
}

/// Counts the samples of others; keeps the impersonated agent's outputs for replay.
struct Counter final : tasksync::transport::Sink {
  long count = 0;
  std::uint32_t replay_key = 0;
  std::vector<std::vector<std::uint8_t>>* captured = nullptr;
  void on_message(std::uint32_t key, std::span<const std::uint8_t> bytes, std::int64_t) override {
    if (own_sample(bytes)) return;
    ++count;
    if (captured && key == replay_key) captured->emplace_back(bytes.begin(), bytes.end());
  }
};

/// Outputs received this many samples ago are replayed.
constexpr std::size_t kReplayAge = 50;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tasksync_rogue: an outsider on a run's DDS topics (tests/security)"};
  std::string run_id, security_dir, identity, ready_file;
  std::vector<std::uint32_t> agents;
  std::uint32_t impersonate = 1;
  double seconds = 60;
  std::uint32_t domain = 0;
  app.add_option("--run-id", run_id, "the run's topic prefix")->required();
  app.add_option("--domain", domain, "DDS domain id");
  app.add_option("--agents", agents, "agent ids whose outputs to read")->required()->delimiter(',');
  app.add_option("--impersonate", impersonate, "agent id to publish outputs as");
  app.add_option("--security", security_dir, "DDS Security material (none: plain DDS)");
  app.add_option("--identity", identity, "identity in the material, e.g. agent-1");
  app.add_option("--ready", ready_file, "file written once it publishes (with --wait-control: once it listens)");
  std::vector<std::string> reads{"output", "telemetry", "control"};
  app.add_option("--read", reads, "channels to subscribe to (default all)")
      ->delimiter(',')
      ->check(CLI::IsMember({"output", "telemetry", "control"}));
  app.add_option("--seconds", seconds, "stop after this long at the latest");
  std::vector<std::string> attacks{"forge", "garbage", "stop"};
  app.add_option("--attacks", attacks, "what to send (default forge,garbage,stop)")
      ->delimiter(',')
      ->check(CLI::IsMember({"forge", "garbage", "stop", "oversized", "replay"}));
  long rounds = -1;
  app.add_option("--rounds", rounds, "stop after this many rounds of attacks (default: no limit)");
  int wait_readers = 0;
  app.add_option("--wait-readers", wait_readers, "attack once this many readers of the output topic are matched");
  bool wait_control = false;
  app.add_flag("--wait-control", wait_control, "attack once a run-control sample of the group's has been taken");
  CLI11_PARSE(app, argc, argv);
  const auto attacking = [&](const char* what) { return std::count(attacks.begin(), attacks.end(), what) > 0; };

  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);
  using tasksync::transport::Channel;
  tasksync::transport::DdsOptions options;
  options.run_id = run_id;
  options.domain = domain;
  // Outputs and telemetry; run control (as the coordinator) only to send fake STOPs.
  options.write = {true, true, attacking("stop"), false};
  for (const std::string& r : reads) {
    const Channel c = r == "output" ? Channel::kOutput : r == "telemetry" ? Channel::kTelemetry : Channel::kControl;
    options.read[static_cast<int>(c)] = true;
  }
  options.output_sender = impersonate;
  // Like the virtual-clock agents it attacks, no liveliness lease on outputs (docs/transport.md,
  // Many processes on one host): a reader requesting one would not match their writers.
  options.output_liveliness_lease = 0.0;
  options.output_subscriptions = agents;
  std::unique_ptr<tasksync::transport::DdsTransport> net;
  try {
    if (!security_dir.empty()) options.security = tasksync::security_files(security_dir, identity);
    net = std::make_unique<tasksync::transport::DdsTransport>(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rogue: %s\n", e.what());
    return 3;
  }

  // Samples an agent would accept: the right sender, size and range, fresh steps, a real wall stamp.
  tasksync::OutputSample sample;
  sample.sender = static_cast<int>(impersonate);
  sample.r = tasksync::VecX::Constant(2, 0.5);
  sample.x = tasksync::VecX::Constant(2, kOwnPosition);
  tasksync::wire::Codec codec;
  tasksync::wire::RunControlMsg stop;
  stop.set_kind(tasksync::wire::RunControlMsg::STOP);
  stop.set_run_id(run_id);
  stop.set_reason(kOwnReason);
  const std::vector<std::uint8_t> stop_bytes = tasksync::wire::encode_control(stop);
  std::mt19937 random(7);
  std::vector<std::uint8_t> garbage(48);

  Counter taken[tasksync::transport::kChannelCount];
  std::vector<std::vector<std::uint8_t>> captured;
  if (attacking("replay")) {
    taken[0].replay_key = impersonate;
    taken[0].captured = &captured;
  }
  // Past the receivers' cap (tests/distributed/input_validator_test.cpp pins it), marked as ours.
  std::vector<std::uint8_t> oversized(4096, 0);
  std::copy(std::begin(kGarbageMark), std::end(kGarbageMark), oversized.begin());
  long published = 0;
  std::map<std::string, long> sent;
  // DDS matches a participant's writer with its own reader on the same topic: not counted.
  int own_matches[tasksync::transport::kChannelCount];
  for (int c = 0; c < tasksync::transport::kChannelCount; ++c) own_matches[c] = options.write[c] && options.read[c];
  constexpr int kOutput = static_cast<int>(Channel::kOutput);
  own_matches[kOutput] = options.read[kOutput] && std::count(agents.begin(), agents.end(), impersonate) > 0;
  int matched_readers = 0, matched_writers = 0;  ///< the most remote endpoints matched on a channel
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  // `count`: what the receivers count it as (a replayed batch: each of its samples is stale).
  const auto publish = [&](Channel channel, std::uint32_t key, std::span<const std::uint8_t> bytes, const char* what,
                           long count = 1) {
    net->publish(channel, key, bytes);
    ++published;
    sent[what] += count;
  };
  // Attacks begin once the receivers are matched, once the group's run control is heard (a STOP
  // sent earlier may end the run before anything of the coordinator's went out) and, to replay,
  // once there is something to replay: the run may START well after discovery.
  constexpr int kControl = static_cast<int>(Channel::kControl);
  const auto announce_ready = [&] {
    if (!ready_file.empty()) std::ofstream(ready_file) << "ready\n";
  };
  if (wait_control) announce_ready();  // the run it waits to hear starts after this
  while (!g_stop && std::chrono::steady_clock::now() < until &&
         (net->matched_readers(Channel::kOutput) - own_matches[kOutput] < wait_readers ||
          (wait_control && taken[kControl].count == 0) || (attacking("replay") && captured.size() <= kReplayAge))) {
    net->wait(std::chrono::milliseconds(10));
    if (attacking("replay")) net->take(Channel::kOutput, taken[kOutput]);
    if (wait_control) net->take(Channel::kControl, taken[kControl]);
  }
  for (long k = 0; !g_stop && std::chrono::steady_clock::now() < until && k != rounds; ++k) {
    if (attacking("forge")) {
      sample.step = k;
      sample.send_time = static_cast<double>(k) * 1e-3;
      publish(Channel::kOutput, impersonate, tasksync::wire::encode_output(sample, tasksync::realtime_ns(), codec),
              "forge");
    }
    if (attacking("garbage")) {
      for (std::uint8_t& b : garbage) b = static_cast<std::uint8_t>(random());
      std::copy(std::begin(kGarbageMark), std::end(kGarbageMark), garbage.begin());
      publish(Channel::kOutput, impersonate, garbage, "garbage");
      publish(Channel::kTelemetry, impersonate, garbage, "garbage_telemetry");
    }
    if (attacking("stop") && k % 50 == 0) publish(Channel::kControl, 0, stop_bytes, "stop");  // key 0: as the coordinator
    if (attacking("oversized")) publish(Channel::kOutput, impersonate, oversized, "oversized");
    if (attacking("replay") && captured.size() > kReplayAge) {
      const std::vector<std::uint8_t>& old = captured[captured.size() - 1 - kReplayAge];
      tasksync::wire::OutputBatchMsg batch;
      batch.ParseFromArray(old.data(), static_cast<int>(old.size()));
      publish(Channel::kOutput, impersonate, old, "replay", batch.samples_size());
    }
    if (k == 0 && !wait_control) announce_ready();
    for (int c = 0; c < tasksync::transport::kChannelCount; ++c) {
      net->take(static_cast<Channel>(c), taken[c]);
      matched_readers = std::max(matched_readers, net->matched_readers(static_cast<Channel>(c)) - own_matches[c]);
      matched_writers = std::max(matched_writers, net->matched_writers(static_cast<Channel>(c)) - own_matches[c]);
    }
    net->flush();
    net->wait(std::chrono::milliseconds(1));
  }
  const nlohmann::json report = {
      {"published", published},
      {"sent", sent},
      {"taken", {{"output", taken[0].count}, {"telemetry", taken[1].count}, {"control", taken[2].count}}},
      {"matched_readers_max", matched_readers},
      {"matched_writers_max", matched_writers}};
  std::printf("%s\n", report.dump().c_str());
  return 0;
}
