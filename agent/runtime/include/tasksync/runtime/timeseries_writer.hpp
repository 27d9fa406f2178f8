#pragma once
// timeseries.csv: one row per agent per sample (DESIGN.md contract). Columns:
//   t, agent, x0..x{m-1}, xd0..xd{m-1}, q0..q{n-1}, tracking_error,
//   det_jjt, r0..r{m-1}, jt_tau0..jt_tau{n-1}, theta_hat0..theta_hat{p-1}
// with n and p the largest over the agents; entries an agent lacks are left empty.

#include <cstdio>
#include <string>

#include "tasksync/plant/types.hpp"

namespace tasksync {

struct TimeseriesRow {
  double t;
  int agent;
  const VecX& x;
  const VecX& xd;
  const VecQ& q;
  double det_jjt;
  const VecX& r;
  const VecQ& jt_tau;
  const VecP& theta_hat;
};

class TimeseriesWriter {
 public:
  /// @throws std::runtime_error when the file cannot be created.
  TimeseriesWriter(const std::string& path, int task_dim, int max_dof, int max_params);
  ~TimeseriesWriter();
  TimeseriesWriter(const TimeseriesWriter&) = delete;
  TimeseriesWriter& operator=(const TimeseriesWriter&) = delete;

  void write(const TimeseriesRow& row);
  /// Flushes and closes; @throws std::runtime_error if any write failed.
  void close();

 private:
  std::FILE* file_;
  std::string path_;
  int m_, n_, p_;
};

}  // namespace tasksync
