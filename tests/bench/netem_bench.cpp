// Micro-benchmarks of the receive side of an impaired link (docs/performance.md, "Receive path"):
// one sample through the netem shim and the jitter buffer, and the AgentNode receive +
// finish_step path over an ideal against a buffered link. The setting is the paper-like one of
// deploy/scenarios/paper-sim-delay25-jitter.yaml (link 1 -> 2: T = 0.6 + 0.5 sin(0.5 t), normal
// jitter sigma 20 ms bounded to 60 ms, 5 % Bernoulli loss, adaptive playout D = 10 ms with
// interpolation), one sample per 1 ms of simulated time. deploy/bench.sh runs them.
//
// This binary replaces the global operator new with a counting one, so every benchmark reports
// `allocs_per_sample`: heap allocations in the timed loop per iteration (steady state). It is a
// separate target from tasksync_bench so the counter does not touch those timings.

#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>

#include "tasksync/netem/jitter_buffer.hpp"
#include "tasksync/netem/link_model.hpp"
#include "tasksync/netem/shim.hpp"
#include "tasksync/plant/types.hpp"
#include "tasksync/runtime/agent_node.hpp"
#include "tasksync/scenario/scenario.hpp"

// ---- allocation counter (global, this binary only) -------------------------------------------
// GCC cannot see that these news and deletes belong together (they are both malloc/free).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return ::operator new(size, align); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace tasksync {
namespace {

long allocations() { return g_allocations.load(std::memory_order_relaxed); }

const Scenario& load(const char* name) {
  const char* dir = std::getenv("TASKSYNC_SCENARIOS");
  static const std::string base = dir ? dir : TASKSYNC_SCENARIO_DIR;
  return *new Scenario(load_scenario(base + "/" + name));  // kept for the whole run
}
const Scenario& jitter_scenario() {
  static const Scenario& s = load("paper-sim-delay25-jitter.yaml");
  return s;
}
const Scenario& ideal_scenario() {
  static const Scenario& s = load("paper-sim-delay25.yaml");
  return s;
}

/// The scenario's link from agent id `from` to agent id `to`.
const LinkSpec& link_between(const Scenario& s, int from, int to) {
  for (const LinkSpec& l : s.links) {
    if (s.agents[l.from].id == from && s.agents[l.to].id == to) return l;
  }
  throw std::invalid_argument(s.file + ": no link " + std::to_string(from) + " -> " + std::to_string(to));
}

/// A smooth r_j(t) standing in for a neighbour's output.
void neighbour_r(double t, VecX& r) {
  r.resize(2);
  r << 0.01 * std::sin(t), -0.02 * std::cos(0.7 * t);
}

/// Shim + jitter buffer of link 1 -> 2 as AgentNode builds them (same capacities).
struct Receiver {
  explicit Receiver(const Scenario& s, const LinkSpec& link)
      : model(link.model),
        shim(2 * StepBounds(s, Pacing::kLockStep, link.to).history_capacity(link)),
        buffer(*link.buffer, StepBounds(s, Pacing::kLockStep, link.to).history_capacity(link)) {}
  netem::LinkModel model;
  netem::Shim<VecX> shim;
  netem::JitterBuffer<VecX> buffer;
  long released = 0, played = 0, lost = 0;

