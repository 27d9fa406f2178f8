// No heap allocation in the control step (STYLE 9): the global allocator of this test binary
// counts every allocation made while the step runs.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "run_helpers.hpp"
#include "tasksync/distributed/input_validator.hpp"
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

/// Counts allocations over 500 steps of every agent of a scenario, as `sim` and the agent
/// processes run them: outputs, receive, finish.
long allocations_per_500_steps(const std::string& scenario) {
  const Scenario s = load_scenario(test::scenario_path(scenario), {"integrator.substeps=2"});
  std::vector<std::unique_ptr<AgentNode>> nodes;
  for (size_t i = 0; i < s.agents.size(); ++i) nodes.push_back(std::make_unique<AgentNode>(s, static_cast<int>(i)));
  std::vector<OutputSample> outputs(nodes.size());
  std::vector<StepTelemetry> telemetry(nodes.size());
  auto step = [&](long k) {
    for (size_t i = 0; i < nodes.size(); ++i) EXPECT_EQ(nodes[i]->begin_step(k, outputs[i]), StepStatus::kOk);
    for (auto& node : nodes) node->receive_all(outputs);
    for (size_t i = 0; i < nodes.size(); ++i) {
      EXPECT_TRUE(nodes[i]->has_inputs_for(k));
      nodes[i]->finish_step(k, false, telemetry[i]);
    }
  };
  step(0);  // the first step may size lazily built buffers
  g_allocations = 0;
  g_counting = true;
  for (long k = 1; k <= 500; ++k) step(k);
  g_counting = false;
  EXPECT_GT(telemetry[0].r.norm(), 0.0);
  return g_allocations.load();
}

TEST(Allocation, ControlStepDoesNotAllocate) {
  EXPECT_EQ(allocations_per_500_steps("paper-sim-delay25.yaml"), 0);
}

TEST(Allocation, OmniStepWithKdlGroundTruthDoesNotAllocate) {
  EXPECT_EQ(allocations_per_500_steps("omni-experiment-delay25.yaml"), 0);
}

// An agent process's receive path: encode, decode and validate, file, through jitter buffers.
TEST(Allocation, ValidatedReceivePathDoesNotAllocate) {
  const Scenario s = load_scenario(test::scenario_path("paper-sim-delay25-jitter.yaml"));
  std::vector<std::unique_ptr<AgentNode>> nodes;
  for (size_t i = 0; i < s.agents.size(); ++i) nodes.push_back(std::make_unique<AgentNode>(s, static_cast<int>(i)));
  AgentNode& receiver = *nodes[0];
  wire::OutputValidator validator(s, receiver);
  wire::Codec codec;
  std::vector<OutputSample> outputs(nodes.size());
  std::vector<StepTelemetry> telemetry(nodes.size());
  constexpr std::int64_t kWall = 1'700'000'000'000'000'000;  // a CLOCK_REALTIME stamp [ns]
  long accepted = 0;
  auto step = [&](long k) {
    for (size_t i = 0; i < nodes.size(); ++i) ASSERT_EQ(nodes[i]->begin_step(k, outputs[i]), StepStatus::kOk);
    for (const IncomingLink& link : receiver.links()) {
      const OutputSample& out = outputs[link.sender_index()];
      const auto bytes = wire::encode_output(out, kWall, codec);
      ASSERT_TRUE(validator.admit(static_cast<std::uint32_t>(out.sender), bytes, kWall + 20'000).accepted());
      ++accepted;
    }
    for (size_t i = 1; i < nodes.size(); ++i) nodes[i]->receive_all(outputs);
    for (size_t i = 0; i < nodes.size(); ++i) nodes[i]->finish_step(k, false, telemetry[i]);
  };
  step(0);
  g_allocations = 0;
  g_counting = true;
  for (long k = 1; k <= 500; ++k) step(k);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(accepted, 501 * static_cast<long>(receiver.links().size()));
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
