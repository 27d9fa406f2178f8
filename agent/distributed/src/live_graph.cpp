#include "tasksync/distributed/live_graph.hpp"

#include <cstdio>

namespace tasksync {

LiveGraph::LiveGraph(const Scenario& scenario) : s_(scenario), state_(scenario.links.size(), -1) {}

std::optional<std::string> LiveGraph::observe(int link, bool live, double t) {
  int& state = state_[link];
  // A link not yet in use at the start has not dropped: it has not begun.
  if (state == (live ? 1 : 0) || (state == -1 && !live)) return std::nullopt;
  const bool first_use = state == -1;
  state = live ? 1 : 0;
  if (first_use) return std::nullopt;
  std::vector<DirectedLink> in_use;
  for (std::size_t l = 0; l < s_.links.size(); ++l) {
    if (state_[l] != 0) in_use.push_back({s_.links[l].from, s_.links[l].to});
  }
  const CommunicationGraph graph(s_.agent_ids(), in_use);
  const auto disconnected = graph.connectivity_violation();
  const auto unbalanced = graph.balance_violation();
  const int from = s_.agents[s_.links[link].from].id, to = s_.agents[s_.links[link].to].id;
  if (changes_total_++ >= kMaxChanges) return std::nullopt;
  changes_.push_back({{"t", t}, {"from", from}, {"to", to}, {"live", live},
                      {"strongly_connected", !disconnected}, {"balanced", !unbalanced}});
  if (!disconnected) return std::nullopt;
  char head[96];
  std::snprintf(head, sizeof head, "t = %.3f s: link %d->%d %s", t, from, to, live ? "back" : "dropped");
  return std::string(head) + "; the live graph is not strongly connected: " + *disconnected;
}

nlohmann::json LiveGraph::to_json() const {
  nlohmann::json down = nlohmann::json::array();
  for (std::size_t l = 0; l < s_.links.size(); ++l) {
    if (state_[l] == 0) down.push_back({s_.agents[s_.links[l].from].id, s_.agents[s_.links[l].to].id});
  }
  return {{"changes", changes_}, {"changes_total", changes_total_}, {"links_down_at_end", down}};
}

}  // namespace tasksync
