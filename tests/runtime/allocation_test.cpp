// No heap allocation in the control step (STYLE 9): the global allocator of this test binary
// counts every allocation made while the step runs.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "run_helpers.hpp"
#include "tasksync/netem/sample_history.hpp"
#include "tasksync/runtime/agent_core.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace tasksync {
namespace {

TEST(Allocation, ControlStepDoesNotAllocate) {
  const Scenario s = load_scenario(test::scenario_path("paper-sim-delay25.yaml"));
  std::vector<std::unique_ptr<AgentCore>> agents;
  std::vector<netem::SampleHistory<VecX>> histories;
  for (const AgentSpec& spec : s.agents) {
    agents.push_back(std::make_unique<AgentCore>(spec, 2));
    histories.emplace_back(2000);
  }
  const CommunicationGraph graph = s.graph();
  std::vector<std::vector<NeighbourOutput>> inputs(agents.size());
  for (size_t i = 0; i < agents.size(); ++i) {
    inputs[i].resize(graph.incoming(static_cast<int>(i)).size(), {VecX::Zero(2), 0.25});
  }
  auto step = [&](long k) {
    const double t = k * s.dt;
    const TrajectorySample desired = s.trajectory.at(t);
    for (size_t i = 0; i < agents.size(); ++i) {
      ASSERT_EQ(agents[i]->compute_output(desired), StepStatus::kOk);
      histories[i].push(t, agents[i]->state().r);
    }
    for (size_t i = 0; i < agents.size(); ++i) {
      const auto& incoming = graph.incoming(static_cast<int>(i));
      for (size_t slot = 0; slot < incoming.size(); ++slot) {
        const LinkSpec& link = s.links[incoming[slot]];
        inputs[i][slot].r = histories[link.from].at(t - link.delay.at(t));
      }
      agents[i]->compute_torque(s.law, s.ks, inputs[i]);
    }
    for (auto& agent : agents) agent->advance(s.dt);
  };
  step(0);  // first step may size lazily-built buffers
  g_allocations = 0;
  g_counting = true;
  for (long k = 1; k <= 500; ++k) step(k);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(agents[0]->state().r.norm(), 0.0);
}

TEST(Allocation, CounterSeesAllocations) {  // the instrument works
  g_allocations = 0;
  g_counting = true;
  auto* p = new std::vector<double>(100);
  g_counting = false;
  delete p;
  EXPECT_GE(g_allocations.load(), 2);
}

}  // namespace
}  // namespace tasksync
