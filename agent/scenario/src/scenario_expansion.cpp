#include "tasksync/scenario/scenario_expansion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <set>

#include "tasksync/scenario/block_reader.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync {
namespace {

/// A generator for one purpose, from a seed and a stream number (mt19937_64's output is fixed by
/// the standard; the draws below avoid the library-defined std:: distributions, so every platform
/// expands a scenario alike).
std::mt19937_64 seeded_generator(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32)};
  return std::mt19937_64(sequence);
}

/// Uniform in [0, 1), 53 bits.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Uniform in [-1, 1).
double uniform_pm1(std::mt19937_64& rng) { return 2.0 * uniform01(rng) - 1.0; }

/// Uniform integer in [0, n), unbiased (rejection of the short last range).
int uniform_below(std::mt19937_64& rng, int n) {
  const std::uint64_t range = static_cast<std::uint64_t>(n);
  const std::uint64_t threshold = (0 - range) % range;
  for (;;) {
    const std::uint64_t r = rng();
    if (r >= threshold) return static_cast<int>(r % range);
  }
}

/// A YAML scalar holding `value` exactly (17 significant digits read back to the same double).
YAML::Node exact_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return YAML::Node(std::string(text));
}

std::uint64_t optional_seed(const ConfigNode& parent, std::uint64_t fallback) {
  const auto seed = parent.find("seed");
  if (!seed) return fallback;
  const int value = seed->integer();
  if (value < 0) seed->fail("expected an integer >= 0");
  return static_cast<std::uint64_t>(value);
}

// ---- fleet ----

/// Half-widths of the seeded perturbations: relative for link lengths, masses and inertias
/// (factor uniform in [1 - p, 1 + p]), absolute for q0 (offset uniform in [-a, a] rad).
struct Perturbation {
  double length = 0.0, mass = 0.0, inertia = 0.0;
  double q0 = 0.0;  ///< [rad]
};

Perturbation parse_perturbation(const ConfigNode& perturb) {
  perturb.expect_keys({"length", "mass", "inertia", "q0"});
  Perturbation p;
  const auto relative = [&](const char* key, double& value) {
    if (auto v = perturb.find(key)) {
      value = v->number();
      if (value < 0.0 || value >= 1.0) v->fail("expected a relative half-width in [0, 1)");
    }
  };
  relative("length", p.length);
  relative("mass", p.mass);
  relative("inertia", p.inertia);
  if (auto q0 = perturb.find("q0")) {
    p.q0 = q0->number();
    if (p.q0 < 0.0) q0->fail("expected a half-width >= 0 [rad]");
  }
  return p;
}

/// Agent `id`'s copy of `tmpl`, perturbed by its own stream of `seed`: per link (base to tip)
/// length, mass and inertia, then per joint q0. The stream depends on the id alone, so a member
/// is the same whatever the fleet's count.
YAML::Node fleet_member(const ConfigNode& tmpl, int id, const Perturbation& p, std::uint64_t seed) {
  YAML::Node member = YAML::Clone(tmpl.yaml());
  member["id"] = id;
  std::mt19937_64 rng = seeded_generator(seed, static_cast<std::uint64_t>(id));
  const ConfigNode plant = tmpl["plant"];
  if (plant["type"].text() == "planar_arm") {
    const std::vector<ConfigNode> links = plant["links"].items();
    for (size_t k = 0; k < links.size(); ++k) {
      for (const auto& [key, half_width] :
           {std::pair{"length", p.length}, std::pair{"mass", p.mass}, std::pair{"inertia", p.inertia}}) {
        const double factor = 1.0 + half_width * uniform_pm1(rng);
        member["plant"]["links"][k][key] = exact_number(links[k][key].number() * factor);
      }
    }
  }
  const std::vector<double> q0 = tmpl["q0"].numbers();
  for (size_t j = 0; j < q0.size(); ++j) member["q0"][j] = exact_number(q0[j] + p.q0 * uniform_pm1(rng));
  return member;
}

std::string member_path(const ConfigNode& tmpl, int id) {
  return tmpl.path() + " (agent " + std::to_string(id) + ")";
}

}  // namespace

