// No heap allocation in the control step (STYLE 9): the global allocator of this test binary
// counts every allocation made while the step runs.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "run_helpers.hpp"
#include "tasksync/runtime/agent_node.hpp"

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
  const Scenario s = load_scenario(test::scenario_path("paper-sim-delay25.yaml"), {"integrator.substeps=2"});
  std::vector<std::unique_ptr<AgentNode>> nodes;
  for (size_t i = 0; i < s.agents.size(); ++i) nodes.push_back(std::make_unique<AgentNode>(s, static_cast<int>(i)));
  std::vector<OutputSample> outputs(nodes.size());
  std::vector<StepTelemetry> telemetry(nodes.size());
  // The step of every agent as `sim` and the agent processes run it: outputs, receive, finish.
  auto step = [&](long k) {
    for (size_t i = 0; i < nodes.size(); ++i) ASSERT_EQ(nodes[i]->begin_step(k, outputs[i]), StepStatus::kOk);
    for (const OutputSample& out : outputs) {
      for (auto& node : nodes) node->receive(out);
    }
    for (size_t i = 0; i < nodes.size(); ++i) {
      ASSERT_TRUE(nodes[i]->has_inputs_for(k));
      nodes[i]->finish_step(k, false, telemetry[i]);
    }
  };
  step(0);  // the first step may size lazily built buffers
  g_allocations = 0;
  g_counting = true;
  for (long k = 1; k <= 500; ++k) step(k);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(telemetry[0].r.norm(), 0.0);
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
