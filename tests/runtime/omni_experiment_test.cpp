// The claims of the paper's Section V.B (Fig. 8-10), checked in `sim` on the shipped three-Omni
// scenarios: eq. 25 tracks and synchronizes under the delays with bounded estimates and bounded
// synchronizing torques; eq. 17 under the same delays synchronizes worse.

#include <gtest/gtest.h>

#include <cmath>

#include "run_helpers.hpp"

namespace tasksync {
namespace {

class OmniExperiment : public ::testing::Test {
 protected:
  using Run = test::SimRuns::Run;

  static void SetUpTestSuite() {
    runs_ = new test::SimRuns;
    for (const char* name : {"omni-experiment-delay25", "omni-experiment-delay17"}) {
      runs_->add(name, std::string(name) + ".yaml");
    }
  }
  static void TearDownTestSuite() { delete runs_; }
  static const Run& run(const std::string& name) { return (*runs_)[name]; }

  /// max |column| over rows with t in [from, to].
  static double max_abs(const Run& r, const std::string& column, double from, double to) {
    double out = 0.0;
    const auto& t = r.csv.columns.at("t");
    const auto& v = r.csv.columns.at(column);
    for (size_t k = 0; k < r.csv.rows(); ++k) {
      if (t[k] >= from && t[k] <= to) out = std::max(out, std::abs(v[k]));
    }
    return out;
  }

 private:
  static inline test::SimRuns* runs_ = nullptr;
};

TEST_F(OmniExperiment, Eq25TracksThePathToWithinMillimetres) {
  // Friction, quantization and saturation are outside the regressor: tracking converges to a
  // band, not to zero. The path spans 120 x 80 mm.
  for (const auto& [id, agent] : run("omni-experiment-delay25").summary["agents"].items()) {
    EXPECT_LT(agent["tracking_error_max_after_10s"].get<double>(), 0.004) << "agent " << id;
    EXPECT_LT(agent["tracking_error_final"].get<double>(), 0.003) << "agent " << id;
  }
}

TEST_F(OmniExperiment, Eq25SynchronizesUnderTheDelaysAndConverges) {
  const Run& r = run("omni-experiment-delay25");
  for (const auto& pair : r.summary["pairs"]) {
    const double whole = pair["sync_error_rms"].get<double>();
    const double late = pair["sync_error_rms_after_5s"].get<double>();
    EXPECT_LT(late, 0.6 * whole) << pair;  // it shrinks after the start
    EXPECT_LT(pair["sync_error_max_after_10s"].get<double>(), 0.002) << pair;
  }
  EXPECT_LT(r.summary["sync_settle_time"].get<double>(), 1.0);
}

TEST_F(OmniExperiment, Eq17UnderTheSameDelaysSynchronizesWorse) {  // Fig. 8(a) against 8(b)
  const auto& eq25 = run("omni-experiment-delay25").summary["pairs"];
  const auto& eq17 = run("omni-experiment-delay17").summary["pairs"];
  ASSERT_EQ(eq25.size(), eq17.size());
  for (size_t k = 0; k < eq25.size(); ++k) {
    EXPECT_GT(eq17[k]["sync_error_rms_after_5s"].get<double>(), 3.0 * eq25[k]["sync_error_rms_after_5s"].get<double>())
        << eq17[k];
  }
}

TEST_F(OmniExperiment, EstimatesStayBounded) {  // Fig. 10
  const Run& r = run("omni-experiment-delay25");
  // Theta_hat(0) is at most 0.08 (gravity) and 4e-4 (inertial); the estimates stay within a few
  // times their scale and never run away in the second half.
  for (int k = 0; k < 8; ++k) {
    const std::string column = "theta_hat" + std::to_string(k);
    const double bound = k < 6 ? 5e-3 : 0.5;
    const double first = max_abs(r, column, 0.0, 20.0), second = max_abs(r, column, 20.0, 40.0);
    EXPECT_LT(second, bound) << column;
    EXPECT_LT(second, 2.0 * first + 1e-6) << column;
  }
}

TEST_F(OmniExperiment, SynchronizingTorqueStaysBounded) {  // Fig. 9(b)
  const Run& r = run("omni-experiment-delay25");
  // J^T tau within the device's 0.44 N m from the start (the agents begin 16-21 mm apart), a
  // tenth of it once synchronized, and smaller still in the second half.
  for (int j = 0; j < 3; ++j) {
    const std::string column = "jt_tau" + std::to_string(j);
    EXPECT_LT(max_abs(r, column, 0.0, 40.0), 0.44) << column;
    EXPECT_LT(max_abs(r, column, 10.0, 40.0), 0.044) << column;
    EXPECT_LT(max_abs(r, column, 20.0, 40.0), max_abs(r, column, 0.0, 20.0)) << column;
  }
}

}  // namespace
}  // namespace tasksync