AgentEntries expand_agents(const ConfigNode& root, std::uint64_t scenario_seed) {
  AgentEntries out;
  const std::optional<ConfigNode> fleet = root.find("fleet");
  const std::optional<ConfigNode> agents = root.find("agents");
  if (!fleet && !agents) root.fail("missing required key 'agents' (or 'fleet')");
  std::vector<YAML::Node> members;
  std::vector<ConfigNode> templates;
  if (fleet) {
    fleet->expect_keys({"count", "templates", "perturb", "seed"});
    const ConfigNode count_node = (*fleet)["count"];
    const int count = count_node.integer();
    if (count < 1 || count > kMaxFleetCount) {
      count_node.fail("expected 1 to " + std::to_string(kMaxFleetCount) + " agents, got " + std::to_string(count));
    }
    templates = (*fleet)["templates"].items();
    if (templates.empty()) (*fleet)["templates"].fail("expected at least one template");
    for (const ConfigNode& t : templates) {
      t.expect_keys({"plant", "q0", "qdot0", "subtask", "controller"});  // no id: the fleet numbers them
    }
    const Perturbation perturbation = fleet->has("perturb") ? parse_perturbation((*fleet)["perturb"]) : Perturbation{};
    const std::uint64_t seed = optional_seed(*fleet, scenario_seed);
    for (int id = 1; id <= count; ++id) {
      const ConfigNode& tmpl = templates[static_cast<size_t>(id - 1) % templates.size()];
      members.push_back(fleet_member(tmpl, id, perturbation, seed));
      out.template_of.emplace(id, tmpl);
    }
  }
  // Hand-written agents: merged over the fleet member of the same id, else appended.
  std::vector<std::optional<ConfigNode>> override_of(members.size());
  std::vector<ConfigNode> extra;
  if (agents) {
    for (const ConfigNode& a : agents->items()) {
      const int id = a["id"].integer();
      if (id >= 1 && id <= static_cast<int>(members.size())) {
        if (override_of[id - 1]) a["id"].fail("agent id " + std::to_string(id) + " is used twice");
        override_of[id - 1] = ConfigNode(merge_yaml(members[id - 1], a.yaml()), a.file(), a.path());
        out.template_of.erase(id);
      } else {
        extra.push_back(a);
      }
    }
  }
  for (size_t i = 0; i < members.size(); ++i) {
    const int id = static_cast<int>(i) + 1;
    const ConfigNode& tmpl = templates[i % templates.size()];
    out.entries.push_back(override_of[i] ? *override_of[i] : ConfigNode(members[i], root.file(), member_path(tmpl, id)));
  }
  out.entries.insert(out.entries.end(), extra.begin(), extra.end());
  return out;
}

// ---- topology ----

namespace {

std::vector<TopologyEdge> ring(int n, bool both_ways) {
  std::vector<TopologyEdge> edges;
  if (n < 2) return edges;
  const int count = (both_ways && n == 2) ? 1 : n;  // the 2-ring's closing edge is its first
  for (int i = 0; i < count; ++i) edges.push_back({i, (i + 1) % n, both_ways});
  return edges;
}

std::vector<TopologyEdge> complete(int n) {
  std::vector<TopologyEdge> edges;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) edges.push_back({a, b, true});
  }
  return edges;
}

/// The hub (`center`, an agent id; default the first agent) joined both ways to every other agent.
std::vector<TopologyEdge> star(const ConfigNode& topology, const std::vector<int>& agent_ids) {
  const int n = static_cast<int>(agent_ids.size());
  int hub = 0;
  if (auto center = topology.find("center")) {
    const auto at = std::find(agent_ids.begin(), agent_ids.end(), center->integer());
    if (at == agent_ids.end()) center->fail("no agent has id " + center->text());
    hub = static_cast<int>(at - agent_ids.begin());
  }
  std::vector<TopologyEdge> edges;
  for (int leaf = 0; leaf < n; ++leaf) {
    if (leaf != hub) edges.push_back({hub, leaf, true});
  }
  return edges;
}

