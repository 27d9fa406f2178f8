// Provenance: SHA-256 against the FIPS 180-2 vectors, the canonical form of a resolved scenario
// (order- and layout-free, a fixed point of load + emit), run ids, and the keys in summary.json.

#include "tasksync/scenario/provenance.hpp"

#include <gtest/gtest.h>

#include <set>

#include "runtime/run_helpers.hpp"
#include "tasksync/scenario/scenario.hpp"
#include "tasksync/version/build_info.hpp"

namespace tasksync {
namespace {

using test::scenario_path;
using test::TempDir;

TEST(Provenance, Sha256MatchesTheStandardVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Provenance, CanonicalYamlIgnoresKeyOrderAndLayout) {
  const std::string a = canonical_yaml(YAML::Load("b: [1, 2]\na: {y: 2, x: 1}\n"));
  const std::string b = canonical_yaml(YAML::Load("a:\n  x: 1\n  y: 2\nb:\n  - 1\n  - 2\n"));
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, "a:\n  x: 1\n  y: 2\nb: [1, 2]\n");
  EXPECT_EQ(canonical_yaml(YAML::Load(a)), a);  // a fixed point
  EXPECT_NE(canonical_yaml(YAML::Load("a: 1")), canonical_yaml(YAML::Load("a: 2")));
}

TEST(Provenance, CanonicalYamlKeepsQuotedScalarsStrings) {
  const std::string quoted = canonical_yaml(YAML::Load("name: \"123\"\n"));
  EXPECT_NE(quoted, canonical_yaml(YAML::Load("name: 123\n")));
  EXPECT_EQ(canonical_yaml(YAML::Load(quoted)), quoted);
}

TEST(Provenance, ResolvedScenarioReloadsToTheSameHash) {
  // Relative paths (URDF files in ../robots) resolve from the loaded file's directory: keep the
  // resolved files one level below a directory that has the robots, as deploy/scenarios is.
  TempDir dir;
  std::filesystem::create_directory(dir.path() / "scenarios");
  std::filesystem::create_directory_symlink(std::filesystem::path(TASKSYNC_SCENARIO_DIR).parent_path() / "robots",
                                            dir.path() / "robots");
  for (const auto& entry : std::filesystem::directory_iterator(TASKSYNC_SCENARIO_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario s = load_scenario(entry.path().string());
    ASSERT_EQ(s.scenario_sha256, sha256_hex(s.resolved_yaml));
    EXPECT_EQ(s.resolved_yaml.find("extends"), std::string::npos);
    const Scenario again = load_scenario(dir.write("scenarios/resolved.yaml", s.resolved_yaml));
    EXPECT_EQ(again.scenario_sha256, s.scenario_sha256);
    EXPECT_EQ(again.agents.size(), s.agents.size());
    EXPECT_EQ(again.links.size(), s.links.size());
  }
}

TEST(Provenance, SetAndAFileThatSaysTheSameHashAlike) {
  TempDir dir;
  const std::string base = scenario_path("paper-sim-delay25.yaml");
  const std::string edited = dir.write("edited.yaml", "extends: " + base + "\nsync: {Ks: 5}\nseed: 9\n");
  const Scenario by_file = load_scenario(edited);
  const Scenario by_set = load_scenario(base, {"seed=9", "sync.Ks=5"});
  EXPECT_EQ(by_file.scenario_sha256, by_set.scenario_sha256);
  EXPECT_NE(by_set.scenario_sha256, load_scenario(base).scenario_sha256);
}

TEST(Provenance, RunIdsFollowTheResolvedScenario) {
  const std::string file = scenario_path("paper-sim-delay25.yaml");
  const std::string id = derive_run_id(load_scenario(file));
  EXPECT_EQ(id.size(), 16u);
  EXPECT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(derive_run_id(load_scenario(file)), id);
  std::set<std::string> ids{id};
  for (int seed = 2; seed < 12; ++seed) ids.insert(derive_run_id(load_scenario(file, {"seed=" + std::to_string(seed)})));
  EXPECT_EQ(ids.size(), 11u);
}

TEST(Provenance, SummaryNamesTheBuildAndTheScenario) {
  TempDir dir;
  const Scenario s = load_scenario(scenario_path("paper-sim-delay25.yaml"), {"duration=0.2", "seed=5"});
  const nlohmann::json derived = run_simulation(s, dir.path() / "a").summary;
  EXPECT_EQ(derived["run_id"], derive_run_id(s));
  EXPECT_EQ(derived["scenario_sha256"], s.scenario_sha256);
  EXPECT_EQ(derived["seed"], 5);
  EXPECT_EQ(derived["tasksync_version"], build_info().version);
  EXPECT_EQ(derived["git_revision"], build_info().revision_label());
  EXPECT_EQ(run_simulation(s, dir.path() / "b", {}, "given-id").summary["run_id"], "given-id");
}

}  // namespace
}  // namespace tasksync
