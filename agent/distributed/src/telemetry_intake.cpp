#include "tasksync/distributed/telemetry_intake.hpp"

#include <cmath>
#include <cstdio>

#include "tasksync/log/log.hpp"

#include "tasksync/runtime/simulator.hpp"

namespace tasksync {

TelemetryIntake::TelemetryIntake(const Scenario& scenario, bool realtime, StepAligner::Record record)
    : s_(scenario), graph_(scenario.graph()), aligner_(scenario, realtime, kAgentLostAfter, std::move(record)),
      live_graph_(scenario), reports_(scenario.agents.size()), effective_now_(scenario.links.size(), std::nan("")) {}

void TelemetryIntake::on_message(std::uint32_t, std::span<const std::uint8_t> bytes, std::int64_t) {
  const auto now = StepAligner::SteadyClock::now();
  if (!wire::parse_telemetry(bytes, codec_)) {
    ++invalid_;
    return;
  }
  if (codec_.telemetry.has_report()) {
    report(codec_.telemetry.report(), now);
    return;
  }
  for (const wire::StepTelemetryMsg& m : codec_.telemetry.batch().steps()) {
    if (wire::decode_step(m, s_, graph_, step_)) file(step_, now); else ++invalid_;
  }
}

void TelemetryIntake::file(const StepTelemetry& step, StepAligner::SteadyClock::time_point now) {
  if (step.status != StepStatus::kOk && failure_.empty()) {
    failure_ = "agent " + std::to_string(step.agent) + ": " + describe(step.status);
  }
  if (!aligner_.file(step, now)) return;
  const std::vector<int>& incoming = graph_.incoming(wire::agent_index(s_, step.agent));
  for (std::size_t slot = 0; slot < incoming.size(); ++slot) {
    effective_now_[incoming[slot]] = step.effective_delay[static_cast<int>(slot)];
    const auto warning = live_graph_.observe(incoming[slot], step.link_weight[static_cast<int>(slot)] > 0.0, step.t);
    if (warning) log::warn(*warning);
  }
}

void TelemetryIntake::report(const wire::AgentReportMsg& r, StepAligner::SteadyClock::time_point now) {
  const int index = wire::agent_index(s_, r.agent());
  if (index < 0) {
    ++invalid_;
    return;
  }
  reports_[index] = r;
  aligner_.finished(index, now);
  if (!r.ok() && failure_.empty()) failure_ = "agent " + std::to_string(r.agent()) + ": " + r.error();
}

}  // namespace tasksync
