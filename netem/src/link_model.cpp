#include "tasksync/netem/link_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace tasksync::netem {
namespace {

// Independent random streams per purpose.
enum Stream : std::uint64_t { kLoss = 1, kJitterA, kJitterB, kDuplicate, kReorder, kGeTransition };

/// SplitMix64: a counter-based generator, so draw k needs no state but k.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

void expect_probability(double p, const char* field) {
  if (!(p >= 0.0 && p <= 1.0)) throw FieldError(field, "expected a probability in [0, 1]");
}

void expect_positive(double value, const char* field) {
  if (!(value > 0.0)) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", value);
    throw FieldError(field, std::string("expected a positive number, got ") + got);
  }
}

}  // namespace

bool LinkModelSpec::impaired() const {
  return jitter.kind != JitterModel::Kind::kNone || loss.kind != LossModel::Kind::kNone ||
         duplicate_probability > 0.0 || reorder.probability > 0.0 || !faults.empty();
}

double LinkModelSpec::min_delay() const {
  const double jitter_low = jitter.kind == JitterModel::Kind::kNone || jitter.kind == JitterModel::Kind::kPareto
                                ? 0.0
                                : jitter.bound;
  return std::max(0.0, delay.lower_bound() - jitter_low);
}

double LinkModelSpec::max_delay() const {
  double steps = 0.0;
  for (const LinkFault& f : faults) steps += f.kind == LinkFault::Kind::kDelayStep ? std::max(0.0, f.extra_delay) : 0.0;
  const double jitter_high = jitter.kind == JitterModel::Kind::kNone ? 0.0 : jitter.bound;
  return delay.upper_bound() + steps + jitter_high + (reorder.probability > 0.0 ? reorder.delay : 0.0);
}

LinkModel::LinkModel(LinkModelSpec spec) : spec_(std::move(spec)) {
  const JitterModel& j = spec_.jitter;
  if (j.kind != JitterModel::Kind::kNone) {
    expect_positive(j.scale, "jitter.scale");
    expect_positive(j.shape, "jitter.shape");
    expect_positive(j.bound, "jitter.bound");
    if (!(j.correlation >= 0.0 && j.correlation < 1.0)) throw FieldError("jitter.correlation", "expected a value in [0, 1)");
  }
  const LossModel& l = spec_.loss;
  expect_probability(l.probability, "loss.probability");
  expect_probability(l.good_to_bad, "loss.good_to_bad");
  expect_probability(l.bad_to_good, "loss.bad_to_good");
  expect_probability(l.loss_in_good, "loss.loss_in_good");
  expect_probability(l.loss_in_bad, "loss.loss_in_bad");
  expect_probability(spec_.duplicate_probability, "duplicate");
  expect_probability(spec_.reorder.probability, "reorder.probability");
  if (spec_.reorder.probability > 0.0) expect_positive(spec_.reorder.delay, "reorder.delay");
  if (!(spec_.reorder.delay >= 0.0)) throw FieldError("reorder.delay", "expected a delay >= 0");
  for (std::size_t i = 0; i < spec_.faults.size(); ++i) {
    const LinkFault& f = spec_.faults[i];
    const std::string at = "faults[" + std::to_string(i) + "].";
    if (!(f.end >= f.start)) throw FieldError(at + "end", "expected end >= start");
    if (f.kind == LinkFault::Kind::kDelayStep && !(f.extra_delay >= 0.0)) {
      throw FieldError(at + "extra_delay", "expected a delay >= 0");
    }
  }
}

double LinkModel::uniform(long step, std::uint64_t stream) const {
  const std::uint64_t bits = splitmix64(spec_.seed ^ splitmix64(static_cast<std::uint64_t>(step) * 8 + stream));
  return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53;  // (0, 1)
}

double LinkModel::jitter_draw(long step) const {
  const JitterModel& j = spec_.jitter;
  const double u = uniform(step, kJitterA);
  switch (j.kind) {
    case JitterModel::Kind::kNone: return 0.0;
    case JitterModel::Kind::kUniform: return j.scale * (2.0 * u - 1.0);
    case JitterModel::Kind::kNormal:  // Box-Muller
      return j.scale * std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * uniform(step, kJitterB));
    case JitterModel::Kind::kPareto:  // excess over x_m of a Pareto(x_m, alpha) variate
      return j.scale * (std::pow(u, -1.0 / j.shape) - 1.0);
  }
  return 0.0;
}

bool LinkModel::gilbert_elliott_lost(long step) {
  const LossModel& l = spec_.loss;
  for (long k = ge_step_ + 1; k <= step; ++k) {  // advance the chain over every step up to this one
    const double u = uniform(k, kGeTransition);
    ge_bad_ = ge_bad_ ? !(u < l.bad_to_good) : u < l.good_to_bad;
  }
  ge_step_ = std::max(ge_step_, step);
  return uniform(step, kLoss) < (ge_bad_ ? l.loss_in_bad : l.loss_in_good);
}

double LinkModel::base_due(double send_time) const {
  // Solve f(t) = t - T(t) - steps(t) - s = 0 by Newton's method (f' = 1 - dT/dt > 0 while
  // eq. 22 holds); delay steps are piecewise constant, so a step edge may need a few extra rounds.
  auto extra_at = [this](double t) {
    double extra = 0.0;
    for (const LinkFault& f : spec_.faults) {
      if (f.kind == LinkFault::Kind::kDelayStep && t >= f.start && t <= f.end) extra += f.extra_delay;
    }
    return extra;
  };
  double t = send_time + spec_.delay.at(send_time) + extra_at(send_time);
  for (int k = 0; k < 50; ++k) {
    const double residual = t - spec_.delay.at(t) - extra_at(t) - send_time;
    if (std::abs(residual) < 1e-12) break;
    const double slope = 1.0 - spec_.delay.rate(t);
    t -= slope > 0.05 ? residual / slope : residual;  // fixed-point step where Newton is unsafe
  }
  return t;
}

Arrival LinkModel::fate(long step, double send_time) {
  Arrival a;
  for (const LinkFault& f : spec_.faults) {
    if (f.kind == LinkFault::Kind::kDown && send_time >= f.start && send_time <= f.end) a.lost = true;
  }
  switch (spec_.loss.kind) {
    case LossModel::Kind::kNone: break;
    case LossModel::Kind::kBernoulli: a.lost = a.lost || uniform(step, kLoss) < spec_.loss.probability; break;
    case LossModel::Kind::kGilbertElliott: a.lost = gilbert_elliott_lost(step) || a.lost; break;
  }
  double jitter = 0.0;
  const JitterModel& j = spec_.jitter;
  if (j.kind != JitterModel::Kind::kNone) {
    const double rho = j.correlation;
    jitter = jitter_draw(step);
    if (rho > 0.0) jitter = rho * (step > 0 ? jitter_draw(step - 1) : 0.0) + std::sqrt(1.0 - rho * rho) * jitter;
    jitter = std::clamp(jitter, j.kind == JitterModel::Kind::kPareto ? 0.0 : -j.bound, j.bound);
  }
  a.due = std::max(send_time, base_due(send_time) + jitter);  // never before it was sent
  if (uniform(step, kReorder) < spec_.reorder.probability) a.due += spec_.reorder.delay;
  if (uniform(step, kDuplicate) < spec_.duplicate_probability) a.copies = 2;
  return a;
}

}  // namespace tasksync::netem
