#include "tasksync/runtime/step_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace tasksync {
namespace {

/// Whole steps in `seconds`, rounded up; the slack keeps k dt itself from rounding to k + 1.
long steps_up(double seconds, double dt) { return static_cast<long>(std::ceil(seconds / dt - 1e-9)); }

/// Shortest paths from `source` over the links, each weighted by link_lag_steps (Dijkstra);
/// an agent no path reaches gets `unreached`.
std::vector<long> shortest_lags_from(const Scenario& s, int source, long unreached) {
  constexpr long kInfinite = std::numeric_limits<long>::max();
  const std::size_t n = s.agents.size();
  std::vector<std::vector<std::pair<int, long>>> out(n);  // per sender: (receiver, lag)
  for (const LinkSpec& l : s.links) out[l.from].emplace_back(l.to, link_lag_steps(s, l));
  std::vector<long> dist(n, kInfinite);
  using Entry = std::pair<long, int>;  // (distance, agent)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  dist[source] = 0;
  queue.emplace(0, source);
  while (!queue.empty()) {
    const auto [d, a] = queue.top();
    queue.pop();
    if (d > dist[a]) continue;
    for (const auto& [to, lag] : out[a]) {
      if (d + lag < dist[to]) queue.emplace(dist[to] = d + lag, to);
    }
  }
  for (long& d : dist) d = std::min(d, unreached);
  return dist;
}

}  // namespace

long link_lag_steps(const Scenario& s, const LinkSpec& link) { return steps_up(link.model.max_delay(), s.dt) + 1; }

long link_lookahead_steps(const Scenario& s, const LinkSpec& link) {
  return std::max(0L, static_cast<long>(std::floor(link.model.min_delay() / s.dt + 1e-9)) - 1);
}

long output_batch_steps(const Scenario& s, int index) {
  long batch = kMaxOutputBatch;
  for (const LinkSpec& l : s.links) {
    if (l.from == index) batch = std::min(batch, link_lookahead_steps(s, l));
  }
  return std::max(1L, batch);
}

StepBounds::StepBounds(const Scenario& s, Pacing pacing, int receiver) : scenario_(s) {
  const long run = s.steps();
  switch (pacing) {
    case Pacing::kLockStep: leads_.assign(s.agents.size(), 0); break;
    case Pacing::kRealtime:
      leads_.assign(s.agents.size(), std::min(run, static_cast<long>(std::lround(kRealtimeLeadSeconds / s.dt))));
      break;
    // Every agent has begun at most link_lag_steps beyond each in-neighbour's step begun, so at
    // most the shortest path from the receiver beyond the receiver.
    case Pacing::kVirtual: leads_ = shortest_lags_from(s, receiver, run); break;
  }
}

std::size_t StepBounds::history_capacity(const LinkSpec& link) const {
  // Held at once: the sender's samples from what the receiver's step reads (the longest delay,
  // or delay plus playout through a jitter buffer, whose adaptive delay also remembers a
  // window) up to the sender's lead.
  const long samples = lead(link.from) + steps_up(link.history_span(), scenario_.dt) + 4;
  return static_cast<std::size_t>(std::min(samples, scenario_.steps() + 2));
}

long max_step_lead(const Scenario& s, Pacing pacing) {
  if (pacing != Pacing::kVirtual) return StepBounds(s, pacing, 0).lead(0);
  long lead = 0;
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const std::vector<long> from_i = shortest_lags_from(s, static_cast<int>(i), s.steps());
    lead = std::max(lead, *std::max_element(from_i.begin(), from_i.end()));
  }
  return lead;
}

}  // namespace tasksync
