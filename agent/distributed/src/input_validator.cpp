#include "tasksync/distributed/input_validator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "tasksync/log/log.hpp"

namespace tasksync::wire {
namespace {

double monotonic_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// " (and N more since the last such message)", or "" when none went unlogged.
std::string unlogged_note(long unlogged) {
  return unlogged > 0 ? " (and " + std::to_string(unlogged) + " more since the last such message)" : "";
}

bool printable(const std::string& text) {
  return std::all_of(text.begin(), text.end(), [](char c) { return c >= 0x20 && c <= 0x7e; });
}

/// Slack on send time = step * dt: both sides compute k * dt alike, this only absorbs a sender
/// that rounds differently [s].
double time_tolerance(double dt) { return 1e-6 * dt; }

}  // namespace

std::size_t output_size_cap(int task_dim, bool shares_reference) {
  return max_batch_bytes(task_dim, shares_reference, static_cast<int>(kMaxOutputBatch)) + 64;
}

OutputValidator::OutputValidator(const Scenario& scenario, AgentNode& node, std::FILE* log)
    : scenario_(scenario),
      node_(node),
      log_file_(log),
      size_cap_(output_size_cap(scenario.trajectory.dim(), scenario.operator_spec.shares_reference())),
      task_dim_(scenario.trajectory.dim()),
      reference_size_(scenario.operator_spec.shares_reference() ? task_dim_ + 2 : 0) {}

OutputVerdict OutputValidator::admit(std::uint32_t key, std::span<const std::uint8_t> bytes, std::int64_t arrival_ns) {
  accepted_count_ = 0;
  // The envelope key names the link, so even a message that does not parse is counted on it.
  OutputVerdict verdict;
  verdict.slot = node_.slot_of(static_cast<int>(key));
  if (verdict.slot < 0) {
    drop(verdict, agent_index(scenario_, key) < 0 ? SampleReject::kUnknownSender : SampleReject::kNotNeighbour, key,
         bytes.size());
    return verdict;
  }
  if (bytes.size() > size_cap_) {
    drop(verdict, SampleReject::kOversized, key, bytes.size());
    return verdict;
  }
  if (!message_.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) || message_.samples_size() == 0 ||
      message_.samples_size() > kMaxOutputBatch) {
    drop(verdict, SampleReject::kMalformed, key, bytes.size());
    return verdict;
  }
  // Sample by sample, in order: each is checked against the link as the ones before it left it.
  IncomingLink& link = node_.link(verdict.slot);
  for (const AgentOutputMsg& m : message_.samples()) {
    if (const auto reason = check_fields(m, link, key)) {
      drop(verdict, *reason, key, bytes.size());
      continue;
    }
    AcceptedOutput& out = accepted_[accepted_count_++];
    OutputSample& sample = out.sample;
    sample.sender = static_cast<int>(key);
    sample.step = static_cast<long>(m.step());
    sample.send_time = m.send_time();
    sample.r.resize(task_dim_);
    sample.x.resize(task_dim_);
    for (int i = 0; i < task_dim_; ++i) {
      sample.r[i] = m.r(i);
      sample.x[i] = m.x(i);
    }
    sample.reference.resize(reference_size_);
    for (int i = 0; i < reference_size_; ++i) sample.reference[i] = m.reference(i);
    sample.hears_count = m.hears_size();
    for (int i = 0; i < sample.hears_count; ++i) sample.hears[i] = static_cast<int>(m.hears(i));
    out.wall_send_ns = m.wall_send_ns();
    link.add_latency(static_cast<double>(arrival_ns - m.wall_send_ns()) * 1e-9);
    node_.receive(verdict.slot, sample);
    ++verdict.filed;
  }
  return verdict;
}

std::optional<SampleReject> OutputValidator::check_fields(const AgentOutputMsg& m, const IncomingLink& link,
                                                          std::uint32_t key) const {
  if (m.sender() != key) return SampleReject::kSenderMismatch;
  if (m.r_size() != task_dim_ || m.x_size() != task_dim_ || m.reference_size() != reference_size_ ||
      m.hears_size() > kMaxIncomingLinks) {
    return SampleReject::kWrongDimension;
  }
  if (!std::isfinite(m.send_time())) return SampleReject::kNonFinite;
  const double bound = scenario_.wire_max_abs_value;
  for (const auto* field : {&m.r(), &m.x()}) {
    for (const double v : *field) {
      if (!std::isfinite(v)) return SampleReject::kNonFinite;
      if (std::abs(v) > bound) return SampleReject::kOutOfBound;
    }
  }
  if (reference_size_ > 0) {
    // [o; h; tau]: o within the bound, h weighs its anchored part in [0, 1], and nobody relays
    // a leader's reference from after the sample was sent.
    for (const double v : m.reference()) {
      if (!std::isfinite(v)) return SampleReject::kNonFinite;
    }
    for (int i = 0; i < task_dim_; ++i) {
      if (std::abs(m.reference(i)) > bound) return SampleReject::kOutOfBound;
    }
    const double h = m.reference(task_dim_), tau = m.reference(task_dim_ + 1);
    if (h < 0.0 || h > 1.0 || tau > m.send_time() + time_tolerance(scenario_.dt)) return SampleReject::kOutOfBound;
  }
  // Latencies are measured as now - wall_send_ns: a positive stamp keeps that from overflowing.
  if (m.wall_send_ns() <= 0) return SampleReject::kBadWallStamp;
  // A neighbour is never further ahead than its lead over this agent (StepBounds::lead, what the
  // link's history is sized for); a step beyond that would otherwise make every later, genuine
  // sample of the link look stale.
  const long reach = std::min(scenario_.steps(), std::max(node_.step(), 0L) + node_.bounds().lead(link.sender_index()));
  if (m.step() > static_cast<std::uint64_t>(reach)) return SampleReject::kStepOutOfRange;
  const long step = static_cast<long>(m.step());
  if (step <= link.newest_step()) return SampleReject::kStaleStep;
  if (!(m.send_time() > link.newest_send_time())) return SampleReject::kStaleSendTime;
  if (std::abs(m.send_time() - step * scenario_.dt) > time_tolerance(scenario_.dt)) return SampleReject::kTimeMismatch;
  return std::nullopt;
}

