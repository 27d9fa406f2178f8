#pragma once
// Streaming statistics of measured delays in fixed memory (STYLE 8): count, mean, min, max and
// quantiles from a log-spaced histogram. Every accessor returns NaN while empty. And the largest
// rate of change of a delay, dT^/dt, which eq. 22 asks to stay below 1.

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

namespace tasksync::netem {

class DelayStatistics {
 public:
  /// Histogram range [kMin, kMax) seconds, kBinsPerDecade bins per decade: quantiles carry a
  /// relative error below 10^(1/kBinsPerDecade) - 1 (about 2.9 %), and are clamped to [min, max].
  static constexpr double kMin = 1e-6;
  static constexpr double kMax = 1e3;
  static constexpr int kBinsPerDecade = 80;
  static constexpr int kBins = 9 * kBinsPerDecade;

  /// Adds one delay [s]; values below kMin (or negative) count in the first bin, above kMax in
  /// the last.
  void add(double delay);

  std::uint64_t count() const { return count_; }
  double mean() const;
  double min() const;
  double max() const;
  /// Quantile p in [0, 1] [s].
  double quantile(double p) const;

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double mean_ = 0.0;
  double min_ = 0.0;
  double max_ = 0.0;
};

/// Largest rate of change between consecutive samples of a quantity over time, e.g. dT^/dt of
/// the effective delay T^ between the control steps that read something.
class MaxRate {
 public:
  /// The value at time t [s]; times must increase (a repeated time is skipped).
  void add(double t, double value) {
    if (has_last_ && t > last_t_) max_ = std::max(max_, (value - last_value_) / (t - last_t_));
    has_last_ = true;
    last_t_ = t;
    last_value_ = value;
  }
  /// -inf before two samples.
  double max() const { return max_; }

 private:
  bool has_last_ = false;
  double last_t_ = 0.0, last_value_ = 0.0;
  double max_ = -std::numeric_limits<double>::infinity();
};

}  // namespace tasksync::netem
