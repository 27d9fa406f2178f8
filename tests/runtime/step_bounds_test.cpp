// StepBounds against an independent computation: on seeded random digraphs (strongly connected
// or not) with random delays, the virtual clock's lead of every agent over every other equals the
// Floyd-Warshall shortest path with each link weighted by its delay in steps plus one, clamped
// to the run; the histories are sized from it; lock-step and real time have their fixed leads.
// And a greedy virtual-clock schedule never takes any agent further ahead than the bound.

#include "tasksync/runtime/step_bounds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "runtime/run_helpers.hpp"
#include "tasksync/runtime/agent_node.hpp"

namespace tasksync {
namespace {

constexpr long kNoPath = std::numeric_limits<long>::max() / 4;

struct RandomGraph {
  Scenario s;
  std::vector<std::vector<long>> weight;  ///< [from][to]: ceil(max delay / dt) + 1, or kNoPath
};

/// `n` agents of the paper's scenario with random directed links: each ordered pair with
/// probability 0.4, delay offset in [0, 0.05] s plus a sinusoid of amplitude below it.
RandomGraph random_graph(int n, std::mt19937& random) {
  Scenario base = load_scenario(test::scenario_path("paper-sim-delay25.yaml"), {"duration=0.3"});
  RandomGraph g{base, std::vector<std::vector<long>>(n, std::vector<long>(n, kNoPath))};
  g.s.agents.assign(n, base.agents[0]);
  for (int i = 0; i < n; ++i) g.s.agents[i].id = i + 1;
  g.s.links.clear();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int from = 0; from < n; ++from) {
    for (int to = 0; to < n; ++to) {
      if (from == to || unit(random) > 0.4) continue;
      const double offset = 0.05 * unit(random);
      const double amplitude = offset * unit(random);
      LinkSpec link;
      link.from = from;
      link.to = to;
      link.model.delay = netem::DelayModel(offset, {{amplitude, 0.5, 0.0}});
      g.s.links.push_back(link);
      g.weight[from][to] = static_cast<long>(std::ceil((offset + amplitude) / g.s.dt - 1e-9)) + 1;
    }
  }
  return g;
}

TEST(StepBounds, VirtualLeadIsTheShortestPathOfLinkLags) {
  std::mt19937 random(11);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 5;
    const RandomGraph g = random_graph(n, random);
    std::vector<std::vector<long>> d = g.weight;  // Floyd-Warshall
    for (int i = 0; i < n; ++i) d[i][i] = 0;
    for (int k = 0; k < n; ++k) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) d[i][j] = std::min(d[i][j], d[i][k] + d[k][j]);
      }
    }
    long largest = 0;
    for (int receiver = 0; receiver < n; ++receiver) {
      const StepBounds bounds(g.s, Pacing::kVirtual, receiver);
      for (int sender = 0; sender < n; ++sender) {
        const long want = std::min(d[receiver][sender], g.s.steps());
        EXPECT_EQ(bounds.lead(sender), want) << "trial " << trial << ": " << sender << " over " << receiver;
        largest = std::max(largest, want);
      }
      for (const LinkSpec& l : g.s.links) {
        if (l.to != receiver) continue;
        const long span = static_cast<long>(std::ceil(l.model.delay.upper_bound() / g.s.dt - 1e-9));
        EXPECT_EQ(bounds.history_capacity(l), static_cast<std::size_t>(std::min(
                                                  bounds.lead(l.from) + span + 4, g.s.steps() + 2)));
      }
    }
    EXPECT_EQ(max_step_lead(g.s, Pacing::kVirtual), largest) << "trial " << trial;
  }
}

TEST(StepBounds, LockStepAndRealtimeLeadsAreFixed) {
  std::mt19937 random(12);
  const RandomGraph g = random_graph(4, random);
  for (int receiver = 0; receiver < 4; ++receiver) {
    const StepBounds lock(g.s, Pacing::kLockStep, receiver), realtime(g.s, Pacing::kRealtime, receiver);
    for (int sender = 0; sender < 4; ++sender) {
      EXPECT_EQ(lock.lead(sender), 0);
      EXPECT_EQ(realtime.lead(sender), std::min(g.s.steps(), std::lround(kRealtimeLeadSeconds / g.s.dt)));
    }
  }
  EXPECT_EQ(max_step_lead(g.s, Pacing::kLockStep), 0);
}

// The virtual clock's rule played out: at each turn a random agent takes every step its inputs
// allow (AgentNode::has_inputs_for, its neighbours' samples handed over as they are produced).
// No agent ever gets further ahead of another than StepBounds says.
TEST(StepBounds, NoScheduleOfTheVirtualClockExceedsTheLead) {
  std::mt19937 random(13);
  for (int trial = 0; trial < 6; ++trial) {
    RandomGraph g = random_graph(3 + trial % 2, random);
    const int n = static_cast<int>(g.s.agents.size());
    std::vector<std::unique_ptr<AgentNode>> nodes;
    for (int i = 0; i < n; ++i) nodes.push_back(std::make_unique<AgentNode>(g.s, i, Pacing::kVirtual));
    std::vector<long> begun(n, -1);
    std::vector<std::vector<OutputSample>> produced(n);
    const auto begin = [&](int i) {
      OutputSample out;
      ASSERT_EQ(nodes[i]->begin_step(++begun[i], out), StepStatus::kOk);
      produced[i].push_back(out);
      for (const LinkSpec& l : g.s.links) {
        if (l.from == i) nodes[l.to]->receive(nodes[l.to]->slot_of(out.sender), out);
      }
    };
    for (int i = 0; i < n; ++i) begin(i);
    StepTelemetry telemetry;
    for (int turn = 0; turn < 400; ++turn) {
      const int i = static_cast<int>(random() % n);
      while (begun[i] < g.s.steps() && nodes[i]->has_inputs_for(begun[i])) {
        nodes[i]->finish_step(begun[i], false, telemetry);
        begin(i);
        for (int j = 0; j < n; ++j) {
          ASSERT_LE(begun[i] - begun[j], StepBounds(g.s, Pacing::kVirtual, j).lead(i))
              << "trial " << trial << ": agent " << i << " over " << j;
        }
      }
    }
  }
}

}  // namespace
}  // namespace tasksync
