#pragma once
// What `tasksync check SCENARIO [--set ...]` does (agent/cli/check.cpp), for the scenario and
// --set fuzz targets: load and validate, check the DDS Security material, work out the graph's
// facts. Bad input, which the CLI reports with exit status 2 (ConfigError, SecurityError), is
// the expected outcome of most inputs (the regression test, tests/fuzz/regression_test.cpp,
// checks its message); any other exception escapes and is a finding (the CLI's
// exit 1), as is an accepted scenario that breaks what its readers rely on.

#include <cmath>
#include <string>
#include <vector>

#include "fuzz_files.hpp"
#include "tasksync/distributed/security.hpp"
#include "tasksync/scenario/config_node.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync::fuzz {

/// @returns "" when `check` accepts the scenario, else the message it refuses it with.
inline std::string check_scenario(const std::string& file, const std::vector<std::string>& sets) {
  try {
    const Scenario s = load_scenario(file, sets);
    if (!s.security_dir.empty()) check_security_material(s);
    const CommunicationGraph graph = s.graph();
    (void)graph.balanced();
    (void)graph.strongly_connected();
    (void)graph.diameter();
    require(std::isfinite(graph.algebraic_connectivity()), "lambda2 is finite");
    require(!s.agents.empty(), "at least one agent");
    require(std::isfinite(s.dt) && s.dt > 0.0 && s.steps() >= 1, "a positive step and at least one of them");
    require(s.trajectory.dim() >= 1 && s.trajectory.dim() <= kMaxTaskDim, "a task dimension of 1 to kMaxTaskDim");
    const int n = static_cast<int>(s.agents.size());
    for (const LinkSpec& l : s.links) {
      require(l.from >= 0 && l.from < n && l.to >= 0 && l.to < n && l.from != l.to, "a link between two agents");
      require(std::isfinite(l.delay().upper_bound()) && l.delay().lower_bound() >= 0.0, "finite, non-negative delays");
      require(std::isfinite(l.d) && l.d > 0.0, "a finite, positive d");
    }
    for (const AgentSpec& a : s.agents) {
      require(a.plant.dof() >= 1 && a.plant.dof() <= kMaxDof, "1 to kMaxDof joints");
      require(a.q0.allFinite(), "finite q0");
    }
    return "";
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const transport::SecurityError& e) {
    return e.what();
  }
}

}  // namespace tasksync::fuzz
