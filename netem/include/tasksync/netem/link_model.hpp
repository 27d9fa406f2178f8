#pragma once
// What the network does to each sample on one directed link: its base delay T(t) (delay_model),
// jitter, loss, duplication, reordering and scheduled faults. Every draw is a pure function of
// (seed, step): the fate of a sample does not depend on what else arrived, so virtual-clock runs
// repeat bit for bit and real-time runs see the same modelled network whatever the real one did.

#include <cstdint>
#include <vector>

#include "tasksync/netem/delay_model.hpp"
#include "tasksync/netem/field_error.hpp"

namespace tasksync::netem {

// The `describe` functions declare each type's scenario keys, one per field (the scenario
// loader's block_reader.hpp walks them; docs/netem.md lists them). The ranges are LinkModel's.

/// Extra delay added to each sample on top of T, bounded to [-bound, bound] (Pareto: [0, bound]).
struct JitterModel {
  enum class Kind { kNone, kUniform, kNormal, kPareto };
  Kind kind = Kind::kNone;
  double scale = 0.0;        ///< uniform: half-width; normal: sigma; Pareto: scale x_m [s]
  double shape = 2.0;        ///< Pareto shape alpha (> 0)
  double bound = 0.0;        ///< |jitter| <= bound [s] (> 0 unless kNone)
  double correlation = 0.0;  ///< rho in [0, 1): j_k = rho e_{k-1} + sqrt(1 - rho^2) e_k
};

template <class Keys>
void describe(Keys& k, JitterModel& j) {
  using Kind = JitterModel::Kind;
  k.required("kind", j.kind, {{"uniform", Kind::kUniform}, {"normal", Kind::kNormal}, {"pareto", Kind::kPareto}});
  k.required("scale", j.scale);
  k.optional("shape", j.shape);
  k.required("bound", j.bound);
  k.optional("correlation", j.correlation);
}

/// Loss: independent (Bernoulli) or bursty (two-state Gilbert-Elliott chain, one step a sample).
struct LossModel {
  enum class Kind { kNone, kBernoulli, kGilbertElliott };
  Kind kind = Kind::kNone;
  double probability = 0.0;   ///< Bernoulli: P(lost)
  double good_to_bad = 0.0;   ///< Gilbert-Elliott: P(good -> bad) per sample
  double bad_to_good = 1.0;   ///< P(bad -> good) per sample
  double loss_in_good = 0.0;  ///< P(lost | good)
  double loss_in_bad = 1.0;   ///< P(lost | bad)
};

template <class Keys>
void describe(Keys& k, LossModel& l) {
  using Kind = LossModel::Kind;
  k.required("kind", l.kind, {{"bernoulli", Kind::kBernoulli}, {"gilbert_elliott", Kind::kGilbertElliott}});
  k.required_if(l.kind == Kind::kBernoulli, "probability", l.probability);
  k.required_if(l.kind == Kind::kGilbertElliott, "good_to_bad", l.good_to_bad);
  k.required_if(l.kind == Kind::kGilbertElliott, "bad_to_good", l.bad_to_good);
  k.optional("loss_in_good", l.loss_in_good);
  k.optional("loss_in_bad", l.loss_in_bad);
}

/// netem's reorder: a sample is held back by `delay` with this probability.
struct ReorderModel {
  double probability = 0.0;
  double delay = 0.0;  ///< [s], > 0 when probability > 0 (holding back by nothing reorders nothing)
};

template <class Keys>
void describe(Keys& k, ReorderModel& r) {
  k.required("probability", r.probability);
  k.required("delay", r.delay);
}

/// A scheduled fault over send times [start, end] [s].
struct LinkFault {
  enum class Kind {
    kDown,       ///< partition: every sample sent in the window is lost
    kDelayStep,  ///< `extra_delay` added to T for samples due in the window
  };
  Kind kind = Kind::kDown;
  double start = 0.0, end = 0.0;
  double extra_delay = 0.0;  ///< [s]
};

template <class Keys>
void describe(Keys& k, LinkFault& f) {
  using Kind = LinkFault::Kind;
  k.required("kind", f.kind, {{"down", Kind::kDown}, {"delay_step", Kind::kDelayStep}});
  k.required("start", f.start);
  k.required("end", f.end);
  k.required_if(f.kind == Kind::kDelayStep, "extra_delay", f.extra_delay);
}

struct LinkModelSpec {
  DelayModel delay;
  JitterModel jitter;
  LossModel loss;
  double duplicate_probability = 0.0;  ///< P(a second copy, due with the first)
  ReorderModel reorder;
  std::vector<LinkFault> faults;
  std::uint64_t seed = 1;

  /// True when the link does more than the deterministic delay T(t).
  bool impaired() const;
  /// Bounds on (due - send) over every sample [s]: the virtual clock waits for all samples that
  /// may be due, and histories are sized by the upper bound.
  double min_delay() const;
  double max_delay() const;
};

/// The keys of a link model, written in a link entry or `operator.link`. `delay` has forms of its
/// own and `seed` is derived per direction: the loader reads both.
template <class Keys>
void describe(Keys& k, LinkModelSpec& m) {
  k.custom("delay");
  k.optional("jitter", m.jitter);
  k.optional("loss", m.loss);
  k.optional("duplicate", m.duplicate_probability);
  k.optional("reorder", m.reorder);
  k.optional("faults", m.faults);
  k.custom("seed");
}

/// The fate of one sample.
struct Arrival {
  bool lost = false;
  int copies = 1;     ///< 2 when duplicated
  double due = 0.0;   ///< receive time [s] (the same for both copies)
};

class LinkModel {
 public:
  /// @throws FieldError naming the parameter out of range (probabilities, bounds, fault windows).
  explicit LinkModel(LinkModelSpec spec);

  const LinkModelSpec& spec() const { return spec_; }
  /// The fate of the sample sent at step `step`, time `send_time`. Calls must come in increasing
  /// step order (the Gilbert-Elliott chain is advanced over skipped steps).
  Arrival fate(long step, double send_time);
  /// Base due time: the t with t - T(t) = send_time (unique while dT/dt < 1), plus delay steps.
  double base_due(double send_time) const;

 private:
  double uniform(long step, std::uint64_t stream) const;  ///< in (0, 1)
  double jitter_draw(long step) const;                     ///< e_k, before correlation and bound
  bool gilbert_elliott_lost(long step);

  LinkModelSpec spec_;
  long ge_step_ = -1;
  bool ge_bad_ = false;
};

}  // namespace tasksync::netem
