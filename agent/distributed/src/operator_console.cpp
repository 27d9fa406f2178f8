#include "tasksync/distributed/operator_console.hpp"


namespace tasksync {

const char* to_string(FrameReject reason) {
  switch (reason) {
    case FrameReject::kMalformed: return "malformed";
    case FrameReject::kWrongType: return "wrong_type";
    case FrameReject::kBadActive: return "bad_active";
    case FrameReject::kWrongDimension: return "wrong_dimension";
    case FrameReject::kCount: break;
  }
  return "?";
}

OperatorConsole::OperatorConsole(const Scenario& scenario)
    : task_dim_(scenario.trajectory.dim()),
      period_(scenario.operator_spec.rate > 0.0 ? 1.0 / scenario.operator_spec.rate : scenario.dt),
      last_target_(scenario.trajectory.offset) {}

bool OperatorConsole::submit(std::string_view frame) {
  ++frames_;
  const auto reject = [&](FrameReject reason) {
    ++rejected_[static_cast<std::size_t>(reason)];
    return false;
  };
  const nlohmann::json j = nlohmann::json::parse(frame, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return reject(FrameReject::kMalformed);
  if (!j.contains("type") || j["type"] != "operator") return reject(FrameReject::kWrongType);
  if (!j.contains("active") || !j["active"].is_boolean()) return reject(FrameReject::kBadActive);
  OperatorCommand c{0, 0.0, 0, j["active"].get<bool>(), last_target_};
  if (c.active || j.contains("target")) {
    const nlohmann::json* target = j.contains("target") ? &j["target"] : nullptr;
    if (!target || !target->is_array() || static_cast<int>(target->size()) != task_dim_) {
      return reject(FrameReject::kWrongDimension);
    }
    for (int a = 0; a < task_dim_; ++a) {
      if (!(*target)[a].is_number()) return reject(FrameReject::kWrongDimension);
      // Finite: JSON has no NaN, and nlohmann refuses numbers beyond double's range (malformed).
      c.target[a] = (*target)[a].get<double>();
    }
  }
  last_target_ = c.target;
  superseded_ += pending_.has_value();
  pending_ = std::move(c);
  return true;
}

std::optional<OperatorCommand> OperatorConsole::next(double send_time, std::int64_t wall_ns) {
  // The leader takes no more (OperatorInput's flood rule): what it would drop is not sent.
  if (!pending_ || (seq_ > 0 && send_time - last_sent_ < period_ * (1.0 - 1e-9))) return std::nullopt;
  OperatorCommand c = std::move(*pending_);
  pending_.reset();
  c.seq = seq_++;
  c.send_time = last_sent_ = send_time;
  c.wall_send_ns = wall_ns;
  return c;
}

nlohmann::json OperatorConsole::summary() const {
  nlohmann::json by_reason = nlohmann::json::object();
  for (std::size_t r = 0; r < rejected_.size(); ++r) by_reason[to_string(static_cast<FrameReject>(r))] = rejected_[r];
  return {{"frames", frames_}, {"frames_sent", seq_}, {"frames_superseded", superseded_}, {"frames_rejected", by_reason}};
}

}  // namespace tasksync
