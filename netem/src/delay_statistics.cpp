#include "tasksync/netem/delay_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tasksync::netem {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int bin_of(double delay) {
  if (!(delay > DelayStatistics::kMin)) return 0;
  const int bin = static_cast<int>(std::floor(std::log10(delay / DelayStatistics::kMin) *
                                              DelayStatistics::kBinsPerDecade));
  return std::clamp(bin, 0, DelayStatistics::kBins - 1);
}

double bin_lower_edge(double bin) {
  return DelayStatistics::kMin * std::pow(10.0, bin / DelayStatistics::kBinsPerDecade);
}
}  // namespace

void DelayStatistics::add(double delay) {
  ++bins_[bin_of(delay)];
  ++count_;
  mean_ += (delay - mean_) / static_cast<double>(count_);  // Welford's running mean
  min_ = count_ == 1 ? delay : std::min(min_, delay);
  max_ = count_ == 1 ? delay : std::max(max_, delay);
}

double DelayStatistics::mean() const { return count_ ? mean_ : kNaN; }
double DelayStatistics::min() const { return count_ ? min_ : kNaN; }
double DelayStatistics::max() const { return count_ ? max_ : kNaN; }

double DelayStatistics::quantile(double p) const {
  if (count_ == 0) return kNaN;
  const double target = std::clamp(p, 0.0, 1.0) * static_cast<double>(count_);
  double cumulative = 0.0;
  for (int b = 0; b < kBins; ++b) {
    if (bins_[b] == 0) continue;
    const double next = cumulative + static_cast<double>(bins_[b]);
    if (next >= target) {
      // Interpolate within the bin on the log scale.
      const double fraction = (target - cumulative) / static_cast<double>(bins_[b]);
      return std::clamp(bin_lower_edge(b + fraction), min_, max_);
    }
    cumulative = next;
  }
  return max_;
}

}  // namespace tasksync::netem
