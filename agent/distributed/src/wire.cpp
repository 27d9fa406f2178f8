#include "tasksync/distributed/wire.hpp"

#include <cmath>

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

std::span<const std::uint8_t> serialize(const google::protobuf::MessageLite& message, Codec& codec) {
  codec.buffer.resize(message.ByteSizeLong());
  message.SerializeWithCachedSizesToArray(codec.buffer.data());
  return codec.buffer;
}

}  // namespace

int agent_index(const Scenario& scenario, std::uint32_t id) {
  for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
    if (scenario.agents[i].id == static_cast<int>(id)) return static_cast<int>(i);
  }
  return -1;
}

std::span<const std::uint8_t> encode_output(const OutputSample& s, std::int64_t wall_send_ns, Codec& codec) {
  AgentOutput& m = codec.output;
  m.set_sender(s.sender);
  m.set_step(s.step);
  m.set_send_time(s.send_time);
  m.set_wall_send_ns(wall_send_ns);
  put(s.r, m.mutable_r());
  put(s.x, m.mutable_x());
  m.mutable_hears()->Clear();
  for (int i = 0; i < s.hears_count; ++i) m.add_hears(static_cast<std::uint32_t>(s.hears[i]));
  codec.buffer.reserve(max_output_bytes(kMaxTaskDim));  // no reallocation as the step's varint grows
  return serialize(m, codec);
}

void append_step(const tasksync::StepTelemetry& s, Codec& codec) {
  wire::StepTelemetry& m = *codec.telemetry.mutable_batch()->add_steps();
  m.set_agent(s.agent);
  m.set_step(s.step);
  m.set_t(s.t);
  m.set_status(static_cast<wire::StepStatus>(s.status));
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
}

int batch_size(const Codec& codec) {
  return codec.telemetry.has_batch() ? codec.telemetry.batch().steps_size() : 0;
}

std::span<const std::uint8_t> encode_batch(Codec& codec) {
  const auto bytes = serialize(codec.telemetry, codec);
  codec.telemetry.mutable_batch()->mutable_steps()->Clear();  // keeps the elements for reuse
  return bytes;
}

std::span<const std::uint8_t> encode_report(const AgentReport& report, Codec& codec) {
  Telemetry message;
  *message.mutable_report() = report;
  return serialize(message, codec);
}

bool parse_telemetry(std::span<const std::uint8_t> bytes, Codec& codec) {
  return codec.telemetry.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) &&
         (codec.telemetry.has_batch() || codec.telemetry.has_report());
}

bool decode_step(const wire::StepTelemetry& m, const Scenario& scenario, tasksync::StepTelemetry& out) {
  const int index = agent_index(scenario, m.agent());
  if (index < 0 || m.step() > static_cast<std::uint64_t>(scenario.steps())) return false;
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
  out.status = static_cast<tasksync::StepStatus>(m.status());
  out.det_jjt = m.det_jjt();
  // One per incoming link; NaN marks a gap, so only the count is checked.
  int incoming = 0;
  for (const LinkSpec& link : scenario.links) incoming += link.to == index ? 1 : 0;
  if (m.effective_delay_size() != incoming || !get(m.link_weight(), incoming, out.link_weight)) return false;
  out.effective_delay.resize(incoming);
  for (int k = 0; k < incoming; ++k) out.effective_delay[k] = m.effective_delay(k);
  out.present = true;
  return true;
}

std::vector<std::uint8_t> encode_control(const RunControl& control) {
  std::vector<std::uint8_t> bytes(control.ByteSizeLong());
  control.SerializeToArray(bytes.data(), static_cast<int>(bytes.size()));
  return bytes;
}

bool decode_control(std::span<const std::uint8_t> bytes, RunControl& control) {
  return control.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) &&
         control.kind() != RunControl::KIND_UNSPECIFIED;
}

void put_health(const LinkHealthSummary& h, wire::LinkHealth& out) {
  out.set_deadline_missed(h.deadline_missed);
  out.set_recovered(h.recovered);
  out.set_dropped(h.dropped);
  out.set_readmitted(h.readmitted);
  out.set_dropped_seconds(h.dropped_seconds);
  out.set_events_total(h.events_total);
  for (const tasksync::LinkEvent& e : h.events) {
    wire::LinkEvent& event = *out.add_events();
    event.set_kind(static_cast<wire::LinkEvent::Kind>(e.kind));
    event.set_t(e.t);
    event.set_cause(static_cast<wire::LinkEvent::Cause>(e.cause));
  }
}

LinkHealthSummary get_health(const wire::LinkHealth& h) {
  LinkHealthSummary out;
  out.deadline_missed = static_cast<long>(h.deadline_missed());
  out.recovered = static_cast<long>(h.recovered());
  out.dropped = static_cast<long>(h.dropped());
  out.readmitted = static_cast<long>(h.readmitted());
  out.dropped_seconds = h.dropped_seconds();
  out.events_total = static_cast<long>(h.events_total());
  for (const wire::LinkEvent& e : h.events()) {
    // Telemetry comes from authenticated agents; out-of-range enums still must not index arrays.
    if (!wire::LinkEvent::Kind_IsValid(e.kind()) || !wire::LinkEvent::Cause_IsValid(e.cause())) continue;
    out.events.push_back({static_cast<tasksync::LinkEvent::Kind>(e.kind()), e.t(),
                          static_cast<DropCause>(e.cause())});
  }
  return out;
}

}  // namespace tasksync::wire
