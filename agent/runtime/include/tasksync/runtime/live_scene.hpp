#pragma once
// What a viewer needs to draw a scenario (docs/live-view.md): each agent's kinematics, the graph,
// the desired trajectory's parameters. The live view's `hello` frame sends it, and every run
// directory keeps it as scene.json for the replay page.

#include <nlohmann/json.hpp>

#include "tasksync/scenario/scenario.hpp"

namespace tasksync {

/// {"scenario", "dt", "duration", "sync_law", "task_dim", "agents": [{"id", "plant", "links" |
/// "l1","l2"}], "links": [{"from", "to", "delay_mean"}], "pairs": [[a, b]] (ids),
/// "trajectory": {"offset", "amplitude", "omega", "phase"}, and with a live operator "operator":
/// {"agent", "mode", "workspace": {"min", "max"}}}; agents and links in scenario order.
nlohmann::json live_scene(const Scenario& scenario);

}  // namespace tasksync
