#include "tasksync/control/graph.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <deque>
#include <set>
#include <stdexcept>

namespace tasksync {

CommunicationGraph::CommunicationGraph(std::vector<int> agent_ids, std::vector<DirectedLink> links)
    : n_(static_cast<int>(agent_ids.size())),
      ids_(std::move(agent_ids)),
      links_(std::move(links)),
      incoming_(n_) {
  if (n_ < 1) throw std::invalid_argument("graph: expected at least one agent");
  std::set<std::pair<int, int>> seen;
  for (size_t k = 0; k < links_.size(); ++k) {
    const DirectedLink& l = links_[k];
    if (l.from < 0 || l.from >= n_ || l.to < 0 || l.to >= n_) {
      throw std::invalid_argument("graph: link " + std::to_string(k) + " names an unknown agent");
    }
    if (l.from == l.to) throw std::invalid_argument("graph: link " + std::to_string(k) + " is a self-loop");
    if (!seen.insert({l.from, l.to}).second) {
      throw std::invalid_argument("graph: link " + std::to_string(k) + " repeats an earlier link");
    }
    incoming_[l.to].push_back(static_cast<int>(k));
  }
}

std::vector<std::pair<int, int>> CommunicationGraph::neighbour_pairs() const {
  std::set<std::pair<int, int>> pairs;
  for (const DirectedLink& l : links_) pairs.insert({std::min(l.from, l.to), std::max(l.from, l.to)});
  return {pairs.begin(), pairs.end()};
}

std::optional<std::string> CommunicationGraph::balance_violation() const {
  std::vector<int> in(n_, 0), out(n_, 0);
  for (const DirectedLink& l : links_) {
    ++out[l.from];
    ++in[l.to];
  }
  for (int i = 0; i < n_; ++i) {
    if (in[i] != out[i]) {
      return "agent " + std::to_string(ids_[i]) + " receives from " + std::to_string(in[i]) +
             " neighbours but sends to " + std::to_string(out[i]);
    }
  }
  return std::nullopt;
}

std::optional<std::string> CommunicationGraph::connectivity_violation() const {
  // Strongly connected iff agent 0 reaches everyone along links and against them.
  for (bool forward : {true, false}) {
    std::vector<bool> reached(n_, false);
    std::vector<int> stack{0};
    reached[0] = true;
    while (!stack.empty()) {
      const int at = stack.back();
      stack.pop_back();
      for (const DirectedLink& l : links_) {
        const int from = forward ? l.from : l.to;
        const int to = forward ? l.to : l.from;
        if (from == at && !reached[to]) {
          reached[to] = true;
          stack.push_back(to);
        }
      }
    }
    const auto missing = std::find(reached.begin(), reached.end(), false);
    if (missing != reached.end()) {
      const int i = static_cast<int>(missing - reached.begin());
      const std::string first = std::to_string(ids_[0]), other = std::to_string(ids_[i]);
      return forward ? "agent " + other + " cannot be reached from agent " + first
                     : "agent " + first + " cannot be reached from agent " + other;
    }
  }
  return std::nullopt;
}

double CommunicationGraph::algebraic_connectivity() const {
  if (n_ < 2) return 0.0;
  Eigen::MatrixXd laplacian = Eigen::MatrixXd::Zero(n_, n_);  // L = D_in - A
  for (const DirectedLink& l : links_) {
    laplacian(l.to, l.to) += 1.0;
    laplacian(l.to, l.from) -= 1.0;
  }
  const Eigen::MatrixXd symmetrized = 0.5 * (laplacian + laplacian.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(symmetrized, Eigen::EigenvaluesOnly);
  return solver.eigenvalues()[1];  // ascending
}

std::optional<int> CommunicationGraph::diameter() const {
  std::vector<std::vector<int>> successors(n_);
  for (const DirectedLink& l : links_) successors[l.from].push_back(l.to);
  int longest = 0;
  for (int source = 0; source < n_; ++source) {
    std::vector<int> hops(n_, -1);
    hops[source] = 0;
    std::deque<int> queue{source};
    while (!queue.empty()) {
      const int at = queue.front();
      queue.pop_front();
      for (const int next : successors[at]) {
        if (hops[next] < 0) {
          hops[next] = hops[at] + 1;
          queue.push_back(next);
        }
      }
    }
    for (const int h : hops) {
      if (h < 0) return std::nullopt;
      longest = std::max(longest, h);
    }
  }
  return longest;
}

}  // namespace tasksync
