#include "tasksync/distributed/wire.hpp"

#include <array>
#include <cassert>
#include <cmath>
#include <variant>

namespace tasksync::wire {
namespace {

template <typename Vec>
void put(const Vec& v, google::protobuf::RepeatedField<double>* field) {
  field->Clear();
  for (int i = 0; i < v.size(); ++i) field->Add(v[i]);
}

/// Copies a repeated field of exactly `size` finite numbers.
template <typename Vec>
bool get(const google::protobuf::RepeatedField<double>& field, int size, Vec& out) {
  if (field.size() != size) return false;
  out.resize(size);
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(field[i])) return false;
    out[i] = field[i];
  }
  return true;
}

/// A member of a domain struct and the number of the message field that carries it: the codec's
/// one spelling of a field, read by put_fields and get_fields alike. Counts travel as uint64,
/// numbers as double (Protobuf's reflection checks the field's type).
template <typename Struct>
struct FieldOf {
  std::variant<long Struct::*, double Struct::*> member;
  int number;
};

template <typename Struct, std::size_t N>
void put_fields(const Struct& from, const std::array<FieldOf<Struct>, N>& fields, google::protobuf::Message& to) {
  const google::protobuf::Reflection& reflection = *to.GetReflection();
  for (const auto& [member, number] : fields) {
    const google::protobuf::FieldDescriptor* field = to.GetDescriptor()->FindFieldByNumber(number);
    if (const auto* count = std::get_if<long Struct::*>(&member)) {
      reflection.SetUInt64(&to, field, static_cast<std::uint64_t>(from.**count));
    } else {
      reflection.SetDouble(&to, field, from.*std::get<double Struct::*>(member));
    }
  }
}

template <typename Struct, std::size_t N>
void get_fields(const google::protobuf::Message& from, const std::array<FieldOf<Struct>, N>& fields, Struct& to) {
  const google::protobuf::Reflection& reflection = *from.GetReflection();
  for (const auto& [member, number] : fields) {
    const google::protobuf::FieldDescriptor* field = from.GetDescriptor()->FindFieldByNumber(number);
    if (const auto* count = std::get_if<long Struct::*>(&member)) {
      to.**count = static_cast<long>(reflection.GetUInt64(from, field));
    } else {
      to.*std::get<double Struct::*>(member) = reflection.GetDouble(from, field);
    }
  }
}

const std::array<FieldOf<LinkResult>, 14> kLinkFields{{
    {&LinkResult::received, LinkStatsMsg::kReceivedFieldNumber},
    {&LinkResult::late_dropped, LinkStatsMsg::kLateDroppedFieldNumber},
    {&LinkResult::duplicates, LinkStatsMsg::kDuplicatesFieldNumber},
    {&LinkResult::reordered, LinkStatsMsg::kReorderedFieldNumber},
    {&LinkResult::delay_p50, LinkStatsMsg::kDelayP50FieldNumber},
    {&LinkResult::delay_p99, LinkStatsMsg::kDelayP99FieldNumber},
    {&LinkResult::delay_max, LinkStatsMsg::kDelayMaxFieldNumber},
    {&LinkResult::latency_p50, LinkStatsMsg::kLatencyP50FieldNumber},
    {&LinkResult::latency_p99, LinkStatsMsg::kLatencyP99FieldNumber},
    {&LinkResult::latency_max, LinkStatsMsg::kLatencyMaxFieldNumber},
    {&LinkResult::effective_p50, LinkStatsMsg::kEffectiveP50FieldNumber},
    {&LinkResult::effective_max, LinkStatsMsg::kEffectiveMaxFieldNumber},
    {&LinkResult::effective_rate_max, LinkStatsMsg::kEffectiveRateMaxFieldNumber},
    {&LinkResult::gaps, LinkStatsMsg::kGapsFieldNumber},
}};
const std::array<FieldOf<LinkResult::Health>, 6> kHealthFields{{
    {&LinkResult::Health::deadline_missed, LinkHealthMsg::kDeadlineMissedFieldNumber},
    {&LinkResult::Health::recovered, LinkHealthMsg::kRecoveredFieldNumber},
    {&LinkResult::Health::dropped, LinkHealthMsg::kDroppedFieldNumber},
    {&LinkResult::Health::readmitted, LinkHealthMsg::kReadmittedFieldNumber},
    {&LinkResult::Health::dropped_seconds, LinkHealthMsg::kDroppedSecondsFieldNumber},
    {&LinkResult::Health::events_total, LinkHealthMsg::kEventsTotalFieldNumber},
}};
const std::array<FieldOf<transport::SenderCounters>, 3> kSenderFields{{
    {&transport::SenderCounters::deadline_missed, LinkHealthMsg::kDdsDeadlineMissedFieldNumber},
    {&transport::SenderCounters::liveliness_lost, LinkHealthMsg::kDdsLivelinessLostFieldNumber},
    {&transport::SenderCounters::arrivals_overflowed, LinkHealthMsg::kDdsArrivalsOverflowedFieldNumber},
}};
const std::array<FieldOf<tasksync::OperatorCounts>, 7> kOperatorCountFields{{
    {&tasksync::OperatorCounts::received, OperatorCountsMsg::kReceivedFieldNumber},
    {&tasksync::OperatorCounts::lost, OperatorCountsMsg::kLostFieldNumber},
    {&tasksync::OperatorCounts::applied, OperatorCountsMsg::kAppliedFieldNumber},
    {&tasksync::OperatorCounts::nonfinite, OperatorCountsMsg::kNonfiniteFieldNumber},
    {&tasksync::OperatorCounts::flood, OperatorCountsMsg::kFloodFieldNumber},
    {&tasksync::OperatorCounts::clamped, OperatorCountsMsg::kClampedFieldNumber},
    {&tasksync::OperatorCounts::rate_limited, OperatorCountsMsg::kRateLimitedFieldNumber},
}};

