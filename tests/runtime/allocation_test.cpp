// No heap allocation in the control step (STYLE 9). This test binary defines the C allocator's
// entry points, so every allocation made while the step runs is counted: C++'s operator new,
// Eigen's (aligned) allocations, and those of shared libraries such as KDL, Protobuf and
// libstdc++, whose calls resolve to the executable's definitions first. The step also runs with
// Eigen's run-time check on: the libraries linked here are builds with EIGEN_RUNTIME_NO_MALLOC and
// assertions (tests/CMakeLists.txt), so an Eigen allocation aborts naming itself.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <kdl/jacobian.hpp>
#include <thread>
#include <unistd.h>
#include <vector>

#include "arms.hpp"
#include "run_helpers.hpp"
#include "tasksync/distributed/input_validator.hpp"
#include "tasksync/plant/kdl_reference.hpp"
#include "tasksync/runtime/agent_node.hpp"
#include "tasksync/transport/dds_transport.hpp"

namespace {
/// Only the thread under test counts: the DDS transport's test has Cyclone's threads beside it.
thread_local bool g_counting = false;
std::atomic<long> g_allocations{0};
std::atomic<long> g_frees{0};

void count(std::atomic<long>& counter) {
  if (g_counting) counter.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// glibc's allocator under its own names; glibc supports replacing the public ones this way.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) noexcept {
  count(g_allocations);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count(g_allocations);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  count(g_allocations);
  return __libc_realloc(p, size);
}
void free(void* p) noexcept {
  if (p) count(g_frees);
  __libc_free(p);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  count(g_allocations);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count(g_allocations);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  count(g_allocations);
  void* p = __libc_memalign(alignment, size);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"

namespace {
/// Counts this thread's calls into the allocator, and forbids Eigen's allocations, while it lives.
class CountingScope {
 public:
  CountingScope() {
    g_allocations = 0;
    g_frees = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    g_counting = true;
  }
  ~CountingScope() { stop(); }
  CountingScope(const CountingScope&) = delete;
  CountingScope& operator=(const CountingScope&) = delete;

  /// Ends counting early (the scope's destructor would otherwise).
  void stop() {
    g_counting = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
  long allocations() const { return g_allocations.load(); }
  long frees() const { return g_frees.load(); }
};

/// Keeps the compiler from dropping an allocation whose result is unused.
void* volatile g_sink = nullptr;
}  // namespace

namespace tasksync {
namespace {

/// Counts allocations over 500 steps of every agent of a scenario, as `sim` and the agent
/// processes run them: outputs, receive, finish.
long allocations_per_500_steps(const std::string& scenario) {
  const Scenario s = load_scenario(test::scenario_path(scenario), {"integrator.substeps=2"});
  std::vector<std::unique_ptr<AgentNode>> nodes;
  for (size_t i = 0; i < s.agents.size(); ++i) nodes.push_back(std::make_unique<AgentNode>(s, static_cast<int>(i), Pacing::kLockStep));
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
  CountingScope counting;
  for (long k = 1; k <= 500; ++k) step(k);
  counting.stop();
  EXPECT_GT(telemetry[0].r.norm(), 0.0);
  EXPECT_EQ(counting.frees(), 0);
  return counting.allocations();
}

TEST(Allocation, ControlStepDoesNotAllocate) {
  EXPECT_EQ(allocations_per_500_steps("paper-sim-delay25.yaml"), 0);
}

TEST(Allocation, OmniStepWithKdlGroundTruthDoesNotAllocate) {
  EXPECT_EQ(allocations_per_500_steps("omni-experiment-delay25.yaml"), 0);
}

TEST(Allocation, UrdfStepDoesNotAllocate) {  // the generic regressor, manipulability and ABA
  EXPECT_EQ(allocations_per_500_steps("urdf-fleet-delay25.yaml"), 0);
}

// An agent process's receive path: encode, decode and validate, file, through jitter buffers.
TEST(Allocation, ValidatedReceivePathDoesNotAllocate) {
  const Scenario s = load_scenario(test::scenario_path("paper-sim-delay25-jitter.yaml"));
  std::vector<std::unique_ptr<AgentNode>> nodes;
  for (size_t i = 0; i < s.agents.size(); ++i) nodes.push_back(std::make_unique<AgentNode>(s, static_cast<int>(i), Pacing::kLockStep));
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
  CountingScope counting;
  for (long k = 1; k <= 500; ++k) step(k);
  counting.stop();
  EXPECT_EQ(counting.allocations(), 0);
  EXPECT_EQ(counting.frees(), 0);
  EXPECT_EQ(accepted, 501 * static_cast<long>(receiver.links().size()));
}

// The control thread's take of real-time outputs over DDS: the samples wait in the arrival queue,
// filed there by the reader's listener on another thread; handing them over does not allocate.
TEST(Allocation, RealtimeOutputTakeDoesNotAllocate) {
  transport::DdsOptions o;
  o.run_id = "allocation" + std::to_string(getpid());
  o.realtime_outputs = true;
  o.output_sender = 1;
  o.output_subscriptions = {1};
  o.write[static_cast<int>(transport::Channel::kOutput)] = true;
  transport::DdsTransport writer(o);
  o.write = {};
  o.read[static_cast<int>(transport::Channel::kOutput)] = true;
  transport::DdsTransport reader(o);
  for (int tries = 0; tries < 200 && writer.matched_readers(transport::Channel::kOutput) < 1; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(writer.matched_readers(transport::Channel::kOutput), 1);
  struct Sum final : transport::Sink {
    long messages = 0, bytes = 0;
    void on_message(std::uint32_t, std::span<const std::uint8_t> b, std::int64_t) override {
      ++messages;
      bytes += static_cast<long>(b.size());
    }
  } sum;
  const std::vector<std::uint8_t> payload(60, 7);  // about an AgentOutputMsg
  long allocations = 0, frees = 0;
  for (int round = 0; round < 20; ++round) {  // the first rounds warm the queue's slots
    for (int k = 0; k < 3; ++k) writer.publish(transport::Channel::kOutput, 1, payload);
    CountingScope counting;
    reader.take(transport::Channel::kOutput, sum);
    counting.stop();
    if (round >= 2) {
      allocations += counting.allocations();
      frees += counting.frees();
    }
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(frees, 0);
  EXPECT_EQ(sum.messages, 60);  // in-process delivery: filed before publish returns
  EXPECT_EQ(sum.bytes, 60 * 60);
}

// The instrument works: every entry point of the C allocator is counted, whoever calls it.
TEST(Allocation, CounterSeesEveryEntryPoint) {
  CountingScope counting;
  void* p = std::malloc(64);
  p = std::realloc(p, 128);
  g_sink = p;
  std::free(p);
  g_sink = p = std::calloc(4, 16);
  std::free(p);
  g_sink = p = std::aligned_alloc(64, 64);
  std::free(p);
  ASSERT_EQ(posix_memalign(&p, 64, 64), 0);
  g_sink = p;
  std::free(p);
  auto* v = new std::vector<double>(100);
  g_sink = v;
  delete v;
  counting.stop();
  EXPECT_EQ(counting.allocations(), 7);
  EXPECT_EQ(counting.frees(), 6);
}

TEST(Allocation, CounterSeesEigenAndKdl) {
  CountingScope counting;
  Eigen::internal::set_is_malloc_allowed(true);  // this test counts them; the next forbids them
  {
    Eigen::VectorXd v(100);
    g_sink = v.data();
  }
  const long eigen = counting.allocations();
  {
    KDL::Jacobian jacobian(3);  // sized inside libkdl, a shared library
    g_sink = jacobian.data.data();
  }
  counting.stop();
  EXPECT_EQ(eigen, 1);
  EXPECT_EQ(counting.allocations(), 2);
  EXPECT_EQ(counting.frees(), 2);
}

// Eigen's check is live, in this file and in the libraries' code: KdlReference::tip_jacobian
// returns a dynamic-size matrix.
TEST(AllocationDeathTest, EigenAllocationIsForbiddenInTheStep) {
  EXPECT_DEATH(
      {
        CountingScope counting;
        Eigen::VectorXd v(100);
        g_sink = v.data();
      },
      "heap allocation is forbidden");
  KdlReference kdl(test::table1_agent1());
  const VecQ q = VecQ::Zero(3);
  EXPECT_DEATH(
      {
        CountingScope counting;
        g_sink = kdl.tip_jacobian(q).data();
      },
      "heap allocation is forbidden");
}

}  // namespace
}  // namespace tasksync
