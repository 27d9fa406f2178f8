#pragma once
// The generated parts of a scenario (docs/scenarios.md, "Fleets and topologies"): `fleet`
// expands to agent entries and `topology` to link entries, in the same YAML form as hand-written
// ones, so that one parser validates both. Every draw comes from a seeded generator.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "tasksync/scenario/config_node.hpp"

namespace tasksync {

/// The largest `fleet.count`: 1024 agents. `sim` of fleet-128 takes about a minute per 20 s on
/// this 2-core machine (docs/scenarios.md), so 1024 is the most a single run can sensibly take.
inline constexpr int kMaxFleetCount = 1024;

/// The agents to parse, in scenario order: fleet members (ids 1..count, hand-written entries with
/// the same id merged over them), then hand-written agents with other ids in file order.
struct AgentEntries {
  std::vector<ConfigNode> entries;
  /// The template each unmodified fleet member came from, by agent id (for error messages).
  std::map<int, ConfigNode> template_of;
};

/// Expands `fleet` (if any) and merges the hand-written `agents` (if any) over it.
/// @throws ConfigError naming the key: a count outside 1..kMaxFleetCount, a template with an id, ...
AgentEntries expand_agents(const ConfigNode& root, std::uint64_t scenario_seed);

/// One generated link entry between 0-based agent indices: a -> b, and b -> a too if `both_ways`.
struct TopologyEdge {
  int a = 0;
  int b = 0;
  bool both_ways = false;
};

/// The edges of `topology` over the agents (ids in scenario order), in generation order
/// (docs/scenarios.md). @throws ConfigError naming the key: unknown type, a circulant that is not
/// strongly connected, a torus whose rows * cols is not the agent count, ...
std::vector<TopologyEdge> topology_edges(const ConfigNode& topology, const std::vector<int>& agent_ids,
                                         std::uint64_t scenario_seed);

/// The link entries of `topology`: each edge with `link_defaults` (minus `spread`) and, when
/// `link_defaults.spread` asks, its own delay offset and amplitudes. Errors in these entries name
/// `topology.link_defaults`.
std::vector<ConfigNode> expand_topology(const ConfigNode& topology, const std::vector<int>& agent_ids,
                                        std::uint64_t scenario_seed);

}  // namespace tasksync