std::span<const std::uint8_t> serialize(const google::protobuf::MessageLite& message, Codec& codec) {
  codec.buffer.resize(message.ByteSizeLong());
  message.SerializeWithCachedSizesToArray(codec.buffer.data());
  return codec.buffer;
}

}  // namespace

// The runtime's enums and the wire's are converted by value: each pair must agree.
static_assert(static_cast<int>(tasksync::StepStatus::kOk) == wire::STEP_OK &&
              static_cast<int>(tasksync::StepStatus::kSingular) == wire::STEP_SINGULAR &&
              static_cast<int>(tasksync::StepStatus::kNonFinite) == wire::STEP_NON_FINITE &&
              wire::StepStatusMsg_MAX == wire::STEP_NON_FINITE);
static_assert(static_cast<int>(tasksync::LinkEvent::Kind::kDeadlineMissed) == wire::LinkEventMsg::DEADLINE_MISSED &&
              static_cast<int>(tasksync::LinkEvent::Kind::kRecovered) == wire::LinkEventMsg::RECOVERED &&
              static_cast<int>(tasksync::LinkEvent::Kind::kDropped) == wire::LinkEventMsg::DROPPED &&
              static_cast<int>(tasksync::LinkEvent::Kind::kReadmitted) == wire::LinkEventMsg::READMITTED &&
              wire::LinkEventMsg::Kind_MAX == wire::LinkEventMsg::READMITTED);
static_assert(static_cast<int>(DropCause::kNone) == wire::LinkEventMsg::CAUSE_NONE &&
              static_cast<int>(DropCause::kLiveliness) == wire::LinkEventMsg::LIVELINESS_LOST &&
              static_cast<int>(DropCause::kStale) == wire::LinkEventMsg::STALE &&
              static_cast<int>(DropCause::kPeer) == wire::LinkEventMsg::PEER_DROPPED &&
              wire::LinkEventMsg::Cause_MAX == wire::LinkEventMsg::PEER_DROPPED);

wire::StepStatusMsg to_wire(tasksync::StepStatus s) { return static_cast<wire::StepStatusMsg>(s); }
tasksync::StepStatus from_wire(wire::StepStatusMsg s) { return static_cast<tasksync::StepStatus>(s); }
wire::LinkEventMsg::Kind to_wire(tasksync::LinkEvent::Kind k) { return static_cast<wire::LinkEventMsg::Kind>(k); }
tasksync::LinkEvent::Kind from_wire(wire::LinkEventMsg::Kind k) { return static_cast<tasksync::LinkEvent::Kind>(k); }
wire::LinkEventMsg::Cause to_wire(DropCause c) { return static_cast<wire::LinkEventMsg::Cause>(c); }
DropCause from_wire(wire::LinkEventMsg::Cause c) { return static_cast<DropCause>(c); }

int agent_index(const Scenario& scenario, std::uint32_t id) {
  for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
    if (scenario.agents[i].id == static_cast<int>(id)) return static_cast<int>(i);
  }
  return -1;
}

void append_output(const OutputSample& s, Codec& codec) {
  AgentOutputMsg& m = *codec.outputs.add_samples();  // reuses a cleared sample once warm
  m.set_sender(s.sender);
  m.set_step(s.step);
  m.set_send_time(s.send_time);
  put(s.r, m.mutable_r());
  put(s.x, m.mutable_x());
  put(s.reference, m.mutable_reference());
  m.mutable_hears()->Clear();
  for (int i = 0; i < s.hears_count; ++i) m.add_hears(static_cast<std::uint32_t>(s.hears[i]));
}