  /// One 1 ms step: the sample sent at t_k, then release + push + read at t_k.
  void step(long k, double dt, const VecX& r, VecX& out) {
    const double t = k * dt;
    const netem::Arrival arrival = model.fate(k, t);
    if (!arrival.lost) {
      for (int copy = 0; copy < arrival.copies; ++copy) shim.hold(k, t, arrival.due, r);
    } else {
      ++lost;
    }
    released += shim.release(t, [&](const netem::TimedSample<VecX>& s) {
      buffer.push(s.step, s.send_time, s.value, t);
    });
    double effective = 0.0;
    played += buffer.read(t, out, effective) ? 1 : 0;
    benchmark::DoNotOptimize(effective);
  }
};

/// One sample through LinkModel::fate + Shim::hold + Shim::release + JitterBuffer::push +
/// JitterBuffer::read, 1 ms of simulated time per iteration, after 30 s of warm-up (the shim
/// then holds ~T/1 ms samples, the buffer the playout backlog). The delay profile has a period
/// of 4 pi s, so the timed loop (seconds of wall time, 10^6+ iterations) averages over it.
void BM_ShimJitterSample(benchmark::State& bench) {
  const Scenario& s = jitter_scenario();
  const long setup0 = allocations();
  Receiver rx(s, link_between(s, 1, 2));
  bench.counters["allocs_in_setup"] = static_cast<double>(allocations() - setup0);  // counter is live
  VecX r(2), out(2);
  const long warmup = static_cast<long>(30.0 / s.dt);
  long k = 0;
  for (; k < warmup; ++k) {
    neighbour_r(k * s.dt, r);
    rx.step(k, s.dt, r, out);
  }
  const long released0 = rx.released, played0 = rx.played, lost0 = rx.lost;
  const long allocs0 = allocations();
  for (auto _ : bench) {
    neighbour_r(k * s.dt, r);
    rx.step(k, s.dt, r, out);
    benchmark::DoNotOptimize(out.data());
    ++k;
  }
  const long allocs = allocations() - allocs0;
  const double n = static_cast<double>(bench.iterations());
  bench.counters["allocs_per_sample"] = static_cast<double>(allocs) / n;
  bench.counters["released_per_sample"] = (rx.released - released0) / n;
  bench.counters["played_per_step"] = (rx.played - played0) / n;
  bench.counters["lost_fraction"] = (rx.lost - lost0) / n;
  bench.counters["shim_held"] = static_cast<double>(rx.shim.held());
  bench.counters["buffer_held"] = static_cast<double>(rx.buffer.samples_held());
}
BENCHMARK(BM_ShimJitterSample);

/// The parts alone, same steady state: LinkModel::fate (jitter + loss draws, base due time).
void BM_LinkModelFate(benchmark::State& bench) {
  const Scenario& s = jitter_scenario();
  netem::LinkModel model(link_between(s, 1, 2).model);
  long k = static_cast<long>(30.0 / s.dt);
  const long allocs0 = allocations();
  for (auto _ : bench) {
    benchmark::DoNotOptimize(model.fate(k, k * s.dt));
    ++k;
  }
  bench.counters["allocs_per_sample"] =
      static_cast<double>(allocations() - allocs0) / static_cast<double>(bench.iterations());
}
BENCHMARK(BM_LinkModelFate);

/// LinkModel::base_due alone: the fixed-point solve of t - T(t) = send time. `iterations` counts
/// the evaluations of T that the same loop (t <- s + T(t) until |change| < 1e-12) takes.
void BM_LinkModelBaseDue(benchmark::State& bench) {
  const Scenario& s = jitter_scenario();
  const netem::LinkModel model(link_between(s, 1, 2).model);
  const netem::DelayModel& delay = model.spec().delay;
  long k = static_cast<long>(30.0 / s.dt), evaluations = 0;
  for (auto _ : bench) {
    const double send = k * s.dt;
    benchmark::DoNotOptimize(model.base_due(send));
    ++k;
  }
  const long n = 20000;  // untimed: the average number of T(t) evaluations over 20 s of sends
  for (long i = 0; i < n; ++i) {
    const double send = i * s.dt;
    double t = send + delay.at(send);
    ++evaluations;
    for (int it = 0; it < 50; ++it) {
      const double next = send + delay.at(t);
      ++evaluations;
      if (std::abs(next - t) < 1e-12) break;
      t = next;
    }
  }
  bench.counters["T_evaluations"] = static_cast<double>(evaluations) / n;
}
BENCHMARK(BM_LinkModelBaseDue);

/// AgentNode receive (two neighbours' samples) + finish_step of agent 2 (2 links), and
/// begin_step before it, over the ideal links of paper-sim-delay25.yaml (arg 0) or the buffered
/// links of paper-sim-delay25-jitter.yaml (arg 1). Everything but the receive path is the same
/// controller and plant step, so the difference of the two is the cost of the shim and the
/// jitter buffer on two links. The node is rebuilt (untimed) every 20 s of simulated time, as in
/// BM_AgentStep, so it stays on the paper's trajectory.
void BM_NodeReceiveFinish(benchmark::State& bench) {
  const Scenario& s = bench.range(0) ? jitter_scenario() : ideal_scenario();
  int index = -1;
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    if (s.agents[i].id == 2) index = static_cast<int>(i);
  }
  const long steps_per_run = s.steps();
  auto node = std::make_unique<AgentNode>(s, index, Pacing::kLockStep);
  OutputSample own, from1, from3;
  from1.sender = 1;
  from3.sender = 3;
  from1.x = from3.x = VecX::Zero(2);
  StepTelemetry telemetry;
  long k = 0, untimed_allocs = 0;
  const long allocs0 = allocations();
  for (auto _ : bench) {
    if (k == steps_per_run) {
      bench.PauseTiming();
      const long a = allocations();
      node = std::make_unique<AgentNode>(s, index, Pacing::kLockStep);
      k = 0;
      untimed_allocs += allocations() - a;
      bench.ResumeTiming();
    }
    const double t = k * s.dt;
    if (node->begin_step(k, own) != StepStatus::kOk) {
      bench.SkipWithError("the controller left its valid range");
      break;
    }
    from1.step = from3.step = k;
    from1.send_time = from3.send_time = t;
    neighbour_r(t, from1.r);
    neighbour_r(t + 0.5, from3.r);
    node->receive(node->slot_of(1), from1);
    node->receive(node->slot_of(3), from3);
    node->finish_step(k, false, telemetry);
    benchmark::DoNotOptimize(telemetry.tau.data());
    ++k;
  }
  bench.counters["allocs_per_sample"] =
      static_cast<double>(allocations() - allocs0 - untimed_allocs) / static_cast<double>(bench.iterations());
}
BENCHMARK(BM_NodeReceiveFinish)->ArgName("buffered")->Arg(0)->Arg(1);

}  // namespace
}  // namespace tasksync

BENCHMARK_MAIN();
