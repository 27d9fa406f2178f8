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

/// A term's scenario keys (a link's `delay.terms`).
template <class Keys>
void describe(Keys& k, SinusoidTerm& t) {
  k.required("amplitude", t.amplitude);
  k.required("omega", t.omega);
  k.optional("phase", t.phase);
}

/// One point (t, T) of a recorded delay trace.
struct TracePoint {
  double t;      ///< [s]
  double delay;  ///< [s]
};

/// T(t) = offset + sum_k a_k sin(omega_k t + phase_k) [s] (a constant delay has no terms), or a
/// recorded trace replayed with linear interpolation (held constant beyond its ends).
class DelayModel {
 public:
  /// @throws std::invalid_argument if any number is not finite or T(t) can become negative.
  explicit DelayModel(double offset = 0.0, std::vector<SinusoidTerm> terms = {});
  /// @throws std::invalid_argument unless the times increase strictly and every delay is >= 0.
  static DelayModel from_trace(std::vector<TracePoint> trace);

  /// T(t) [s] at receiving time t [s].
  double at(double t) const;
  /// dT/dt at t (a trace: the slope of the segment holding t; 0 beyond its ends).
  double rate(double t) const;
  /// Long-run mean of T [s] (a trace: its time average).
  double mean() const;
  /// Lower and upper bounds of T over all t [s] (sinusoids: offset -/+ sum |a_k|).
  double lower_bound() const;
  double upper_bound() const;
  /// Bound on dT/dt over all t: sum |a_k omega_k| (exact for a single term), or a trace's
  /// steepest segment. Eq. 22 needs < 1.
  double rate_bound() const;

  double offset() const { return offset_; }
  const std::vector<SinusoidTerm>& terms() const { return terms_; }
  const std::vector<TracePoint>& trace() const { return trace_; }

 private:
  double offset_;
  std::vector<SinusoidTerm> terms_;
  std::vector<TracePoint> trace_;
};

}  // namespace tasksync::netem