int output_batch_size(const Codec& codec) { return codec.outputs.samples_size(); }

std::span<const std::uint8_t> encode_outputs(std::int64_t wall_send_ns, Codec& codec) {
  for (AgentOutputMsg& m : *codec.outputs.mutable_samples()) m.set_wall_send_ns(wall_send_ns);
  // No reallocation as the steps' varints grow.
  codec.buffer.reserve(max_batch_bytes(kMaxTaskDim, true, static_cast<int>(kMaxOutputBatch)));
  const auto bytes = serialize(codec.outputs, codec);
  codec.outputs.mutable_samples()->Clear();
  return bytes;
}

std::span<const std::uint8_t> encode_output(const OutputSample& s, std::int64_t wall_send_ns, Codec& codec) {
  assert(output_batch_size(codec) == 0 && "a batch is under way in this codec");
  append_output(s, codec);
  return encode_outputs(wall_send_ns, codec);
}

void append_step(const tasksync::StepTelemetry& s, Codec& codec) {
  wire::StepTelemetryMsg& m = *codec.telemetry.mutable_batch()->add_steps();
  m.set_agent(s.agent);
  m.set_step(s.step);
  m.set_t(s.t);
  m.set_status(to_wire(s.status));
  put(s.x, m.mutable_x());
  put(s.xd, m.mutable_xd());
  put(s.r, m.mutable_r());
  put(s.tau, m.mutable_tau());
  put(s.q, m.mutable_q());
  put(s.jt_tau, m.mutable_jt_tau());
  put(s.theta_hat, m.mutable_theta_hat());
  m.set_det_jjt(s.det_jjt);
  put(s.effective_delay, m.mutable_effective_delay());
  put(s.link_weight, m.mutable_link_weight());
  if (s.has_operator) put_operator_step(s.operator_receipt, s.operator_counts, *m.mutable_operator_step());
}

void put_command(const tasksync::OperatorCommand& c, wire::OperatorCommandMsg& out) {
  out.set_seq(static_cast<std::uint64_t>(c.seq));
  out.set_send_time(c.send_time);
  out.set_wall_send_ns(c.wall_send_ns);
  out.set_active(c.active);
  put(c.target, out.mutable_target());
}

bool get_command(const wire::OperatorCommandMsg& m, int task_dim, tasksync::OperatorCommand& out) {
  // A non-finite target passes: the leader drops it and counts it (OperatorCounts::nonfinite).
  if (m.target_size() != task_dim || !std::isfinite(m.send_time()) || m.send_time() < 0.0) return false;
  out.seq = static_cast<long>(m.seq());
  out.send_time = m.send_time();
  out.wall_send_ns = m.wall_send_ns();
  out.active = m.active();
  out.target.resize(task_dim);
  for (int a = 0; a < task_dim; ++a) out.target[a] = m.target(a);
  return true;
}

void put_operator_step(const OperatorReceipt& r, const tasksync::OperatorCounts& c, wire::OperatorStepMsg& out) {
  out.set_applied(r.applied);
  if (r.applied) {
    put_command({r.seq, r.send_time, r.wall_send_ns, r.active, r.target}, *out.mutable_command());
    put(r.applied_target, out.mutable_applied_target());
  }
  out.set_clamped(r.clamped);
  out.set_rate_limited(r.rate_limited);
  out.set_wall_applied_ns(r.wall_applied_ns);
  put_fields(c, kOperatorCountFields, *out.mutable_counts());
}

/// The operator step of the leader's telemetry; false when it does not fit.
bool get_operator_step(const wire::OperatorStepMsg& m, int task_dim, OperatorReceipt& r, tasksync::OperatorCounts& c) {
  r.applied = m.applied();
  if (r.applied) {
    tasksync::OperatorCommand command;
    if (!get_command(m.command(), task_dim, command) || m.applied_target_size() != task_dim) return false;
    r.seq = command.seq;
    r.send_time = command.send_time;
    r.wall_send_ns = command.wall_send_ns;
    r.active = command.active;
    r.target = command.target;
    r.applied_target.resize(task_dim);
    // NaN when released; otherwise inside the workspace, so finite.
    for (int a = 0; a < task_dim; ++a) r.applied_target[a] = m.applied_target(a);
  }
  r.clamped = m.clamped();
  r.rate_limited = m.rate_limited();
  r.wall_applied_ns = m.wall_applied_ns();
  get_fields(m.counts(), kOperatorCountFields, c);
  return true;
}

int batch_size(const Codec& codec) {
  return codec.telemetry.has_batch() ? codec.telemetry.batch().steps_size() : 0;
}

