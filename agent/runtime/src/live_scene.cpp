#include "tasksync/runtime/live_scene.hpp"

namespace tasksync {
namespace {

nlohmann::json vector_json(const VecX& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

nlohmann::json agent_json(const AgentSpec& a) {
  nlohmann::json out = {{"id", a.id}, {"plant", a.plant.type_name()}};
  if (a.plant.type == PlantSpec::Type::kPhantomOmni) {
    out["l1"] = a.plant.omni.l1;
    out["l2"] = a.plant.omni.l2;
  } else {
    nlohmann::json lengths = nlohmann::json::array();
    for (const PlanarLink& link : a.plant.links) lengths.push_back(link.length);
    out["links"] = lengths;
  }
  return out;
}

}  // namespace

nlohmann::json live_scene(const Scenario& s) {
  nlohmann::json agents = nlohmann::json::array(), links = nlohmann::json::array(), pairs = nlohmann::json::array();
  for (const AgentSpec& a : s.agents) agents.push_back(agent_json(a));
  for (const LinkSpec& l : s.links) {
    links.push_back({{"from", s.agents[l.from].id}, {"to", s.agents[l.to].id}, {"delay_mean", l.delay().mean()}});
  }
  for (const auto& [a, b] : s.graph().neighbour_pairs()) pairs.push_back({s.agents[a].id, s.agents[b].id});
  const SinusoidTrajectory& x = s.trajectory;
  nlohmann::json scene = {{"scenario", s.name}, {"dt", s.dt}, {"duration", s.duration}, {"sync_law", to_string(s.law)},
                          {"task_dim", x.dim()}, {"agents", agents}, {"links", links}, {"pairs", pairs},
                          {"trajectory", {{"offset", vector_json(x.offset)}, {"amplitude", vector_json(x.amplitude)},
                                          {"omega", vector_json(x.omega)}, {"phase", vector_json(x.phase)}}}};
  // The page shows the drag ring of a live operator (docs/operator.md); a replayed trace has none.
  const OperatorSpec& op = s.operator_spec;
  if (op.enabled() && op.trace.empty()) {
    scene["operator"] = {{"agent", s.agents[op.agent].id},
                         {"mode", op.mode == OperatorMode::kForce ? "force" : "target"},
                         {"workspace", {{"min", vector_json(op.workspace_min)}, {"max", vector_json(op.workspace_max)}}}};
  }
  return scene;
}

}  // namespace tasksync
