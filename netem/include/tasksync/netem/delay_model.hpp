#pragma once
// Time-varying link delay T(t) as the paper defines it (Section IV): at receiving time t, the
// receiver uses the sample sent at t - T(t).

#include <vector>

namespace tasksync::netem {

/// One term a sin(omega t + phase) of a delay profile.
struct SinusoidTerm {
  double amplitude;   ///< a [s]
  double omega;       ///< angular frequency [rad/s]
  double phase = 0.0; ///< [rad]
};

/// T(t) = offset + sum_k a_k sin(omega_k t + phase_k) [s]; a constant delay has no terms.
class DelayModel {
 public:
  /// @throws std::invalid_argument if any number is not finite or T(t) can become negative.
  explicit DelayModel(double offset = 0.0, std::vector<SinusoidTerm> terms = {});

  /// T(t) [s] at receiving time t [s].
  double at(double t) const;
  /// Long-run mean of T [s].
  double mean() const { return offset_; }
  /// Lower and upper bounds of T over all t [s] (offset -/+ sum |a_k|).
  double lower_bound() const;
  double upper_bound() const;
  /// Bound on dT/dt over all t: sum |a_k omega_k| (exact for a single term). Eq. 22 needs < 1.
  double rate_bound() const;

  double offset() const { return offset_; }
  const std::vector<SinusoidTerm>& terms() const { return terms_; }

 private:
  double offset_;
  std::vector<SinusoidTerm> terms_;
};

}  // namespace tasksync::netem