/// i -> i + o (mod n) for every offset o: every agent sends and receives |offsets| links, so the
/// graph is balanced; strongly connected iff gcd(offsets, n) = 1.
std::vector<TopologyEdge> circulant(const ConfigNode& topology, int n) {
  const ConfigNode offsets_node = topology["offsets"];
  std::set<int> offsets;
  int divisor = n;
  for (const ConfigNode& o : offsets_node.items()) {
    const int offset = ((o.integer() % n) + n) % n;
    if (offset == 0) o.fail("expected an offset that is not a multiple of the agent count " + std::to_string(n));
    if (!offsets.insert(offset).second) o.fail("offset " + o.text() + " repeats an earlier one (mod " + std::to_string(n) + ")");
    divisor = std::gcd(divisor, offset);
  }
  if (offsets.empty()) offsets_node.fail("expected at least one offset");
  if (divisor != 1) {
    offsets_node.fail("the circulant is not strongly connected: gcd(offsets, " + std::to_string(n) + ") = " +
                      std::to_string(divisor) + ", expected 1");
  }
  std::vector<TopologyEdge> edges;
  for (int i = 0; i < n; ++i) {
    for (const int offset : offsets) edges.push_back({i, (i + offset) % n, false});
  }
  return edges;
}

/// rows x cols grid, row-major, each agent joined both ways to its right and lower neighbour
/// with wrap-around (a pair met twice, as in a 2-row torus, is joined once).
std::vector<TopologyEdge> torus(const ConfigNode& topology, int n) {
  const int rows = topology["rows"].integer(), cols = topology["cols"].integer();
  if (rows < 1) topology["rows"].fail("expected an integer >= 1");
  if (cols < 1) topology["cols"].fail("expected an integer >= 1");
  const long long cells = static_cast<long long>(rows) * cols;  // int * int may overflow
  if (cells != n) {
    topology["rows"].fail("expected rows * cols = the agent count " + std::to_string(n) + ", got " +
                          std::to_string(rows) + " * " + std::to_string(cols) + " = " + std::to_string(cells));
  }
  std::vector<TopologyEdge> edges;
  std::set<std::pair<int, int>> joined;
  const auto join = [&](int a, int b) {
    if (a != b && joined.insert({std::min(a, b), std::max(a, b)}).second) edges.push_back({a, b, true});
  };
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      join(r * cols + c, r * cols + (c + 1) % cols);
      join(r * cols + c, ((r + 1) % rows) * cols + c);
    }
  }
  return edges;
}

/// The union of `degree` random Hamiltonian cycles with no directed link twice: balanced (each
/// cycle adds one link in and one out per agent) and strongly connected (one cycle alone is).
/// A cycle that repeats a link is redrawn from the same stream.
std::vector<TopologyEdge> random_balanced(const ConfigNode& topology, int n, std::uint64_t scenario_seed) {
  const ConfigNode degree_node = topology["degree"];
  const int degree = degree_node.integer();
  if (degree < 1 || degree > n - 1) {
    degree_node.fail("expected an out-degree from 1 to " + std::to_string(n - 1) + " (agents - 1), got " +
                     std::to_string(degree));
  }
  constexpr int kDrawsPerCycle = 100000;
  std::mt19937_64 rng = seeded_generator(optional_seed(topology, scenario_seed), 0);
  std::set<std::pair<int, int>> used;
  std::vector<TopologyEdge> edges;
  std::vector<int> order(n);
  for (int cycle = 0; cycle < degree; ++cycle) {
    bool placed = false;
    for (int draw = 0; draw < kDrawsPerCycle && !placed; ++draw) {
      std::iota(order.begin(), order.end(), 0);
      for (int i = n - 1; i > 0; --i) std::swap(order[i], order[uniform_below(rng, i + 1)]);  // Fisher-Yates
      bool fresh = true;
      for (int t = 0; t < n && fresh; ++t) fresh = !used.count({order[t], order[(t + 1) % n]});
      if (!fresh) continue;
      for (int t = 0; t < n; ++t) {
        used.insert({order[t], order[(t + 1) % n]});
        edges.push_back({order[t], order[(t + 1) % n], false});
      }
      placed = true;
    }
    if (!placed) {
      degree_node.fail("found no Hamiltonian cycle number " + std::to_string(cycle + 1) + " disjoint from the others in " +
                       std::to_string(kDrawsPerCycle) + " draws; expected a smaller degree (or type complete)");
    }
  }
  return edges;
}

