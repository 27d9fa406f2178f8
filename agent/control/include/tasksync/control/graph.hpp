#pragma once
// Directed communication graph between N agents (paper Section II): link j -> i means agent i
// receives r_j. Theorems 1 and 2 need it balanced and strongly connected.

#include <optional>
#include <string>
#include <vector>

namespace tasksync {

struct DirectedLink {
  int from;  ///< sender j, 0-based agent index
  int to;    ///< receiver i
};

class CommunicationGraph {
 public:
  /// @param agent_ids the agents' user-facing ids, used in messages; links use 0-based indices.
  /// @throws std::invalid_argument on out-of-range indices, self-loops or repeated links.
  CommunicationGraph(std::vector<int> agent_ids, std::vector<DirectedLink> links);

  int agent_count() const { return n_; }
  int agent_id(int index) const { return ids_[index]; }
  const std::vector<DirectedLink>& links() const { return links_; }
  /// Indices into links() of the links that agent i receives on, in order. A temporary graph
  /// (`scenario.graph().incoming(i)`) hands out a copy, so a range-for over it cannot dangle.
  const std::vector<int>& incoming(int i) const& { return incoming_[i]; }
  std::vector<int> incoming(int i) const&& { return incoming_[i]; }
  /// Unordered neighbour pairs (a < b) joined by a link in either direction.
  std::vector<std::pair<int, int>> neighbour_pairs() const;

  /// nullopt when balanced (every agent's in-degree equals its out-degree), else why not.
  std::optional<std::string> balance_violation() const;
  /// nullopt when every agent reaches every other along links, else which one is unreachable.
  std::optional<std::string> connectivity_violation() const;
  bool balanced() const { return !balance_violation(); }
  bool strongly_connected() const { return !connectivity_violation(); }

  /// Algebraic connectivity: the second-smallest eigenvalue of the symmetrized Laplacian
  /// (L + L^T)/2, with L = D_in - A, a_ij = 1 for each link j -> i (unit weights, d_ji not
  /// included). An undirected ring of N has 2 - 2 cos(2 pi / N), a complete graph N, a star 1.
  /// 0 for a single agent.
  double algebraic_connectivity() const;
  /// The longest shortest directed path between two agents [hops] (breadth-first search from
  /// every agent); nullopt when the graph is not strongly connected.
  std::optional<int> diameter() const;

 private:
  int n_;
  std::vector<int> ids_;
  std::vector<DirectedLink> links_;
  std::vector<std::vector<int>> incoming_;
};

}  // namespace tasksync
