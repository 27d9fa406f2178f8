// The coordinator's run-level summary keys from the agents' reports and what it saw of the run.

#include "tasksync/distributed/run_summary.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "runtime/run_helpers.hpp"

namespace tasksync {
namespace {

class RunSummaryTest : public ::testing::Test {
 protected:
  const Scenario s_ = load_scenario(test::scenario_path("paper-sim-sync.yaml"));
  LiveGraph graph_{s_};
  AgentReports reports_ = AgentReports(s_.agents.size());
  RunEnd end_;

  void SetUp() override {
    end_.run_id = "r1";
    end_.status = "ok";
    end_.clocks.resize(s_.agents.size());
    end_.gaps.resize(s_.agents.size());
  }
  wire::AgentReportMsg& report(int index) {
    reports_[index].emplace();
    reports_[index]->set_agent(static_cast<std::uint32_t>(s_.agents[index].id));
    reports_[index]->set_ok(true);
    return *reports_[index];
  }
  RunSummary summarize() const {
    return summarize_run(s_, end_, reports_, graph_, std::vector<LinkResult>(s_.links.size()));
  }
};

TEST_F(RunSummaryTest, LinksCarryTheReceiversAccountAndTheSendersCount) {
  wire::AgentReportMsg& two = report(1);  // agent 2 receives 1->2
  wire::LinkStatsMsg* stats = two.add_links();
  stats->set_from(1);
  stats->set_to(2);
  stats->set_received(990);
  report(0).set_sent(1000);
  const auto links = reported_links(s_, reports_);
  int reported = 0;
  for (std::size_t l = 0; l < links.size(); ++l) {
    if (!links[l]) continue;
    ++reported;
    EXPECT_EQ(s_.agents[s_.links[l].from].id, 1);
    EXPECT_EQ(s_.agents[s_.links[l].to].id, 2);
    EXPECT_EQ(links[l]->result.received, 990);
    EXPECT_EQ(links[l]->result.sent, 1000);
  }
  EXPECT_EQ(reported, 1);
}

// DDS's counts of a sender are the transport's: the process layer adds them to each link whose
// receiver reported, and to no other.
TEST_F(RunSummaryTest, ReportedLinksCarryWhatDdsCountedOfTheirSender) {
  end_.senders.resize(s_.links.size());
  end_.senders[1] = transport::SenderCounters{1, 2, 3};
  const RunSummary summary = summarize();
  ASSERT_EQ(summary.additions.links.size(), s_.links.size());
  EXPECT_EQ(summary.additions.links[1]["dds_deadline_missed"], 1);
  EXPECT_EQ(summary.additions.links[1]["dds_liveliness_lost"], 2);
  EXPECT_EQ(summary.additions.links[1]["dds_arrivals_overflowed"], 3);
  EXPECT_FALSE(summary.additions.links[0].contains("dds_deadline_missed"));
}

TEST_F(RunSummaryTest, ARestartedCoordinatorMarksWhatItNeverSawAndWarns) {
  end_.resumed_at = 8160;
  const RunSummary summary = summarize();
  ASSERT_EQ(summary.run_keys["coordinator_gap"].size(), 2u);
  EXPECT_DOUBLE_EQ(summary.run_keys["coordinator_gap"][0].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(summary.run_keys["coordinator_gap"][1].get<double>(), 8.159);
  // The warnings to print are the summary's, the restart among them.
  EXPECT_EQ(summary.run_keys["warnings"], nlohmann::json(summary.warnings));
  EXPECT_TRUE(std::any_of(summary.warnings.begin(), summary.warnings.end(), [](const std::string& w) {
    return w.find("this coordinator was restarted mid-run: it recorded from t = 8.16") != std::string::npos;
  }));
}

TEST_F(RunSummaryTest, ACleanRunHasNoGapsNoErrorAndNoWarnings) {
  for (int i = 0; i < 4; ++i) report(i);
  const RunSummary summary = summarize();
  EXPECT_TRUE(summary.run_keys["coordinator_gap"].is_null());
  EXPECT_FALSE(summary.run_keys.contains("error"));
  EXPECT_FALSE(summary.run_keys.contains("start_wall_time"));  // virtual clock
  EXPECT_FALSE(summary.run_keys.contains("loop"));             // no agent ran a real-time loop
  EXPECT_TRUE(summary.run_keys["telemetry_gaps"].empty());
  EXPECT_TRUE(summary.warnings.empty());
  EXPECT_EQ(summary.run_keys["telemetry_unsent"], nlohmann::json::parse(R"({"1": 0, "2": 0, "3": 0, "4": 0})"));
  EXPECT_EQ(summary.run_keys["status"], "ok");
  EXPECT_EQ(summary.run_keys["mode"], "run");
}

TEST_F(RunSummaryTest, GapsUnsentTelemetryAndTheLoopAreReported) {
  end_.clock = Clock::kRealtime;
  end_.start_wall_ns = 2'000'000'000;
  end_.status = "failed";
  end_.error = "agent 3 sent no final report";
  end_.gaps[2] = {{8.0, 9.5}, {12.0, 12.0}};
  wire::AgentReportMsg& one = report(0);
  one.set_telemetry_unsent(7);
  one.mutable_loop()->set_steps(20001);
  one.mutable_loop()->set_deadline_misses(3);
  const RunSummary summary = summarize();
  const nlohmann::json& k = summary.run_keys;
  EXPECT_EQ(k["error"], "agent 3 sent no final report");
  EXPECT_DOUBLE_EQ(k["start_wall_time"].get<double>(), 2.0);
  EXPECT_EQ(k["telemetry_gaps"], nlohmann::json::parse(R"({"3": [[8.0, 9.5], [12.0, 12.0]]})"));
  EXPECT_EQ(k["loop"]["1"]["steps"], 20001);
  EXPECT_EQ(k["loop"]["1"]["deadline_misses"], 3);
  EXPECT_EQ(k["telemetry_unsent"], nlohmann::json::parse(R"({"1": 7})"));
  ASSERT_EQ(summary.warnings.size(), 2u);
  EXPECT_EQ(summary.warnings[0], "agent 1 dropped 7 telemetry batches no coordinator took in time");
  EXPECT_NE(summary.warnings[1].find("agent 3: 2 telemetry gap(s), first from t = 8.0"), std::string::npos);
}

}  // namespace
}  // namespace tasksync
