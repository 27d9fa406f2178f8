#include "tasksync/runtime/run_metrics.hpp"

#include <cmath>

namespace tasksync {
namespace {
// Window starts of the contract's "after 5 s" / "after 10 s" metrics, both ends included.
constexpr double kRmsWindowStart = 5.0;
constexpr double kMaxWindowStart = 10.0;
constexpr double kTimeEpsilon = 1e-9;

/// JSON number, or null for "no data" (negative sentinel or NaN).
nlohmann::json number_or_null(double value) {
  return std::isfinite(value) && value >= 0.0 ? nlohmann::json(value) : nlohmann::json(nullptr);
}
nlohmann::json rms_or_null(double sq_sum, long count) {
  return count > 0 ? nlohmann::json(std::sqrt(sq_sum / count)) : nlohmann::json(nullptr);
}
/// One sub-task term as configured (joints 1-based, as in the scenario file), for figures.
nlohmann::json subtask_json(const Subtask& s) {
  switch (s.kind) {
    case Subtask::Kind::kNone: return {{"type", "none"}};
    case Subtask::Kind::kManipulability: return {{"type", "manipulability"}, {"gain", s.gain}};
    case Subtask::Kind::kJointCentering: {
      std::vector<int> joints;
      for (int j : s.joints) joints.push_back(j + 1);
      return {{"type", "joint_centering"}, {"gain", s.gain}, {"joints", joints}, {"targets", s.targets}};
    }
    case Subtask::Kind::kJointLimits:
      return {{"type", "joint_limits"}, {"gain", s.gain}, {"lower", s.lower}, {"upper", s.upper}};
    case Subtask::Kind::kObstacleAvoidance: {
      nlohmann::json obstacles = nlohmann::json::array();
      for (const Obstacle& o : s.obstacles) {
        const auto list = [](const VecX& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
        obstacles.push_back(o.shape == Obstacle::Shape::kSphere
                                ? nlohmann::json{{"shape", "sphere"}, {"centre", list(o.centre)}, {"radius", o.radius}}
                                : nlohmann::json{{"shape", "plane"}, {"point", list(o.point)}, {"normal", list(o.normal)}});
      }
      return {{"type", "obstacle_avoidance"}, {"gain", s.gain}, {"clearance", s.clearance},
              {"influence", s.influence}, {"link_points", s.link_points}, {"obstacles", obstacles}};
    }
  }
  return nullptr;
}

/// The sub-task list in the scenario's form: no term as {"type": "none"}, one term as its object,
/// several as a list of them.
nlohmann::json subtasks_json(const std::vector<Subtask>& subtasks) {
  if (subtasks.empty()) return subtask_json(Subtask{});
  if (subtasks.size() == 1) return subtask_json(subtasks.front());
  nlohmann::json list = nlohmann::json::array();
  for (const Subtask& s : subtasks) list.push_back(subtask_json(s));
  return list;
}

/// T(t) = offset + sum a sin(omega t + phase), as configured.
nlohmann::json delay_model_json(const netem::DelayModel& d) {
  nlohmann::json terms = nlohmann::json::array();
  for (const netem::SinusoidTerm& t : d.terms()) {
    terms.push_back({{"amplitude", t.amplitude}, {"omega", t.omega}, {"phase", t.phase}});
  }
  return {{"offset", d.offset()}, {"terms", terms}};
}

/// LinkHealth's account of a link (docs/reliability.md).
nlohmann::json health_json(const LinkResult::Health& h) {
  nlohmann::json events = nlohmann::json::array();
  for (const LinkEvent& e : h.events) {
    nlohmann::json event = {{"t", e.t}, {"event", to_string(e.kind)}};
    if (e.kind == LinkEvent::Kind::kDropped) event["cause"] = to_string(e.cause);
    events.push_back(event);
  }
  return {{"deadline_missed", h.deadline_missed}, {"recovered", h.recovered},   {"dropped", h.dropped},
          {"readmitted", h.readmitted},           {"dropped_seconds", h.dropped_seconds},
          {"events", events},                     {"events_total", h.events_total}};
}

}  // namespace

RunMetrics::RunMetrics(const Scenario& scenario) : scenario_(scenario) {
  agents_.resize(scenario.agents.size());
  for (size_t i = 0; i < agents_.size(); ++i) agents_[i].id = scenario.agents[i].id;
  for (const auto& [a, b] : scenario.graph().neighbour_pairs()) {
    pairs_.emplace_back();
    pairs_.back().a = a;
    pairs_.back().b = b;
  }
  links_.resize(scenario.links.size());
}

void RunMetrics::record_step(double t, std::span<const AgentSample> agents) {
  const bool after_5 = t >= kRmsWindowStart - kTimeEpsilon;
  const bool after_10 = t >= kMaxWindowStart - kTimeEpsilon;
  for (size_t i = 0; i < agents_.size(); ++i) {
    AgentTrack& track = agents_[i];
    if (!agents[i].present) {
      ++track.missing_steps;
      continue;
    }
    const double error = (agents[i].x - agents[i].xd).norm();
    if (!track.started) {
      track.det_initial = agents[i].det_jjt;
      track.started = true;
    }
    track.tracking_final = error;
    track.det_final = agents[i].det_jjt;
    track.q_final = agents[i].q;
    if (after_5) {
      track.tracking_sq_after_5 += error * error;
      ++track.count_after_5;
    }
    if (after_10) track.tracking_max_after_10 = std::max(track.tracking_max_after_10, error);
  }
  worst_sync_error_ = 0;
  // A step where no pair is observed (agents down) says nothing about synchronization: it must
  // neither start nor end a settled stretch. Without pairs at all (one agent) every step settles.
  bool observed = pairs_.empty();
  for (PairTrack& pair : pairs_) {
    if (!agents[pair.a].present || !agents[pair.b].present) continue;
    observed = true;
    const double error = (agents[pair.b].x - agents[pair.a].x).norm();
    worst_sync_error_ = std::max(worst_sync_error_, error);
    pair.last = error;
    pair.sq_sum += error * error;
    ++pair.count;
    if (after_5) {
      pair.sq_sum_after_5 += error * error;
      ++pair.count_after_5;
    }
    if (after_10) pair.max_after_10 = std::max(pair.max_after_10, error);
  }
  if (observed && worst_sync_error_ >= kSettleThreshold) {
    settled_ = false;
  } else if (observed && !settled_) {
    settled_ = true;
    settle_candidate_ = t;
  }
  last_t_ = t;
}

std::vector<RunMetrics::PairNow> RunMetrics::pair_errors_now() const {
  std::vector<PairNow> out;
  for (const PairTrack& p : pairs_) out.push_back({agents_[p.a].id, agents_[p.b].id, p.last});
  return out;
}

std::vector<std::pair<int, double>> RunMetrics::tracking_errors_now() const {
  std::vector<std::pair<int, double>> out;
  for (const AgentTrack& a : agents_) out.emplace_back(a.id, a.tracking_final);
  return out;
}

nlohmann::json RunMetrics::summary() const {
  nlohmann::json agents = nlohmann::json::object();
  for (size_t i = 0; i < agents_.size(); ++i) {
    const AgentTrack& a = agents_[i];
    agents[std::to_string(a.id)] = {
        {"dof", scenario_.agents[i].plant.dof()},
        {"tracking_error_final", a.tracking_final},
        {"tracking_error_max_after_10s", number_or_null(a.tracking_max_after_10)},
        {"tracking_error_rms_after_5s", rms_or_null(a.tracking_sq_after_5, a.count_after_5)},
        {"q_final", std::vector<double>(a.q_final.data(), a.q_final.data() + a.q_final.size())},
        {"det_JJt_initial", a.det_initial},
        {"det_JJt_final", a.det_final},
        {"subtask", subtasks_json(scenario_.agents[i].gains.subtasks)},
        {"missing_steps", a.missing_steps},
    };
  }
  nlohmann::json pairs = nlohmann::json::array();
  for (const PairTrack& p : pairs_) {
    pairs.push_back({{"a", agents_[p.a].id},
                     {"b", agents_[p.b].id},
                     {"sync_error_rms", rms_or_null(p.sq_sum, p.count)},
                     {"sync_error_rms_after_5s", rms_or_null(p.sq_sum_after_5, p.count_after_5)},
                     {"sync_error_max_after_10s", number_or_null(p.max_after_10)}});
  }
  nlohmann::json links = nlohmann::json::array();
  for (std::size_t k = 0; k < links_.size(); ++k) {
    const LinkResult& l = links_[k];
    const LinkSpec& spec = scenario_.links[k];
    nlohmann::json link = {{"from", agents_[spec.from].id},
                           {"to", agents_[spec.to].id},
                           {"delay_configured_mean", spec.delay().mean()},
                           {"delay_model", delay_model_json(spec.delay())},
                           {"delay_measured_p50", number_or_null(l.delay_p50)},
                           {"delay_measured_p99", number_or_null(l.delay_p99)},
                           {"delay_measured_max", number_or_null(l.delay_max)},
                           {"network_latency_p50", number_or_null(l.latency_p50)},
                           {"network_latency_p99", number_or_null(l.latency_p99)},
                           {"network_latency_max", number_or_null(l.latency_max)},
                           {"effective_delay_p50", number_or_null(l.effective_p50)},
                           {"effective_delay_max", number_or_null(l.effective_max)},
                           {"effective_delay_rate_max", l.effective_rate_max},
                           {"eq22_holds", l.effective_rate_max < 1.0},
                           {"gaps", l.gaps},
                           {"sent", l.sent},
                           {"received", l.received},
                           {"lost", l.lost()},
                           {"late_dropped", l.late_dropped},
                           {"duplicates", l.duplicates},
                           {"invalid", l.invalid.total()},
                           {"invalid_by_reason", l.invalid.to_json()},
                           {"reordered", l.reordered},
                           {"health", health_json(l.health)}};
    links.push_back(link);
  }
  return {{"agents", agents},
          {"pairs", pairs},
          {"links", links},
          {"sync_settle_time", settled_ ? nlohmann::json(settle_candidate_) : nlohmann::json(nullptr)}};
}

}  // namespace tasksync
