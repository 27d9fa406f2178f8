// Campaign files: validation, grid and zip expansion, repeats' seeds, run ids, metrics, and the
// database (agent/campaign, docs/campaigns.md).

#include <gtest/gtest.h>

#include <set>

#include "runtime/run_helpers.hpp"
#include "tasksync/campaign/campaign.hpp"
#include "tasksync/campaign/database.hpp"
#include "tasksync/campaign/plan.hpp"
#include "tasksync/scenario/config_node.hpp"
#include "tasksync/scenario/provenance.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync::campaign {
namespace {

using test::scenario_path;
using test::TempDir;

std::string campaign_text(const std::string& body, const std::string& scenario = "paper-sim-delay25.yaml") {
  return "scenario: " + scenario_path(scenario) + "\n" + body;
}

std::string error_of(const TempDir& dir, const std::string& text) {
  try {
    expand_points(load_campaign(dir.write("c.yaml", text)));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Campaign, GridTimesZipTimesRepeatsInOrder) {
  TempDir dir;
  const Campaign c = load_campaign(dir.write("c.yaml", campaign_text(R"(
repeat: 2
vary:
  sync.Ks: [5, 10, 20]
  zip:
    - {sync.law: [eq17, eq25], sync.d: [0.5, 0.4]}
metrics: [sync_settle_time]
)")));
  EXPECT_EQ(c.varied_keys(), (std::vector<std::string>{"sync.Ks", "sync.law", "sync.d"}));
  const std::vector<Point> points = expand_points(c);
  ASSERT_EQ(points.size(), 3u * 2u * 2u);
  // The first axis slowest, repeats fastest; the zip's values go together.
  size_t i = 0;
  for (const char* ks : {"5", "10", "20"}) {
    for (const auto& [law, d] : {std::pair{"eq17", "0.5"}, std::pair{"eq25", "0.4"}}) {
      for (int r = 0; r < 2; ++r, ++i) {
        const Point& p = points[i];
        EXPECT_EQ(p.index, static_cast<int>(i));
        EXPECT_EQ(p.repeat, r);
        std::vector<std::string> sets{std::string("sync.Ks=") + ks, std::string("sync.law=") + law,
                                      std::string("sync.d=") + d};
        if (r == 1) sets.push_back("seed=2");  // the scenario sets no seed: the default 1, plus r
        EXPECT_EQ(p.sets, sets) << i;
        ASSERT_EQ(p.varied.size(), 3u);
        EXPECT_EQ(p.varied[0], (std::pair<std::string, std::string>{"sync.Ks", ks}));
        EXPECT_EQ(p.varied[2], (std::pair<std::string, std::string>{"sync.d", d}));
        // Its run id is the one of the scenario resolved with its --set list.
        EXPECT_EQ(p.run_id, derive_run_id(load_scenario(scenario_path("paper-sim-delay25.yaml"), p.sets)));
      }
    }
  }
  std::set<std::string> ids;
  for (const Point& p : points) ids.insert(p.run_id);
  EXPECT_EQ(ids.size(), points.size());
  const std::vector<Point> again = expand_points(load_campaign(dir.path() / "c.yaml"));
  for (size_t k = 0; k < points.size(); ++k) EXPECT_EQ(again[k].run_id, points[k].run_id);
}

TEST(Campaign, NoVaryIsOnePointPerRepeatAndNullLeavesAKeyUnset) {
  TempDir dir;
  EXPECT_EQ(expand_points(load_campaign(dir.write("a.yaml", campaign_text("metrics: [sync_settle_time]\n")))).size(), 1u);
  const std::vector<Point> points = expand_points(load_campaign(dir.write("b.yaml", campaign_text(R"(
vary:
  zip: [{sync.law: [eq17, eq25], sync.Ks: [~, 2.5]}]
metrics: [sync_settle_time]
)"))));
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].sets, std::vector<std::string>{"sync.law=eq17"});
  EXPECT_EQ(points[0].varied[1].second, "");
  EXPECT_EQ(points[1].sets, (std::vector<std::string>{"sync.law=eq25", "sync.Ks=2.5"}));
}

// Repeat r moves the top-level seed and every seed key the scenario has by r: fleet-ring-16's
// spread seed 16 becomes 17, so its delays are drawn anew.
TEST(Campaign, RepeatsMoveEverySeedTheScenarioHas) {
  TempDir dir;
  const std::vector<Point> points = expand_points(load_campaign(dir.write("c.yaml", campaign_text(R"(
repeat: 3
vary: {fleet.count: [4]}
metrics: [sync_settle_time]
)", "fleet-ring-16.yaml"))));
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].sets, std::vector<std::string>{"fleet.count=4"});
  EXPECT_EQ(points[2].sets,
            (std::vector<std::string>{"fleet.count=4", "seed=3", "topology.link_defaults.spread.seed=18"}));
  const Scenario r0 = load_scenario(scenario_path("fleet-ring-16.yaml"), points[0].sets);
  const Scenario r2 = load_scenario(scenario_path("fleet-ring-16.yaml"), points[2].sets);
  EXPECT_EQ(r2.seed, 3u);
  EXPECT_NE(r0.links[0].delay().mean(), r2.links[0].delay().mean());
}

TEST(Campaign, PointsTheScenarioRefusesKeepARunIdOfTheirOwn) {
  TempDir dir;
  const std::vector<Point> points = expand_points(load_campaign(dir.write("c.yaml", campaign_text(R"(
vary: {sync.d: [0.5, 0.95, 0.96]}
metrics: [sync_settle_time]
)"))));
  ASSERT_EQ(points.size(), 3u);
  EXPECT_THROW(load_scenario(scenario_path("paper-sim-delay25.yaml"), points[1].sets), ConfigError);  // eq. 24
  EXPECT_EQ(points[1].run_id, invalid_point_run_id(scenario_path("paper-sim-delay25.yaml"), points[1].sets));
  EXPECT_NE(points[1].run_id, points[2].run_id);
}

TEST(Campaign, BadFilesNameTheFileAndTheKey) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases{
      {campaign_text("metrics: [a]\nvaryy: {}\n"), "c.yaml: varyy: unknown key"},
      {"metrics: [a]\n", "c.yaml: (top level): missing required key 'scenario'"},
      {"scenario: nowhere.yaml\nmetrics: [a]\n", "c.yaml: scenario: no scenario file"},
      {campaign_text("metrics: []\n"), "c.yaml: metrics: expected a non-empty list"},
      {campaign_text("metrics: [a]\nrepeat: 0\n"), "c.yaml: repeat: expected an integer >= 1"},
      {campaign_text("metrics: [a]\nmode: dds\n"), "c.yaml: mode: expected sim or run"},
      {campaign_text("metrics: [a]\nvary: {sync.Ks: 5}\n"), "c.yaml: vary.sync.Ks: expected a non-empty list"},
      {campaign_text("metrics: [a]\nvary: {zip: [{sync.Ks: [1, 2], sync.d: [0.5]}]}\n"),
       "c.yaml: vary.zip[0].sync.d: expected 2 values (as many as sync.Ks), got 1"},
      {campaign_text("metrics: [a]\nvary: {sync.Ks: [1], zip: [{sync.Ks: [2]}]}\n"), "key 'sync.Ks' is varied twice"},
      {campaign_text("metrics: [median(pairs.x)]\n"), "c.yaml: metrics[0]: expected a dotted summary.json path"},
      {campaign_text("metrics: [max(sync_settle_time)]\n"), "expected max(CONTAINER.FIELD)"},
      {campaign_text("metrics: [status]\n"), "metrics[0]: gives the column 'status'"},
      {campaign_text("metrics: [a]\nvary: {sync.Ks: [5, 5]}\n"), "vary: points 0 and 1 resolve to the same scenario"},
  };
  for (const auto& [text, message] : cases) {
    EXPECT_NE(error_of(dir, text).find(message), std::string::npos) << text << "\n -> " << error_of(dir, text);
  }
}

/// `vary:` with one key per size, each with that many values.
std::string axes_of(const std::vector<int>& sizes) {
  std::string text = "vary:\n";
  for (size_t a = 0; a < sizes.size(); ++a) {
    text += "  sync.key" + std::to_string(a) + ": [0";
    for (int v = 1; v < sizes[a]; ++v) text += ", " + std::to_string(v);
    text += "]\n";
  }
  return text;
}

// Points are counted before any is made, in 64 bits with overflow checks (issue 27): a product
// that wraps to 0 unchecked (2^12 * 2^11 * 2^11 * 2^30 = 2^64) is refused, as is one past the limit.
TEST(Campaign, PointsAreCountedWithoutOverflowAndBoundedByTheLimit) {
  TempDir dir;
  const auto count = [&](const std::string& body) { return point_count(load_campaign(dir.write("c.yaml", campaign_text(body)))); };
  EXPECT_EQ(count("metrics: [a]\n" + axes_of({4, 9, 2}) + "repeat: 3\n"), 216u);
  EXPECT_EQ(count("metrics: [a]\nrepeat: 100000\n"), kMaxPoints);
  EXPECT_EQ(count("metrics: [a]\nrepeat: 1000\n" + axes_of({10, 10})), kMaxPoints);
  const std::vector<std::pair<std::string, std::string>> refused{
      {"repeat: 100001\n", "c.yaml: repeat: 100001 points (100001 repeats)"},
      {"repeat: 1001\n" + axes_of({10, 10}), "c.yaml: vary: 100100 points (10 x 10 values x 1001 repeats)"},
      {"repeat: 1073741824\n" + axes_of({4096, 2048, 2048}),
       "c.yaml: vary: at least 2^64 points (4096 x 2048 x 2048 values x 1073741824 repeats)"},
      {axes_of({10000, 10000, 10000}), "c.yaml: vary: 1000000000000 points (10000 x 10000 x 10000 values x 1 repeat)"},
  };
  for (const auto& [body, message] : refused) {
    const std::string error = error_of(dir, campaign_text("metrics: [a]\n" + body));
    EXPECT_NE(error.find(message), std::string::npos) << error;
    EXPECT_NE(error.find("a campaign has at most 100000 (kMaxPoints)"), std::string::npos) << error;
  }
}

TEST(Campaign, MetricsArePathsOrAggregatesOverMembers) {
  const nlohmann::json summary = nlohmann::json::parse(R"({
    "sync_settle_time": 11.5, "status": "ok", "never": null,
    "pairs": [{"a": 1, "e": 0.25}, {"a": 2, "e": 0.75}, {"a": 3, "e": null}],
    "agents": {"1": {"t": 3.0}, "2": {"t": 1.0}}})");
  const auto value = [&](const std::string& expression) {
    return evaluate_metric({expression, column_name(expression)}, summary);
  };
  EXPECT_EQ(value("sync_settle_time"), 11.5);
  EXPECT_EQ(value("status"), "ok");
  EXPECT_TRUE(value("never").is_null());
  EXPECT_TRUE(value("absent.key").is_null());
  EXPECT_EQ(value("pairs.1.e"), 0.75);
  EXPECT_EQ(value("max(pairs.e)"), 0.75);  // the null member is left out
  EXPECT_EQ(value("min(pairs.e)"), 0.25);
  EXPECT_EQ(value("mean(pairs.e)"), 0.5);
  EXPECT_EQ(value("max(agents.t)"), 3.0);
  EXPECT_EQ(value("mean(agents.t)"), 2.0);
  EXPECT_TRUE(value("max(pairs.missing)").is_null());
  EXPECT_EQ(column_name("max(pairs.sync_error_rms_after_5s)"), "max_pairs_sync_error_rms_after_5s");
}

Plan small_plan(const TempDir& dir, const std::string& name, const std::string& body) {
  const Campaign c = load_campaign(dir.write(name, campaign_text(body)));
  return make_plan(c, expand_points(c));
}

TEST(CampaignDatabase, RowsRoundTripToCsvAndAnotherCampaignIsRefused) {
  TempDir dir;
  const Plan plan = small_plan(dir, "c.yaml", "vary: {sync.Ks: [5, 10], sync.law: [eq17, eq25]}\nmetrics: [sync_settle_time, max(pairs.e)]\n");
  ASSERT_EQ(plan.points.size(), 4u);
  {
    CampaignDatabase db(dir.path() / "campaign.sqlite", plan);
    db.import({{&plan.points[1], nlohmann::json::parse(R"({"status": "ok", "error": null, "wall_seconds": 1.5,
                 "lambda2": 2.0, "metrics": {"sync_settle_time": 3.25, "max_pairs_e": null}})")},
               {&plan.points[0], nlohmann::json::parse(R"({"status": "failed", "error": "it, \"broke\"",
                 "wall_seconds": 0.5, "lambda2": null, "metrics": {}})")}});
    EXPECT_EQ(db.statuses(), (std::map<std::string, std::string>{{plan.points[0].run_id, "failed"},
                                                                  {plan.points[1].run_id, "ok"}}));
    db.export_csv(dir.path() / "results.csv");
  }
  std::ifstream in(dir.path() / "results.csv");
  std::string header, row0, row1, extra;
  std::getline(in, header);
  std::getline(in, row0);
  std::getline(in, row1);
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_EQ(header, "run_id,point,sync_Ks,sync_law,repeat,sets,status,error,wall_seconds,lambda2,sync_settle_time,max_pairs_e");
  EXPECT_EQ(row0, plan.points[0].run_id + ",0,5,eq17,0,\"[\"\"sync.Ks=5\"\",\"\"sync.law=eq17\"\"]\",failed,"
                  "\"it, \"\"broke\"\"\",0.5,,,");
  EXPECT_EQ(row1, plan.points[1].run_id + ",1,5,eq25,0,\"[\"\"sync.Ks=5\"\",\"\"sync.law=eq25\"\"]\",ok,,1.5,2,3.25,");

  // Reopened for the same campaign: the rows are there; a row whose point.json is gone goes.
  {
    CampaignDatabase db(dir.path() / "campaign.sqlite", plan);
    EXPECT_EQ(db.statuses().size(), 2u);
    db.import({}, {plan.points[0].run_id});
    EXPECT_EQ(db.statuses().size(), 1u);
  }
  const Plan other = small_plan(dir, "d.yaml", "vary: {sync.Ks: [7]}\nmetrics: [sync_settle_time]\n");
  try {
    CampaignDatabase db(dir.path() / "campaign.sqlite", other);
    FAIL() << "another campaign was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("holds the campaign"), std::string::npos) << e.what();
  }
}

TEST(CampaignPlan, WritesAndReadsBack) {
  TempDir dir;
  const Plan plan = small_plan(dir, "c.yaml", "repeat: 2\nmode: run\nvary: {zip: [{sync.Ks: [5, ~]}]}\nmetrics: [status_x]\n");
  write_plan(dir.path(), plan);
  const Plan read = read_plan(dir.path());
  EXPECT_EQ(read.campaign_sha256, plan.campaign_sha256);
  EXPECT_EQ(read.campaign_text, plan.campaign_text);
  EXPECT_EQ(read.mode, Mode::kRun);
  EXPECT_EQ(read.scenario, plan.scenario);
  EXPECT_EQ(read.varied_keys, plan.varied_keys);
  ASSERT_EQ(read.points.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(read.points[i].run_id, plan.points[i].run_id);
    EXPECT_EQ(read.points[i].sets, plan.points[i].sets);
    EXPECT_EQ(read.points[i].varied, plan.points[i].varied);
    EXPECT_EQ(read.points[i].repeat, plan.points[i].repeat);
  }
  EXPECT_EQ(read.metrics[0].column, "status_x");
  EXPECT_THROW(read_plan(dir.path() / "nowhere"), ConfigError);
}

}  // namespace
}  // namespace tasksync::campaign