void OutputValidator::drop(OutputVerdict& verdict, SampleReject reason, std::uint32_t key, std::size_t size) {
  if (verdict.slot < 0) {
    unattributed_.add(reason);
  } else {
    node_.link(verdict.slot).reject(reason);
  }
  ++verdict.dropped;
  verdict.reject = reason;
  const long unlogged = log_file_ ? log_.admit(reason, monotonic_seconds()) : -1;
  if (unlogged >= 0) {
    log::write(log_file_, log::Level::kWarn,
               log::format("dropped an output keyed %u (%zu bytes): %s: %s%s", key, size,
                           to_string(reason), describe(reason), unlogged_note(unlogged).c_str()));
  }
}

ControlValidator::ControlValidator(const Scenario& scenario, std::string run_id, bool realtime, std::FILE* log)
    : scenario_(scenario), run_id_(std::move(run_id)), realtime_(realtime), log_file_(log) {}

bool ControlValidator::check(std::uint32_t key, std::span<const std::uint8_t> bytes, RunControlMsg& message) {
  std::optional<ControlReject> reason;
  if (bytes.size() > kControlSizeCap) {
    reason = ControlReject::kOversized;
  } else if (!message.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    reason = ControlReject::kMalformed;
  } else {
    reason = check_fields(key, message);
  }
  if (!reason) return true;
  rejected_.add(*reason);
  const long unlogged = log_file_ ? log_.admit(*reason, monotonic_seconds()) : -1;
  if (unlogged >= 0) {
    log::write(log_file_, log::Level::kWarn,
               log::format("dropped a control message keyed %u (%zu bytes): %s: %s%s", key,
                           bytes.size(), to_string(*reason), describe(*reason), unlogged_note(unlogged).c_str()));
  }
  return false;
}

std::optional<ControlReject> ControlValidator::check_fields(std::uint32_t key, const RunControlMsg& m) const {
  const RunControlMsg::Kind kind = m.kind();
  const bool from_agent =
      kind == RunControlMsg::READY || kind == RunControlMsg::CLOCK_REPLY || kind == RunControlMsg::RUNNING;
  const bool from_coordinator = kind == RunControlMsg::START || kind == RunControlMsg::STOP ||
                                kind == RunControlMsg::CLOCK_PROBE || kind == RunControlMsg::OPERATOR;
  if (!from_agent && !from_coordinator) return ControlReject::kUnknownKind;
  if (m.run_id() != run_id_) return ControlReject::kWrongRun;
  if (from_agent) {
    if (key == 0) return ControlReject::kWrongSender;
    if (agent_index(scenario_, key) < 0) return ControlReject::kUnknownSender;
    if (m.agent() != key) return ControlReject::kSenderMismatch;
  } else if (key != control_key(m)) {  // 0; an operator command: its leader's id
    return ControlReject::kWrongSender;
  }
  bool fields_ok = true;
  switch (kind) {
    case RunControlMsg::READY: fields_ok = m.start_wall_ns() == 0 && m.reason().empty(); break;
    case RunControlMsg::RUNNING:
      fields_ok = m.reason().empty() && m.start_wall_ns() >= 0 && (!realtime_ || m.start_wall_ns() > 0);
      break;
    // The stamps are CLOCK_REALTIME, so positive; that also keeps their differences from overflowing.
    case RunControlMsg::CLOCK_REPLY:
      fields_ok = m.probe_t1_ns() > 0 && m.probe_t2_ns() > 0 && m.probe_t3_ns() > 0;
      break;
    case RunControlMsg::CLOCK_PROBE: fields_ok = agent_index(scenario_, m.agent()) >= 0 && m.probe_t1_ns() > 0; break;
    // The real-time clock starts at start_wall_ns; the virtual clock does not read it.
    case RunControlMsg::START:
      fields_ok = m.agent() == 0 && m.start_wall_ns() >= 0 && (!realtime_ || m.start_wall_ns() > 0);
      break;
    // The reason ends up in the agents' logs and reports.
    case RunControlMsg::STOP: fields_ok = m.agent() == 0 && m.start_wall_ns() == 0 && printable(m.reason()); break;
    // To the operator's leader only; the command's own checks are get_command's.
    case RunControlMsg::OPERATOR: {
      const int leader = scenario_.operator_spec.agent;
      tasksync::OperatorCommand command;
      fields_ok = leader >= 0 && m.agent() == static_cast<std::uint32_t>(scenario_.agents[leader].id) &&
                  get_command(m.command(), scenario_.trajectory.dim(), command);
      break;
    }
    default: break;
  }
  if (!fields_ok) return ControlReject::kBadField;
  return std::nullopt;
}

}  // namespace tasksync::wire
