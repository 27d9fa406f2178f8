// Writes the seed corpus of the receive-path fuzz target (tests/fuzz/corpus, committed):
//
//   tasksync_fuzz_seeds DIR
//
// A few inputs in the format of fuzz_input.hpp: valid streams of outputs for each receiver, one
// sample per message and in batches (the virtual clock's), and streams mixed with what
// validation must drop (replays, old send times, garbage, truncations, oversized messages, wrong
// senders and dimensions, NaN, Inf, values beyond the bound, bad samples inside a batch, batches
// empty or too long) and with valid and invalid run-control messages.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "fuzz_input.hpp"
#include "tasksync/distributed/input_validator.hpp"

namespace {

using namespace tasksync;
using fuzz::Op;

constexpr std::int64_t kWall = 1'700'000'000'000'000'000;

std::vector<std::uint8_t> bytes_of(const google::protobuf::MessageLite& message) {
  const std::string s = message.SerializeAsString();
  return {s.begin(), s.end()};
}

/// Outputs as the wire carries them: one OutputBatchMsg (a lone sample is a batch of one).
std::vector<std::uint8_t> batch_of(const std::vector<wire::AgentOutputMsg>& samples) {
  wire::OutputBatchMsg batch;
  for (const wire::AgentOutputMsg& m : samples) *batch.add_samples() = m;
  return bytes_of(batch);
}
std::vector<std::uint8_t> bytes_of(const wire::AgentOutputMsg& sample) { return batch_of({sample}); }

wire::AgentOutputMsg output(const Scenario& s, std::uint32_t sender, long step) {
  wire::AgentOutputMsg m;
  m.set_sender(sender);
  m.set_step(static_cast<std::uint64_t>(step));
  m.set_send_time(step * s.dt);
  m.set_wall_send_ns(kWall + step * 1'000'000);
  for (int i = 0; i < s.trajectory.dim(); ++i) {
    m.add_r(0.1 * (i + 1) * std::sin(0.01 * step + sender));
    m.add_x(1.0 + 0.2 * i + 0.01 * sender);
  }
  return m;
}

wire::RunControlMsg control(wire::RunControlMsg::Kind kind, std::uint32_t agent) {
  wire::RunControlMsg m;
  m.set_kind(kind);
  m.set_agent(agent);
  m.set_run_id(fuzz::kRunId);
  return m;
}

/// The ids agent `index` receives from, in slot order.
std::vector<std::uint32_t> senders_of(const Scenario& s, int index) {
  std::vector<std::uint32_t> ids;
  for (const LinkSpec& l : s.links) {
    if (l.to == index) ids.push_back(static_cast<std::uint32_t>(s.agents[l.from].id));
  }
  return ids;
}

/// Every in-neighbour's outputs of steps [from, to), one control step after each round.
void valid_steps(std::vector<std::uint8_t>& in, const Scenario& s, int index, long from, long to) {
  for (long k = from; k < to; ++k) {
    const std::vector<std::uint32_t> senders = senders_of(s, index);
    for (std::size_t j = 0; j < senders.size(); ++j) {
      fuzz::append(in, j + 1 == senders.size() ? Op::kOutputThenStep : Op::kOutput, senders[j],
                   bytes_of(output(s, senders[j], k)));
    }
  }
}

void write(const std::filesystem::path& dir, const std::string& name, const std::vector<std::uint8_t>& input) {
  std::ofstream(dir / name, std::ios::binary).write(reinterpret_cast<const char*>(input.data()),
                                                   static_cast<std::streamsize>(input.size()));
  std::printf("%s: %zu bytes\n", (dir / name).c_str(), input.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: tasksync_fuzz_seeds DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  const Scenario s = load_scenario(TASKSYNC_FUZZ_SCENARIO);

  // Valid streams, one per receiver: 30 steps, then enough steps for the buffers to play them.
  for (int index = 0; index < static_cast<int>(s.agents.size()); ++index) {
    std::vector<std::uint8_t> in{static_cast<std::uint8_t>(index)};
    valid_steps(in, s, index, 0, 30);
    fuzz::append_steps(in, 15);
    write(dir, "valid-agent" + std::to_string(s.agents[index].id), in);
  }

  // Agent 1 (receives from 2 and 4): valid samples mixed with each kind of bad one.
  std::vector<std::uint8_t> bad{0};
  valid_steps(bad, s, 0, 0, 5);
  fuzz::append(bad, Op::kOutput, 2, bytes_of(output(s, 2, 4)));  // replay
  fuzz::append(bad, Op::kOutput, 2, bytes_of(output(s, 2, 2)));  // older step
  wire::AgentOutputMsg m = output(s, 2, 6);
  m.set_send_time(3 * s.dt);  // newer step, older send time
  fuzz::append(bad, Op::kOutput, 2, bytes_of(m));
  m = output(s, 4, 5);
  m.set_send_time(5.5 * s.dt);  // not step * dt
  fuzz::append(bad, Op::kOutput, 4, bytes_of(m));
  fuzz::append(bad, Op::kOutput, 3, bytes_of(output(s, 3, 5)));   // not a neighbour of 1
  fuzz::append(bad, Op::kOutput, 9, bytes_of(output(s, 9, 5)));   // no such agent
  fuzz::append(bad, Op::kOutput, 2, bytes_of(output(s, 4, 5)));   // payload names another sender
  m = output(s, 2, 5);
  m.add_r(0.0);  // wrong dimension
  fuzz::append(bad, Op::kOutput, 2, bytes_of(m));
  m = output(s, 2, 5);
  m.set_r(0, std::numeric_limits<double>::quiet_NaN());
  fuzz::append(bad, Op::kOutput, 2, bytes_of(m));
  m = output(s, 4, 5);
  m.set_x(1, -std::numeric_limits<double>::infinity());
  fuzz::append(bad, Op::kOutput, 4, bytes_of(m));
  m = output(s, 2, 5);
  m.set_r(1, 2 * s.wire_max_abs_value);
  fuzz::append(bad, Op::kOutput, 2, bytes_of(m));
  m = output(s, 4, 5);
  m.set_wall_send_ns(-1);
  fuzz::append(bad, Op::kOutput, 4, bytes_of(m));
  m = output(s, 2, 5);
  m.set_step(std::numeric_limits<std::uint64_t>::max());
  fuzz::append(bad, Op::kOutput, 2, bytes_of(m));
  m = output(s, 2, 5);
  for (int i = 0; i < 20; ++i) m.add_x(0.0);  // over the size cap
  fuzz::append(bad, Op::kOutput, 2, bytes_of(m));
  std::vector<std::uint8_t> truncated = bytes_of(output(s, 4, 5));
  truncated.resize(truncated.size() / 2);
  fuzz::append(bad, Op::kOutput, 4, truncated);
  fuzz::append(bad, Op::kOutput, 2, std::vector<std::uint8_t>{0xff, 0xff, 0xff, 0xff, 0x0f});
  valid_steps(bad, s, 0, 5, 10);
  fuzz::append_steps(bad, 15);
  write(dir, "invalid-outputs", bad);

  // Agent 1's neighbours in batches of 3 (as many as fit a record), then batches that carry bad
  // samples among good ones, an empty batch and one longer than any sender sends.
  std::vector<std::uint8_t> batches{0};
  for (long k = 0; k < 12; k += 3) {
    for (const std::uint32_t sender : senders_of(s, 0)) {
      fuzz::append(batches, sender == 4 ? Op::kOutputThenStep : Op::kOutput, sender,
                   batch_of({output(s, sender, k), output(s, sender, k + 1), output(s, sender, k + 2)}));
    }
  }
  wire::AgentOutputMsg nan = output(s, 2, 13);
  nan.set_r(0, std::numeric_limits<double>::quiet_NaN());
  fuzz::append(batches, Op::kOutput, 2, batch_of({output(s, 2, 12), nan, output(s, 2, 14)}));
  fuzz::append(batches, Op::kOutput, 4, batch_of({output(s, 4, 12), output(s, 4, 11), output(s, 2, 13)}));
  fuzz::append(batches, Op::kOutput, 2, batch_of({}));
  fuzz::append(batches, Op::kOutput, 4, batch_of(std::vector<wire::AgentOutputMsg>(kMaxOutputBatch + 1)));
  fuzz::append_steps(batches, 15);
  write(dir, "batches", batches);

  // Run control: the protocol's messages, then bad ones.
  std::vector<std::uint8_t> ctl{1};
  fuzz::append(ctl, Op::kControl, 2, bytes_of(control(wire::RunControlMsg::READY, 2)));
  wire::RunControlMsg probe = control(wire::RunControlMsg::CLOCK_PROBE, 2);
  probe.set_probe_seq(1);
  probe.set_probe_t1_ns(kWall);
  fuzz::append(ctl, Op::kControl, 0, bytes_of(probe));
  wire::RunControlMsg reply = control(wire::RunControlMsg::CLOCK_REPLY, 2);
  reply.set_probe_seq(1);
  reply.set_probe_t1_ns(kWall);
  reply.set_probe_t2_ns(kWall + 1000);
  reply.set_probe_t3_ns(kWall + 2000);
  fuzz::append(ctl, Op::kControl, 2, bytes_of(reply));
  wire::RunControlMsg start = control(wire::RunControlMsg::START, 0);
  start.set_start_wall_ns(kWall);
  fuzz::append(ctl, Op::kControl, 0, bytes_of(start));
  wire::RunControlMsg stop = control(wire::RunControlMsg::STOP, 0);
  stop.set_reason("ok");
  fuzz::append(ctl, Op::kControl, 0, bytes_of(stop));
  fuzz::append(ctl, Op::kControl, 3, bytes_of(control(wire::RunControlMsg::START, 0)));  // not the coordinator
  fuzz::append(ctl, Op::kControl, 2, bytes_of(control(wire::RunControlMsg::READY, 3)));  // names another agent
  wire::RunControlMsg other = control(wire::RunControlMsg::READY, 4);
  other.set_run_id("another-run");
  fuzz::append(ctl, Op::kControl, 4, bytes_of(other));
  fuzz::append(ctl, Op::kControl, 0, std::vector<std::uint8_t>{0x08, 42, 0x1a, 4, 'f', 'u', 'z', 'z'});  // kind 42
  fuzz::append(ctl, Op::kControl, 0, std::vector<std::uint8_t>{0x08});  // cut short
  valid_steps(ctl, s, 1, 0, 3);
  write(dir, "control", ctl);
  return 0;
}
