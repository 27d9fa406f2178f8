// libFuzzer target over an agent's receive path (docs/reliability.md, "Fuzzing"): bytes as DDS
// hands them over -> OutputValidator / ControlValidator -> IncomingLink::receive -> link model, shim
// and jitter buffer -> the sync law, stepped as the real-time clock steps it (whatever arrived).
// Input format: fuzz_input.hpp. Each input gets a fresh receiver, so a crash replays from its
// input alone. Besides what ASan and UBSan catch, it checks what validation promises the
// controller: an accepted sample comes from a neighbour on its link, is of the task dimension,
// finite, within wire.max_abs_value and fresher than the link's last; every message is either
// accepted or counted; no effective delay is negative and the sync torque stays finite.

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz_input.hpp"
#include "tasksync/distributed/input_validator.hpp"

namespace {

using namespace tasksync;

/// When every message is taken (CLOCK_REALTIME) [ns]: only the latency statistics read it.
constexpr std::int64_t kTakenNs = 1'700'000'000'000'000'000;

const Scenario& fuzz_scenario() {
  static const Scenario scenario = load_scenario(TASKSYNC_FUZZ_SCENARIO);
  return scenario;
}

void require(bool holds, const char* what) {
  if (holds) return;
  std::fprintf(stderr, "receive_fuzzer: violated: %s\n", what);
  std::abort();
}

/// One agent receiving the input's messages.
class Receiver {
 public:
  Receiver(const Scenario& s, int index)
      : s_(s),
        node_(s, index, Pacing::kRealtime),
        outputs_(s, node_, nullptr),
        control_(s, fuzz::kRunId, true, nullptr) {
    running_ = node_.begin_step(0, own_) == StepStatus::kOk;
  }

  void output(std::uint32_t key, std::span<const std::uint8_t> bytes) {
    // What the validator must account for, worked out apart from it: one count for a message
    // dropped whole, else one per sample.
    wire::OutputBatchMsg parsed;
    const int samples = bytes.size() <= outputs_.size_cap() &&
                                parsed.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))
                            ? parsed.samples_size()
                            : 0;
    const int slot = node_.slot_of(static_cast<int>(key));
    const bool per_sample = slot >= 0 && samples >= 1 && samples <= kMaxOutputBatch;
    messages_ += per_sample ? samples : 1;
    long newest = slot < 0 ? -1L : node_.links()[slot].newest_step();  // each accepted step is after it
    const wire::OutputVerdict verdict = outputs_.admit(key, bytes, kTakenNs);
    require(verdict.filed + verdict.dropped == (per_sample ? samples : 1), "a sample neither filed nor counted");
    require(verdict.filed == static_cast<int>(outputs_.accepted().size()), "filed samples not listed as accepted");
    accepted_ += verdict.filed;
    for (const wire::AcceptedOutput& accepted : outputs_.accepted()) {
      const OutputSample& sample = accepted.sample;
      require(verdict.slot >= 0 && verdict.slot < static_cast<int>(node_.links().size()), "accepted on no link");
      require(node_.links()[verdict.slot].sender() == sample.sender && sample.sender == static_cast<int>(key),
              "accepted from another sender than the link's");
      const int m = s_.trajectory.dim();
      require(sample.r.size() == m && sample.x.size() == m, "accepted the wrong dimension");
      require(sample.r.allFinite() && sample.x.allFinite() && std::isfinite(sample.send_time), "accepted non-finite");
      require(sample.r.cwiseAbs().maxCoeff() <= s_.wire_max_abs_value &&
                  sample.x.cwiseAbs().maxCoeff() <= s_.wire_max_abs_value,
              "accepted beyond the bound");
      require(sample.step > newest && sample.step <= s_.steps(), "accepted a stale or late step");
      require(accepted.wall_send_ns > 0, "accepted a wall stamp that is no CLOCK_REALTIME time");
      newest = sample.step;
    }
    if (verdict.filed > 0) {
      require(node_.links()[verdict.slot].newest_step() == newest, "the node did not file an accepted sample");
    }
  }

  void control(std::uint32_t key, std::span<const std::uint8_t> bytes) {
    ++messages_;
    if (!control_.check(key, bytes, message_)) return;
    ++accepted_;
    require(message_.run_id() == fuzz::kRunId, "accepted another run's control message");
  }

  /// Ends the current step and begins the next, as the real-time clock does: with what arrived.
  /// The arm is held where it is (finish_step's `last`): the receive path and the sync law are
  /// under test, and integrating the arm took a third of the time.
  void step() {
    if (!running_) return;
    const long k = node_.step();
    node_.finish_step(k, true, telemetry_);
    for (int slot = 0; slot < telemetry_.effective_delay.size(); ++slot) {
      const double d = telemetry_.effective_delay[slot];
      require(std::isnan(d) || (std::isfinite(d) && d >= 0.0), "a negative or infinite effective delay");
    }
    require(telemetry_.tau.allFinite(), "a non-finite sync torque");
    running_ = k < s_.steps() && node_.begin_step(k + 1, own_) == StepStatus::kOk;
  }

  void check_counts() const {
    long rejected = outputs_.rejected_unattributed().total() + control_.rejected().total();
    for (const IncomingLink& link : node_.links()) rejected += link.rejected().total();
    require(accepted_ + rejected == messages_, "a message or sample neither accepted nor counted");
  }

 private:
  const Scenario& s_;
  AgentNode node_;
  wire::OutputValidator outputs_;
  wire::ControlValidator control_;
  OutputSample own_;
  StepTelemetry telemetry_;
  wire::RunControlMsg message_;
  long messages_ = 0, accepted_ = 0;
  bool running_ = false;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Scenario& s = fuzz_scenario();
  fuzz::Reader input({data, size});
  Receiver receiver(s, input.receiver_byte() % static_cast<int>(s.agents.size()));
  while (const auto record = input.next()) {
    switch (record->op) {
      case fuzz::Op::kOutput: receiver.output(record->key, record->payload); break;
      case fuzz::Op::kOutputThenStep:
        receiver.output(record->key, record->payload);
        receiver.step();
        break;
      case fuzz::Op::kSteps:
        for (int n = 0; n < record->steps; ++n) receiver.step();
        break;
      case fuzz::Op::kControl: receiver.control(record->key, record->payload); break;
    }
  }
  receiver.check_counts();
  return 0;
}
