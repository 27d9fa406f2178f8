// `tasksync check SCENARIO`: validate a scenario, print its agents, links and graph.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "command.hpp"
#include "tasksync/distributed/security.hpp"
#include "tasksync/log/log.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync::cli {
namespace {

/// `check --json`: the resolved agents and links and the graph's facts (contract: docs/scenarios.md).
nlohmann::ordered_json check_json(const Scenario& s, const CommunicationGraph& graph) {
  nlohmann::ordered_json agents = nlohmann::ordered_json::array(), links = nlohmann::ordered_json::array();
  for (const AgentSpec& a : s.agents) {
    agents.push_back({{"id", a.id}, {"plant", a.plant.type_name()}, {"dof", a.plant.dof()}});
  }
  for (const LinkSpec& l : s.links) links.push_back({{"from", s.agents[l.from].id}, {"to", s.agents[l.to].id}});
  const std::optional<int> diameter = graph.diameter();
  return {{"name", s.name},
          {"file", s.file},
          {"agents", agents},
          {"links", links},
          {"balanced", graph.balanced()},
          {"strongly_connected", graph.strongly_connected()},
          {"lambda2", graph.algebraic_connectivity()},
          {"diameter", diameter ? nlohmann::ordered_json(*diameter) : nlohmann::ordered_json(nullptr)},
          {"law", to_string(s.law)},
          {"duration", s.duration},
          {"dt", s.dt}};
}

enum class CheckOutput { kText, kJson, kResolved };

int check(const std::string& file, const std::vector<std::string>& overrides, CheckOutput output) {
  const Scenario s = load_scenario(file, overrides);
  if (!s.security_dir.empty()) check_security_material(s);
  if (output == CheckOutput::kResolved) {
    for (const std::string& w : s.warnings) log::warn(w);
    std::fputs(s.resolved_yaml.c_str(), stdout);
    return 0;
  }
  const CommunicationGraph graph = s.graph();
  if (output == CheckOutput::kJson) {
    for (const std::string& w : s.warnings) log::warn(w);
    std::printf("%s\n", check_json(s, graph).dump(2).c_str());
    return 0;
  }
  std::printf("%s: ok: scenario '%s', %zu agents, %zu directed links, law %s, %ld steps of %g s\n",
              file.c_str(), s.name.c_str(), s.agents.size(), s.links.size(),
              to_string(s.law).c_str(), s.steps(), s.dt);
  std::printf("  agent ids:");  // deploy/netns/lan.sh places the agents by these
  for (const AgentSpec& a : s.agents) std::printf(" %d", a.id);
  std::printf("\n");
  const std::optional<int> diameter = graph.diameter();
  std::printf("  graph: %sbalanced, %sstrongly connected, lambda2 %.6g, diameter %s\n", graph.balanced() ? "" : "not ",
              graph.strongly_connected() ? "" : "not ", graph.algebraic_connectivity(),
              diameter ? std::to_string(*diameter).c_str() : "- (not strongly connected)");
  for (const LinkSpec& l : s.links) {
    std::printf("  link %d->%d: delay in [%.3f, %.3f] s, mean %.3f s, max dT/dt %.3f, d %.3f", s.agents[l.from].id,
                s.agents[l.to].id, l.delay().lower_bound(), l.delay().upper_bound(), l.delay().mean(),
                l.delay().rate_bound(), l.d);
    if (l.model.impaired()) {
      std::printf("; impaired: arrival delay in [%.3f, %.3f] s", l.model.min_delay(), l.model.max_delay());
    }
    if (l.buffer) {
      std::printf("; jitter buffer: %s playout %.3f s%s%s", l.buffer->arrival_order ? "arrival order," : l.buffer->adaptive ? "adaptive," : "fixed,",
                  l.buffer->playout_delay, l.buffer->interpolate ? ", interpolated" : "",
                  std::isfinite(l.buffer->max_age) ? ", age cap" : "");
    }
    std::printf("\n");
  }
  if (!s.security_dir.empty()) {
    std::printf("  DDS Security: on, material %s (coordinator and every agent checked)\n", s.security_dir.c_str());
  }
  for (const std::string& w : s.warnings) std::printf("  warning: %s\n", w.c_str());
  return 0;
}

}  // namespace

void add_check_command(CLI::App& app, Commands& commands) {
  struct Options {
    std::string scenario;
    std::vector<std::string> overrides;
    bool json = false, resolved = false;
  };
  const auto o = std::make_shared<Options>();
  CLI::App* chk = app.add_subcommand("check", "validate a scenario and print its agents, links and graph");
  chk->add_option("scenario", o->scenario, "scenario YAML file")->required();
  chk->add_option("--set", o->overrides, "override a scenario key: key.path=value (repeatable)");
  CLI::Option* json_flag = chk->add_flag("--json", o->json, "print one JSON object (agents, links, graph facts) instead");
  chk->add_flag("--resolved", o->resolved,
                "print the scenario with every extends and --set applied, in canonical form, instead")
      ->excludes(json_flag);
  commands.push_back({chk, [o] {
                        return check(o->scenario, o->overrides,
                                     o->resolved ? CheckOutput::kResolved : o->json ? CheckOutput::kJson : CheckOutput::kText);
                      }});
}

}  // namespace tasksync::cli
