#pragma once
// A scenario: agents (plants, initial state, gains, sub-tasks), graph with per-link delay models,
// sync law, trajectory and timing. Loaded from YAML, validated whole at load (STYLE 4).
// Every key, unit and default is listed in docs/scenarios.md.

#include <string>
#include <vector>

#include "tasksync/control/graph.hpp"
#include "tasksync/control/sync_law.hpp"
#include "tasksync/control/task_space_controller.hpp"
#include <optional>

#include "tasksync/netem/jitter_buffer.hpp"
#include "tasksync/netem/link_model.hpp"
#include "tasksync/scenario/failure_policy.hpp"
#include "tasksync/scenario/operator_spec.hpp"
#include "tasksync/scenario/plant_spec.hpp"

namespace tasksync {

/// The most incoming links an agent takes: the runtime's per-link arrays (AgentNode, the
/// telemetry) are sized by it, and the loader refuses a graph that needs more.
inline constexpr int kMaxIncomingLinks = 16;
/// The most control steps a run may have (duration / dt): 11.6 days at 1 kHz; beyond it the count
/// no longer fits the step counters' arithmetic with room to spare, and a duration is a typo.
inline constexpr long kMaxSteps = 1'000'000'000;
/// The most points of Xd the reach check tests per agent: every 10 ms over 20 s of path, spread
/// more thinly over a longer non-repeating one, so that a long run costs `check` no more.
inline constexpr long kMaxReachSamples = 2000;
/// The longest scenario `name`: it names the default output directory, runs/<name>.
inline constexpr std::size_t kMaxNameLength = 128;
/// The most RK4 steps per control step (integrator.substeps): 1 is the paper's; past this the
/// control step is no longer the time scale that matters.
inline constexpr int kMaxSubsteps = 1000;
/// The most control steps a link's history spans (its longest delay, plus the jitter buffer's
/// playout and adaptive window): every step of it is held in memory, about 40 bytes a step, so
/// 40 MB a link; 1000 s at 1 kHz, against the paper's 0.5 s.
inline constexpr long kMaxLinkHistorySteps = 1'000'000;

struct AgentSpec {
  int id = 0;                      ///< user-facing id (the paper's agent number)
  PlantSpec plant;
  VecQ q0, qdot0;                  ///< initial joints [rad], rates [rad/s]
  ControllerGains gains;
  VecP theta_hat0;                 ///< Theta_hat(0)
};

struct LinkSpec {
  int from = 0;  ///< sender, 0-based agent index
  int to = 0;    ///< receiver, 0-based agent index
  netem::LinkModelSpec model;  ///< delay T(t) and any impairments
  /// Receive path. Without a jitter buffer (the paper's delay operator): r_j(t - T(t)) by linear
  /// interpolation of the sender's samples, for deterministic delays. With one: the shim releases
  /// each sample when the link model makes it due, and the buffer plays what has arrived.
  std::optional<netem::JitterBufferOptions> buffer;
  double d = 1.0;  ///< d_ji of eq. 24-25
  const netem::DelayModel& delay() const { return model.delay; }
  /// How far back a receiver's step reads the sender's samples at most [s]: the longest delay,
  /// plus the jitter buffer's playout and, when adaptive, the window it remembers.
  double history_span() const;
};

/// A link entry's keys: its ends (agent ids: `between` both ways, or `from` and `to`) and its
/// settings, which `topology.link_defaults` sets for every generated link alike.
template <class Keys>
void describe_link_settings(Keys& k, LinkSpec& l) {
  describe(k, l.model);
  k.optional("buffer", l.buffer);
  k.optional("d", l.d);
}

template <class Keys>
void describe(Keys& k, LinkSpec& l) {
  k.custom("between");
  k.custom("from");
  k.custom("to");
  describe_link_settings(k, l);
}

struct Scenario {
  std::string file;
  /// The scenario after every `extends` and `--set`, in canonical form (canonical_yaml), and its
  /// SHA-256: what every output names as the scenario that produced it (docs/provenance.md).
  std::string resolved_yaml;
  std::string scenario_sha256;
  std::string name;
  std::string description;
  double duration = 0.0;   ///< [s]
  double dt = 0.001;       ///< control step [s]
  int substeps = 1;        ///< RK4 steps per control step
  SinusoidTrajectory trajectory;
  std::vector<AgentSpec> agents;
  std::vector<LinkSpec> links;
  SyncLaw law = SyncLaw::kNone;
  double ks = 0.0;
  double sync_d = 1.0;          ///< sync.d: the d_ji of every link that sets none
  double sample_period = 0.01;  ///< timeseries.csv row spacing [s]
  std::uint64_t seed = 1;       ///< seeds every link model (each link draws its own stream)
  /// Received r_j and X_j components beyond +-this are dropped as invalid (docs/reliability.md).
  double wire_max_abs_value = 1e3;
  /// DDS Security material (deploy/security/generate.sh, docs/security.md) for `run`, `agent`
  /// and `coordinator`; empty: plain DDS. Relative paths in the file are from its directory.
  std::string security_dir;
  /// `ros2: {mirror: true}` (or `--ros2`): every agent also publishes its outputs as ROS 2 sees a
  /// topic (docs/ros2.md).
  bool ros2_mirror = false;
  /// What an agent does when a neighbour falls silent (docs/reliability.md).
  FailurePolicy failure;
  /// A human operator driving one agent (docs/operator.md); disabled unless `operator` is set.
  OperatorSpec operator_spec;
  std::vector<std::string> warnings;  ///< accepted but questionable choices (printed by `check`)

  /// Control steps after t = 0: t_k = k dt for k = 0..steps().
  long steps() const;
  /// Control steps between timeseries rows.
  long sample_every() const;
  CommunicationGraph graph() const;
  /// The agents' ids in scenario order.
  std::vector<int> agent_ids() const;
};

/// The top-level keys, in the order unknown-key messages list them; the blocks marked custom have
/// forms of their own (scenario.cpp reads them), the others are read into their fields.
template <class Keys>
void describe(Keys& k, Scenario& s) {
  k.required("name", s.name);
  k.optional("description", s.description);
  k.required("duration", s.duration);
  k.optional("dt", s.dt);
  k.optional_block("integrator", [&](auto& integrator) { integrator.required("substeps", s.substeps); });
  k.custom("trajectory");
  k.custom("controller");
  k.block("sync", [&](auto& sync) {
    sync.required("law", s.law, {{"none", SyncLaw::kNone}, {"eq17", SyncLaw::kOutput}, {"eq25", SyncLaw::kDelayCompensated}});
    sync.required_if(s.law != SyncLaw::kNone, "Ks", s.ks);
    sync.optional("d", s.sync_d);
  });
  k.custom("fleet");
  k.custom("agents");
  k.custom("topology");
  k.custom("links");
  k.optional_block("output", [&](auto& output) { output.required("sample_period", s.sample_period); });
  k.optional("seed", s.seed);
  k.optional_block("wire", [&](auto& wire) { wire.required("max_abs_value", s.wire_max_abs_value); });
  k.custom("security");
  k.optional("failure", s.failure);
  k.custom("operator");
  k.optional_block("ros2", [&](auto& ros2) { ros2.required("mirror", s.ros2_mirror); });
}

/// "none", "eq17" or "eq25".
std::string to_string(SyncLaw law);

/// Loads and validates a scenario; `overrides` are `key.path=value` strings applied first.
/// @throws ConfigError naming the file, the field and what was expected.
Scenario load_scenario(const std::string& file, const std::vector<std::string>& overrides = {});

}  // namespace tasksync