/// One entry's delay under `spread`: offset uniform in [lo, hi] [s]; with `min_delay`, the terms'
/// amplitudes scaled so that sum |amplitude_k| = offset - min_delay (T(t) reaches down to it).
YAML::Node spread_delay(const ConfigNode& spread, const ConfigNode& delay, std::mt19937_64& rng) {
  const ConfigNode range = spread["offset"];
  const std::vector<double> bounds = range.numbers(2, "lowest and highest offset [s]");
  if (!(bounds[0] >= 0.0 && bounds[1] >= bounds[0])) range.fail("expected 0 <= lowest <= highest");
  if (delay.has("trace")) delay.fail("a spread needs offset and terms, not a trace");
  YAML::Node out = YAML::Clone(delay.yaml());
  const double offset = bounds[0] + (bounds[1] - bounds[0]) * uniform01(rng);
  out["offset"] = exact_number(offset);
  if (auto min_delay = spread.find("min_delay")) {
    const double floor = min_delay->number();
    if (floor < 0.0 || floor > bounds[0]) min_delay->fail("expected 0 <= min_delay <= the lowest offset");
    double swing = 0.0;
    const std::vector<ConfigNode> terms = delay.has("terms") ? delay["terms"].items() : std::vector<ConfigNode>{};
    for (const ConfigNode& t : terms) swing += std::abs(t["amplitude"].number());
    if (!(swing > 0.0)) min_delay->fail("expected delay terms with a non-zero amplitude to scale");
    for (size_t k = 0; k < terms.size(); ++k) {
      out["terms"][k]["amplitude"] = exact_number(terms[k]["amplitude"].number() * (offset - floor) / swing);
    }
  }
  return out;
}

}  // namespace

std::vector<TopologyEdge> topology_edges(const ConfigNode& topology, const std::vector<int>& agent_ids,
                                         std::uint64_t scenario_seed) {
  topology.expect_keys({"type", "offsets", "rows", "cols", "degree", "seed", "center", "link_defaults"});
  const ConfigNode type_node = topology["type"];
  const std::string type = type_node.text();
  const int n = static_cast<int>(agent_ids.size());
  if (type == "ring") return ring(n, true);
  if (type == "directed_ring") return ring(n, false);
  if (type == "complete") return complete(n);
  if (type == "star") return star(topology, agent_ids);
  if (type == "circulant") return circulant(topology, n);
  if (type == "torus") return torus(topology, n);
  if (type == "random_balanced") return random_balanced(topology, n, scenario_seed);
  type_node.fail("expected ring, directed_ring, complete, circulant, torus, random_balanced or star, got '" + type + "'");
}

std::vector<ConfigNode> expand_topology(const ConfigNode& topology, const std::vector<int>& agent_ids,
                                        std::uint64_t scenario_seed) {
  const std::vector<TopologyEdge> edges = topology_edges(topology, agent_ids, scenario_seed);
  const std::optional<ConfigNode> defaults = topology.find("link_defaults");
  if (defaults) {
    LinkSpec settings;
    std::vector<const char*> keys = keys_of([&](auto& k) { describe_link_settings(k, settings); });
    keys.push_back("spread");
    defaults->expect_keys(keys);
  }
  const std::optional<ConfigNode> spread = defaults ? defaults->find("spread") : std::nullopt;
  std::optional<std::mt19937_64> spread_rng;
  if (spread) {
    spread->expect_keys({"offset", "min_delay", "seed"});
    if (!defaults->has("delay")) defaults->fail("a spread needs a delay to spread");
    spread_rng = seeded_generator(optional_seed(*spread, scenario_seed), 1);
  }
  const std::string path = defaults ? defaults->path() : topology.path();
  std::vector<ConfigNode> entries;
  for (const TopologyEdge& e : edges) {
    YAML::Node entry = defaults ? YAML::Clone(defaults->yaml()) : YAML::Node(YAML::NodeType::Map);
    entry.remove("spread");
    if (spread) entry["delay"] = spread_delay(*spread, (*defaults)["delay"], *spread_rng);
    if (e.both_ways) {
      entry["between"].push_back(agent_ids[e.a]);
      entry["between"].push_back(agent_ids[e.b]);
    } else {
      entry["from"] = agent_ids[e.a];
      entry["to"] = agent_ids[e.b];
    }
    entries.emplace_back(entry, topology.file(), path);
  }
  return entries;
}

}  // namespace tasksync
