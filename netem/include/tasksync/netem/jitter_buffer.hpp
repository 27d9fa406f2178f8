#pragma once
// The jitter buffer, between the shim and the controller: delivers r_j(t - T^(t)), the newest
// playable sample by send time, and never goes back in send time. Options trade added latency for
// smoothness (docs/netem.md):
// - a playout delay: samples play at the horizon t - P(t), held until then. Fixed, P = D. Adaptive,
//   P follows (largest delay seen over the last `window`) + D with |dP/dt| <= max_rate < 1, so
//   every sample has arrived before it plays and T^ = P satisfies eq. 22 even when the raw
//   delay does not;
// - linear interpolation between the two samples around the horizon removes the steps of
//   sample-and-hold;
// - a cap on age turns a stale value into a gap.

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <limits>
#include <vector>

#include "tasksync/netem/field_error.hpp"

namespace tasksync::netem {

struct JitterBufferOptions {
  double playout_delay = 0.0;  ///< D [s]; 0 (not adaptive): play each sample as soon as it is released
  bool adaptive = false;       ///< P = recent largest delay + D, rate-limited
  double window = 1.0;         ///< adaptive: how far back the largest delay is taken [s]
  double max_rate = 0.5;       ///< adaptive: |dP/dt| bound (< 1 for eq. 22)
  double max_age = std::numeric_limits<double>::infinity();  ///< older than this is a gap [s]
  bool interpolate = false;    ///< interpolate at t - D (needs D > 0)
  /// No buffer at all: play whatever arrived last, even if older than what played before (the
  /// naive receiver, for comparison: reordering then makes T^ jump and violate eq. 22).
  bool arrival_order = false;
};

/// The keys of a link's `buffer` block, one per field.
template <class Keys>
void describe(Keys& k, JitterBufferOptions& b) {
  k.optional("playout_delay", b.playout_delay);
  k.optional("adaptive", b.adaptive);
  k.optional("window", b.window);
  k.optional("max_rate", b.max_rate);
  k.optional("max_age", b.max_age);
  k.optional("interpolate", b.interpolate);
  k.optional("arrival_order", b.arrival_order);
}

/// The options' ranges, and the combinations that cannot play. @throws FieldError naming the field.
void check(const JitterBufferOptions& options);

template <typename Value>
class JitterBuffer {
 public:
  enum class Push { kAccepted, kDuplicate, kLate };

  /// @param capacity samples kept (sorted by send time), and delays remembered for the adaptive
  /// window; the oldest go first when full.
  JitterBuffer(JitterBufferOptions options, std::size_t capacity)
      : options_(options), recent_(capacity) {
    check(options_);
    assert(capacity >= 2);
    samples_.reserve(capacity);
  }

  const JitterBufferOptions& options() const { return options_; }

  /// Files a sample released at `now` in send order. Late: not newer than what already played.
  Push push(long step, double send_time, const Value& value, double now) {
    remember_delay(now, now - send_time);
    if (options_.arrival_order) {
      if (samples_.size() > begin_ && samples_.back().step == step) return Push::kDuplicate;
      samples_.clear();
      begin_ = 0;
      samples_.push_back({step, send_time, value});
      return Push::kAccepted;
    }
    if (played_ && step <= played_step_) return step == played_step_ ? Push::kDuplicate : Push::kLate;
    auto at = position_of(step);
    if (at != samples_.end() && at->step == step) return Push::kDuplicate;
    if (samples_.size() == samples_.capacity()) {
      if (begin_ > 0) {  // reclaim the played prefix
        samples_.erase(samples_.begin(), first());
        begin_ = 0;
      } else if (at == first()) {
        return Push::kLate;  // older than everything kept
      } else {
        samples_.erase(samples_.begin());  // drop the oldest
      }
      at = position_of(step);
    }
    samples_.insert(at, {step, send_time, value});
    return Push::kAccepted;
  }