std::span<const std::uint8_t> encode_batch(Codec& codec) {
  const auto bytes = serialize(codec.telemetry, codec);
  codec.telemetry.mutable_batch()->mutable_steps()->Clear();  // keeps the elements for reuse
  return bytes;
}

std::span<const std::uint8_t> encode_report(const AgentReportMsg& report, Codec& codec) {
  TelemetryMsg message;
  *message.mutable_report() = report;
  return serialize(message, codec);
}

bool parse_telemetry(std::span<const std::uint8_t> bytes, Codec& codec) {
  return codec.telemetry.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) &&
         (codec.telemetry.has_batch() || codec.telemetry.has_report());
}

bool decode_step(const wire::StepTelemetryMsg& m, const Scenario& scenario, const CommunicationGraph& graph,
                 tasksync::StepTelemetry& out) {
  const int index = agent_index(scenario, m.agent());
  if (index < 0 || m.step() > static_cast<std::uint64_t>(scenario.steps()) ||
      !wire::StepStatusMsg_IsValid(m.status())) {
    return false;
  }
  const int m_dim = scenario.trajectory.dim();
  const int n = scenario.agents[index].plant.dof();
  const int p = static_cast<int>(scenario.agents[index].theta_hat0.size());
  if (!(get(m.x(), m_dim, out.x) && get(m.xd(), m_dim, out.xd) && get(m.r(), m_dim, out.r) &&
        get(m.tau(), m_dim, out.tau) && get(m.q(), n, out.q) && get(m.jt_tau(), n, out.jt_tau) &&
        get(m.theta_hat(), p, out.theta_hat))) {
    return false;
  }
  out.agent = static_cast<int>(m.agent());
  out.step = static_cast<long>(m.step());
  out.t = m.t();
  out.status = from_wire(m.status());
  out.det_jjt = m.det_jjt();
  // One per incoming link; NaN marks a gap, so only the count is checked.
  const int incoming = static_cast<int>(graph.incoming(index).size());
  if (m.effective_delay_size() != incoming || !get(m.link_weight(), incoming, out.link_weight)) return false;
  out.effective_delay.resize(incoming);
  for (int k = 0; k < incoming; ++k) out.effective_delay[k] = m.effective_delay(k);
  out.has_operator = index == scenario.operator_spec.agent;
  if (out.has_operator &&
      !get_operator_step(m.operator_step(), m_dim, out.operator_receipt, out.operator_counts)) {
    return false;
  }
  out.present = true;
  return true;
}

std::vector<std::uint8_t> encode_control(const RunControlMsg& control) {
  std::vector<std::uint8_t> bytes(control.ByteSizeLong());
  control.SerializeToArray(bytes.data(), static_cast<int>(bytes.size()));
  return bytes;
}

std::uint32_t control_key(const RunControlMsg& control) {
  return control.kind() == RunControlMsg::OPERATOR ? control.agent() : 0;
}

bool decode_control(std::span<const std::uint8_t> bytes, RunControlMsg& control) {
  return control.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) &&
         control.kind() != RunControlMsg::KIND_UNSPECIFIED;
}

void put_link(const LinkReport& link, wire::LinkStatsMsg& out) {
  const LinkResult& r = link.result;
  put_fields(r, kLinkFields, out);
  out.set_invalid(r.invalid.total());
  put_counts(r.invalid, *out.mutable_invalid_by_reason());
  wire::LinkHealthMsg& h = *out.mutable_health();
  put_fields(r.health, kHealthFields, h);
  for (const tasksync::LinkEvent& e : r.health.events) {
    wire::LinkEventMsg& event = *h.add_events();
    event.set_kind(to_wire(e.kind));
    event.set_t(e.t);
    event.set_cause(to_wire(e.cause));
  }
  put_fields(link.sender, kSenderFields, h);
}

LinkReport get_link(const wire::LinkStatsMsg& l) {
  LinkReport out;
  LinkResult& r = out.result;
  get_fields(l, kLinkFields, r);
  r.invalid.add_named(l.invalid_by_reason());
  const wire::LinkHealthMsg& h = l.health();
  get_fields(h, kHealthFields, r.health);
  for (const wire::LinkEventMsg& e : h.events()) {
    // Telemetry comes from authenticated agents; out-of-range enums still must not index arrays.
    if (!wire::LinkEventMsg::Kind_IsValid(e.kind()) || !wire::LinkEventMsg::Cause_IsValid(e.cause())) continue;
    r.health.events.push_back({from_wire(e.kind()), e.t(), from_wire(e.cause())});
  }
  get_fields(h, kSenderFields, out.sender);
  return out;
}

}  // namespace tasksync::wire
