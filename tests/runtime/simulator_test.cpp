// The in-process simulator: the output contract of DESIGN.md, metrics recomputed independently
// from timeseries.csv, measured delays, determinism and failure reporting.

#include "tasksync/runtime/simulator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "run_helpers.hpp"
#include "tasksync/runtime/reject_counts.hpp"

namespace tasksync {
namespace {

using test::scenario_path;

TEST(Simulator, WritesTheOutputContract) {
  const test::TempDir dir;
  const Scenario s = load_scenario(scenario_path("paper-sim-delay25.yaml"), {"duration=1"});
  const SimulationResult result = run_simulation(s, dir.path());
  ASSERT_TRUE(result.ok) << result.error;
  const nlohmann::json j = test::read_json(dir.path() / "summary.json");
  for (const char* key : {"scenario", "mode", "clock", "duration", "dt", "wall_seconds", "agents", "pairs",
                          "links", "sync_settle_time"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["scenario"], "paper-sim-delay25");
  EXPECT_EQ(j["mode"], "sim");
  EXPECT_EQ(j["clock"], "virtual");
  EXPECT_EQ(j["agents"].size(), 4u);
  for (const char* key : {"dof", "tracking_error_final", "tracking_error_max_after_10s", "q_final",
                          "det_JJt_initial", "det_JJt_final"}) {
    EXPECT_TRUE(j["agents"]["1"].contains(key)) << key;
  }
  EXPECT_EQ(j["agents"]["1"]["dof"], 3);
  EXPECT_EQ(j["agents"]["2"]["q_final"].size(), 2u);
  EXPECT_TRUE(j["agents"]["1"]["tracking_error_max_after_10s"].is_null());  // run shorter than 10 s
  ASSERT_EQ(j["pairs"].size(), 4u);
  for (const char* key : {"a", "b", "sync_error_rms", "sync_error_rms_after_5s", "sync_error_max_after_10s"}) {
    EXPECT_TRUE(j["pairs"][0].contains(key)) << key;
  }
  ASSERT_EQ(j["links"].size(), 8u);
  for (const char* key : {"from", "to", "delay_configured_mean", "delay_measured_p50", "delay_measured_p99",
                          "delay_measured_max", "sent", "received", "lost", "late_dropped", "duplicates",
                          "invalid"}) {
    EXPECT_TRUE(j["links"][0].contains(key)) << key;
  }
  EXPECT_EQ(j["links"][0]["sent"], 1001);
  // In memory nothing is invalid; the breakdown is there, every reason at 0.
  EXPECT_EQ(j["links"][0]["invalid"], 0);
  EXPECT_EQ(j["links"][0]["invalid_by_reason"].size(), static_cast<std::size_t>(SampleReject::kCount));
  for (const auto& [reason, count] : j["links"][0]["invalid_by_reason"].items()) EXPECT_EQ(count, 0) << reason;

  const test::Csv csv = test::read_csv(dir.path() / "timeseries.csv");
  const std::vector<std::string> expected_prefix{"t", "agent", "x0", "x1", "xd0", "xd1", "q0", "q1", "q2",
                                                 "tracking_error"};
  ASSERT_GE(csv.header.size(), expected_prefix.size());
  EXPECT_EQ(std::vector<std::string>(csv.header.begin(), csv.header.begin() + 10), expected_prefix);
  EXPECT_EQ(csv.rows(), 4u * 101u);  // every 10 ms from 0 to 1 s inclusive, 4 agents
  EXPECT_TRUE(std::isnan(csv.columns.at("q2")[1]));  // agent 2 has two joints
}

// Every metric of summary.json recomputed here from a per-step timeseries.csv.
TEST(Simulator, MetricsMatchAnIndependentRecomputation) {
  const test::TempDir dir;
  const Scenario s = load_scenario(scenario_path("paper-sim-delay17.yaml"),
                                   {"duration=11", "output.sample_period=0.001"});
  ASSERT_TRUE(run_simulation(s, dir.path()).ok);
  const nlohmann::json j = test::read_json(dir.path() / "summary.json");
  const test::Csv csv = test::read_csv(dir.path() / "timeseries.csv");
  const auto& t = csv.columns.at("t");
  const auto& agent = csv.columns.at("agent");
  const auto& x0 = csv.columns.at("x0");
  const auto& x1 = csv.columns.at("x1");
  const size_t steps = csv.rows() / 4;
  ASSERT_EQ(steps, 11001u);
  auto row = [&](size_t step, int id) {
    const size_t r = 4 * step + (id - 1);
    EXPECT_EQ(agent[r], id);
    return r;
  };
  for (const auto& pair : j["pairs"]) {
    const int a = pair["a"], b = pair["b"];
    double sq = 0, sq5 = 0, max10 = 0;
    size_t n5 = 0;
    for (size_t k = 0; k < steps; ++k) {
      const size_t ra = row(k, a), rb = row(k, b);
      const double e = std::hypot(x0[rb] - x0[ra], x1[rb] - x1[ra]);
      sq += e * e;
      if (t[ra] >= 5.0 - 1e-9) { sq5 += e * e; ++n5; }
      if (t[ra] >= 10.0 - 1e-9) max10 = std::max(max10, e);
    }
    EXPECT_NEAR(pair["sync_error_rms"].get<double>(), std::sqrt(sq / steps), 1e-7);
    EXPECT_NEAR(pair["sync_error_rms_after_5s"].get<double>(), std::sqrt(sq5 / n5), 1e-7);
    EXPECT_NEAR(pair["sync_error_max_after_10s"].get<double>(), max10, 1e-7);
  }
  const auto& tracking = csv.columns.at("tracking_error");
  for (int id = 1; id <= 4; ++id) {
    double max10 = 0;
    for (size_t k = 10000; k < steps; ++k) max10 = std::max(max10, tracking[row(k, id)]);
    const auto& a = j["agents"][std::to_string(id)];
    EXPECT_NEAR(a["tracking_error_max_after_10s"].get<double>(), max10, 1e-7);
    EXPECT_NEAR(a["tracking_error_final"].get<double>(), tracking[row(steps - 1, id)], 1e-7);
    EXPECT_NEAR(a["det_JJt_initial"].get<double>(), csv.columns.at("det_jjt")[row(0, id)], 1e-7);
  }
}

TEST(Simulator, MeasuresTheDelayOfTheSampleUsed) {
  const test::TempDir dir;
  const Scenario s = load_scenario(scenario_path("paper-sim-delay17.yaml"),
                                   {"duration=4", "links=[{between: [1, 2], delay: {offset: 0.25}}, "
                                    "{between: [2, 3]}, {between: [3, 4]}, {between: [4, 1]}]"});
  ASSERT_TRUE(run_simulation(s, dir.path()).ok);
  const nlohmann::json link = test::read_json(dir.path() / "summary.json")["links"][0];
  EXPECT_DOUBLE_EQ(link["delay_configured_mean"].get<double>(), 0.25);
  EXPECT_NEAR(link["delay_measured_p50"].get<double>(), 0.25, 0.25 * 0.03);  // histogram resolution
  EXPECT_DOUBLE_EQ(link["delay_measured_max"].get<double>(), 0.25);
  EXPECT_EQ(link["lost"], 0);
}

TEST(Simulator, IsDeterministic) {
  const test::TempDir a, b;
  const Scenario s = load_scenario(scenario_path("paper-sim-delay25.yaml"), {"duration=2"});
  nlohmann::json first = run_simulation(s, a.path()).summary;
  nlohmann::json second = run_simulation(s, b.path()).summary;
  first.erase("wall_seconds");
  second.erase("wall_seconds");
  EXPECT_EQ(first, second);
}

/// Walks `a` and `b` together: the same keys and sizes, numbers within
/// |a - b| <= 1e-6 max(|a|, |b|) + 1e-12, anything else equal. Returns the largest relative
/// difference of the numbers.
double expect_summaries_agree(const nlohmann::json& a, const nlohmann::json& b, const std::string& where) {
  double largest = 0.0;
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>(), scale = std::max(std::abs(x), std::abs(y));
    EXPECT_LE(std::abs(x - y), 1e-6 * scale + 1e-12) << where << ": " << x << " vs " << y;
    return scale > 0.0 ? std::abs(x - y) / scale : 0.0;
  }
  if (a.is_object() && b.is_object()) {
    EXPECT_EQ(a.size(), b.size()) << where;
    for (const auto& [key, value] : a.items()) {
      if (!b.contains(key)) {
        ADD_FAILURE() << where << "." << key << " missing";
        continue;
      }
      largest = std::max(largest, expect_summaries_agree(value, b[key], where + "." + key));
    }
    return largest;
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (size_t k = 0; k < a.size(); ++k) {
      largest = std::max(largest, expect_summaries_agree(a[k], b[k], where + "[" + std::to_string(k) + "]"));
    }
    return largest;
  }
  EXPECT_EQ(a, b) << where;
  return largest;
}

// The URDF plant (articulated-body dynamics, chain kinematics) under the paper's lumped law is
// paper-sim-delay25 to rounding: the full 20 s, every metric (docs/robots.md, "Cross-check
// against Table I").
TEST(UrdfTableOne, LumpedRegressorMatchesPaperSimDelay25) {
  const test::TempDir planar_dir, urdf_dir;
  const SimulationResult planar = run_simulation(load_scenario(scenario_path("paper-sim-delay25.yaml")), planar_dir.path());
  const SimulationResult urdf =
      run_simulation(load_scenario(scenario_path("urdf-table1-lumped-delay25.yaml")), urdf_dir.path());
  ASSERT_TRUE(planar.ok) << planar.error;
  ASSERT_TRUE(urdf.ok) << urdf.error;
  nlohmann::json a = planar.summary, b = urdf.summary;
  // Which scenario, code and run made the output: not results.
  for (const char* key : {"scenario", "scenario_file", "scenario_sha256", "git_revision", "run_id", "wall_seconds"}) {
    a.erase(key);
    b.erase(key);
  }
  const double largest = expect_summaries_agree(a, b, "summary");
  std::printf("largest relative difference: %.3g\n", largest);
}

TEST(Simulator, ReportsAFailedRunAndKeepsItsOutputs) {
  const test::TempDir dir;
  // Gamma^-1 = I: the adaptation runs away within 0.02 s (paper-sim-base.yaml's CHOICE comment).
  const Scenario s = load_scenario(scenario_path("paper-sim-sync.yaml"), {"controller.gamma_inv=1.0"});
  const SimulationResult result = run_simulation(s, dir.path());
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.error.find("agent"), std::string::npos) << result.error;
  const nlohmann::json j = test::read_json(dir.path() / "summary.json");
  EXPECT_EQ(j["status"], "failed");
  EXPECT_LT(j["steps"].get<long>(), 20001);
  EXPECT_GT(test::read_csv(dir.path() / "timeseries.csv").rows(), 0u);
}

}  // namespace
}  // namespace tasksync