  /// The value to use at `now` and its effective delay T^ = now - (time it stands for).
  /// @return false when nothing is playable yet, or the newest playable is older than max_age.
  bool read(double now, Value& out, double& effective_delay) {
    const double horizon = now - playout(now);
    // Newest sample sent at or before the horizon.
    auto after = std::upper_bound(first(), samples_.end(), horizon,
                                  [](double t, const Entry& e) { return t < e.send_time; });
    if (after == first()) {
      ++gaps_;
      return false;
    }
    const Entry& base = *(after - 1);
    if (options_.interpolate && after != samples_.end()) {
      const double w = (horizon - base.send_time) / (after->send_time - base.send_time);
      out = base.value + (after->value - base.value) * w;
      effective_delay = now - horizon;
    } else {
      out = base.value;
      effective_delay = now - base.send_time;
    }
    if (effective_delay > options_.max_age) {
      ++gaps_;
      return false;
    }
    // Played: what lies before `base` is never needed again (base stays, for interpolation).
    played_ = true;
    played_step_ = base.step;
    begin_ = static_cast<std::size_t>((after - 1) - samples_.begin());
    return true;
  }

  long gaps() const { return gaps_; }
  std::size_t samples_held() const { return samples_.size() - begin_; }
  /// The playout delay P in force [s].
  double playout_delay() const { return adaptive_playout_; }

 private:
  struct Entry {
    long step;
    double send_time;
    Value value;
  };
  /// Kept samples are samples_[begin_..): the played prefix is skipped, not shifted, until the
  /// room is needed.
  typename std::vector<Entry>::iterator first() { return samples_.begin() + static_cast<std::ptrdiff_t>(begin_); }
  typename std::vector<Entry>::iterator position_of(long step) {
    return std::lower_bound(first(), samples_.end(), step, [](const Entry& e, long s) { return e.step < s; });
  }
  /// Sliding-window maximum of the release delays (a monotonic ring: delays decrease from front).
  void remember_delay(double now, double delay) {
    if (!options_.adaptive) return;
    while (recent_size_ > 0 && recent(recent_size_ - 1).delay <= delay) --recent_size_;
    if (recent_size_ == recent_.size()) pop_recent();
    recent_[(recent_head_ + recent_size_++) % recent_.size()] = {now, delay};
  }
  void pop_recent() {
    recent_head_ = (recent_head_ + 1) % recent_.size();
    --recent_size_;
  }
  struct Delay {
    double time, delay;
  };
  const Delay& recent(std::size_t i) const { return recent_[(recent_head_ + i) % recent_.size()]; }

  /// P(now): D, or the rate-limited adaptive target.
  double playout(double now) {
    if (options_.arrival_order) return 0.0;
    if (!options_.adaptive) return options_.playout_delay;
    while (recent_size_ > 1 && recent(0).time < now - options_.window) pop_recent();
    if (recent_size_ == 0 && !has_playout_) return options_.playout_delay;  // nothing seen yet
    const double target = (recent_size_ > 0 ? recent(0).delay : 0.0) + options_.playout_delay;
    if (!has_playout_) {
      adaptive_playout_ = target;
      has_playout_ = true;
    } else if (now > last_playout_time_) {
      const double step = options_.max_rate * (now - last_playout_time_);
      adaptive_playout_ += std::clamp(target - adaptive_playout_, -step, step);
    }
    last_playout_time_ = now;
    return adaptive_playout_;
  }

  JitterBufferOptions options_;
  std::vector<Entry> samples_;
  std::size_t begin_ = 0;
  std::vector<Delay> recent_;
  std::size_t recent_head_ = 0, recent_size_ = 0;
  bool has_playout_ = false;
  double adaptive_playout_ = 0.0, last_playout_time_ = 0.0;
  bool played_ = false;
  long played_step_ = -1;
  long gaps_ = 0;
};

}  // namespace tasksync::netem
