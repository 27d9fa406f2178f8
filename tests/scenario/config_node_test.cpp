// The strict YAML reader: typed reads, the "FILE: FIELD: expected ..." message of every error,
// unknown keys, `extends` merging across files, and `--set` overrides.

#include "tasksync/scenario/config_node.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "runtime/run_helpers.hpp"

namespace tasksync {
namespace {

constexpr const char* kFile = "cfg/test.yaml";

ConfigNode parse(const std::string& text) { return ConfigNode(YAML::Load(text), kFile, ""); }

/// The ConfigError message of `action`, or a failure when it does not throw one.
std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

const char* kDocument = R"(
name: ring
duration: 20
dt: 0.001
verbose: true
controller:
  Kt: [5, 5.5, -1e-3]
  subtask: ~
agents:
  - id: 1
    q0: [0.8, 1.2, 0.4]
  - id: 2
    q0: [0.5, abc]
    plant: {type: planar, links: [{length: 1.5}]}
)";

TEST(ConfigNode, ReadsTypedValuesAtNestedPaths) {
  const ConfigNode root = parse(kDocument);
  EXPECT_EQ(root["name"].text(), "ring");
  EXPECT_EQ(root["duration"].integer(), 20);
  EXPECT_DOUBLE_EQ(root["duration"].number(), 20.0);
  EXPECT_DOUBLE_EQ(root["dt"].positive_number(), 0.001);
  EXPECT_TRUE(root["verbose"].boolean());
  EXPECT_EQ(root["controller"]["Kt"].numbers(3), (std::vector<double>{5.0, 5.5, -1e-3}));
  EXPECT_EQ(root["controller"]["Kt"].numbers(), (std::vector<double>{5.0, 5.5, -1e-3}));
  const std::vector<ConfigNode> agents = root["agents"].items();
  ASSERT_EQ(agents.size(), 2u);
  EXPECT_EQ(agents[1]["id"].integer(), 2);
  EXPECT_DOUBLE_EQ(agents[1]["plant"]["links"].items()[0]["length"].number(), 1.5);
  EXPECT_TRUE(root["agents"].is_sequence());
  EXPECT_TRUE(root["controller"].is_map());
}

// Paths join map keys with '.' and list items with [i], from the top of the file.
TEST(ConfigNode, PathsNameEveryLevel) {
  const ConfigNode root = parse(kDocument);
  EXPECT_EQ(root.path(), "");
  EXPECT_EQ(root["controller"]["Kt"].path(), "controller.Kt");
  const ConfigNode links = root["agents"].items()[1]["plant"]["links"];
  EXPECT_EQ(links.path(), "agents[1].plant.links");
  EXPECT_EQ(links.items()[0]["length"].path(), "agents[1].plant.links[0].length");
}

// `key: ~` reads as absent, as an omitted key does.
TEST(ConfigNode, NullIsAbsent) {
  const ConfigNode controller = parse(kDocument)["controller"];
  EXPECT_FALSE(controller.has("subtask"));
  EXPECT_FALSE(controller.find("subtask").has_value());
  EXPECT_FALSE(controller.has("nowhere"));
  EXPECT_TRUE(controller.has("Kt"));
  EXPECT_EQ(controller.find("Kt")->path(), "controller.Kt");
  EXPECT_EQ(error_of([&] { controller["subtask"]; }),
            "cfg/test.yaml: controller: missing required key 'subtask'");
}

TEST(ConfigNode, WrongTypesNameFileFieldAndExpectation) {
  const ConfigNode root = parse(kDocument);
  const ConfigNode agent2 = root["agents"].items()[1];
  EXPECT_EQ(error_of([&] { root["name"].number(); }),
            "cfg/test.yaml: name: expected a finite number, got 'ring'");
  EXPECT_EQ(error_of([&] { agent2["q0"].numbers(); }),
            "cfg/test.yaml: agents[1].q0[1]: expected a finite number, got 'abc'");
  EXPECT_EQ(error_of([&] { root["controller"].number(); }),
            "cfg/test.yaml: controller: expected a finite number, got 'a mapping'");
  EXPECT_EQ(error_of([&] { root["agents"].number(); }),
            "cfg/test.yaml: agents: expected a finite number, got 'a list'");
  EXPECT_EQ(error_of([&] { root["dt"].integer(); }), "cfg/test.yaml: dt: expected an integer, got '0.001'");
  EXPECT_EQ(error_of([&] { root["name"].boolean(); }), "cfg/test.yaml: name: expected true or false");
  EXPECT_EQ(error_of([&] { root["agents"].text(); }), "cfg/test.yaml: agents: expected a text value");
  EXPECT_EQ(error_of([&] { root["name"].items(); }), "cfg/test.yaml: name: expected a list");
  EXPECT_EQ(error_of([&] { root["name"]["x"]; }), "cfg/test.yaml: name: expected a mapping of keys to values");
  EXPECT_EQ(error_of([&] { root["nowhere"]; }), "cfg/test.yaml: (top level): missing required key 'nowhere'");
}

TEST(ConfigNode, NumbersRejectNonFiniteAndNonPositive) {
  const ConfigNode root = parse("a: .inf\nb: .nan\nc: 0\nd: -2\ne: 1e400\n");
  EXPECT_EQ(error_of([&] { root["a"].number(); }), "cfg/test.yaml: a: expected a finite number, got '.inf'");
  EXPECT_EQ(error_of([&] { root["b"].number(); }), "cfg/test.yaml: b: expected a finite number, got '.nan'");
  EXPECT_EQ(error_of([&] { root["e"].number(); }), "cfg/test.yaml: e: expected a finite number, got '1e400'");
  EXPECT_EQ(error_of([&] { root["c"].positive_number(); }), "cfg/test.yaml: c: expected a positive number, got 0");
  EXPECT_EQ(error_of([&] { root["d"].positive_number(); }), "cfg/test.yaml: d: expected a positive number, got -2");
  EXPECT_DOUBLE_EQ(root["d"].number(), -2.0);
}

TEST(ConfigNode, NumberListsCheckTheirSize) {
  const ConfigNode root = parse("q0: [1, 2]\nempty: []\nscalar: 3\n");
  EXPECT_EQ(error_of([&] { root["q0"].numbers(3, "one per joint"); }),
            "cfg/test.yaml: q0: expected 3 numbers (one per joint), got 2");
  EXPECT_EQ(error_of([&] { root["q0"].numbers(1); }), "cfg/test.yaml: q0: expected 1 numbers, got 2");
  EXPECT_EQ(error_of([&] { root["empty"].numbers(); }), "cfg/test.yaml: empty: expected a non-empty list of numbers");
  EXPECT_TRUE(root["empty"].numbers(0).empty());
  EXPECT_EQ(error_of([&] { root["scalar"].numbers(); }), "cfg/test.yaml: scalar: expected a list of numbers");
}

TEST(ConfigNode, UnknownKeysAreRejectedWithTheAllowedOnes) {
  const ConfigNode root = parse("name: x\ncontroller: {Kt: [1], Lamda: [2]}\n");
  EXPECT_NO_THROW(root.expect_keys({"name", "controller"}));
  EXPECT_EQ(error_of([&] { root["controller"].expect_keys({"Kt", "Lambda"}); }),
            "cfg/test.yaml: controller.Lamda: unknown key (expected one of: Kt, Lambda)");
  EXPECT_EQ(error_of([&] { root.expect_keys({"name"}); }),
            "cfg/test.yaml: controller: unknown key (expected one of: name)");
  EXPECT_EQ(error_of([&] { root["name"].expect_keys({"a"}); }),
            "cfg/test.yaml: name: expected a mapping of keys to values");
}

TEST(ConfigNode, LoadFileNamesUnreadableAndMalformedFiles) {
  const test::TempDir dir;
  const std::string missing = (dir.path() / "missing.yaml").string();
  EXPECT_EQ(error_of([&] { ConfigNode::load_file(missing); }), missing + ": cannot read the file");
  const std::string bad = dir.write("bad.yaml", "a: 1\nb: [1, 2\n");
  const std::string message = error_of([&] { ConfigNode::load_file(bad); });
  EXPECT_EQ(message.rfind(bad + ":", 0), 0u) << message;  // starts with the file
  EXPECT_NE(message.find("malformed YAML"), std::string::npos) << message;
  // FILE:LINE:COL with 1-based numbers; the unclosed list is reported on a line of the file.
  const std::string location = message.substr(bad.size() + 1, message.find(": malformed") - bad.size() - 1);
  const size_t colon = location.find(':');
  ASSERT_NE(colon, std::string::npos) << message;
  EXPECT_GE(std::stoi(location.substr(0, colon)), 1) << message;
  EXPECT_LE(std::stoi(location.substr(0, colon)), 3) << message;
  EXPECT_GE(std::stoi(location.substr(colon + 1)), 1) << message;
}

// Hostile files are refused before they cost time or memory: too large (before parsing), aliases
// nested to expand without bound (the walk stops at the budget), several documents.
TEST(ConfigNode, LoadFileRefusesWhatWouldExpandWithoutBound) {
  const test::TempDir dir;
  const std::string large = dir.write("large.yaml", "# " + std::string(kMaxConfigFileBytes, 'x') + "\nname: x\n");
  EXPECT_NE(error_of([&] { ConfigNode::load_file(large); }).find("bytes, more than the 1048576"), std::string::npos);
  // 2^40 nodes once expanded, in 40 lines.
  std::string bomb = "a0: &a0 [x, x]\n";
  for (int k = 1; k < 40; ++k) {
    bomb += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [*a" + std::to_string(k - 1) + ", *a" +
            std::to_string(k - 1) + "]\n";
  }
  const std::string aliases = dir.write("aliases.yaml", bomb);
  EXPECT_NE(error_of([&] { ConfigNode::load_file(aliases); }).find("YAML nodes once its aliases are expanded"),
            std::string::npos);
  YAML::Node root = YAML::Load("name: x");
  EXPECT_NE(error_of([&] { apply_override(root, "name=[&a [1, 1], &b [*a, *a], &c [*b, *b], &d [*c, *c], &e [*d, *d], "
                                               "&f [*e, *e], &g [*f, *f], &h [*g, *g], &i [*h, *h], &j [*i, *i], "
                                               "&k [*j, *j], &l [*k, *k], &m [*l, *l], &n [*m, *m], &o [*n, *n], "
                                               "&p [*o, *o], &q [*p, *p], &r [*q, *q], [*r, *r]]"); })
                .find("YAML nodes once its aliases are expanded"),
            std::string::npos);
  const std::string two = dir.write("two.yaml", "name: x\n---\nname: y\n");
  EXPECT_EQ(error_of([&] { ConfigNode::load_file(two); }), two + ": expected one YAML document, got 2");
  // A few aliases that stay small are fine.
  const std::string small = dir.write("small.yaml", "a: &a [1, 2]\nb: *a\n");
  EXPECT_EQ(ConfigNode::load_file(small)["b"].size(), 2u);
}

TEST(ConfigNode, TextIsValidUtf8) {
  EXPECT_EQ(parse("name: \"caf\u00e9 \u2192 \U0001F916\"")["name"].text(), "caf\u00e9 \u2192 \U0001F916");
  for (const std::string bad : {"\xff", "\xc3", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80"}) {
    YAML::Node node;
    node["name"] = "x" + bad;
    EXPECT_EQ(error_of([&] { ConfigNode(node, kFile, "")["name"].text(); }),
              std::string(kFile) + ": name: expected UTF-8 text")
        << "bytes of " << bad.size();
  }
}

// A file over a base in another folder over a base of its own: maps merge by key, lists of maps
// with an id merge by id (new ids appended), any other value is replaced.
TEST(ConfigNode, ExtendsMergesAChainOfFiles) {
  const test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "base");
  dir.write("base/root.yaml",
            "name: root\nsync: {law: eq17, Ks: 10}\ntags: [a, b]\n"
            "agents:\n  - {id: 1, q0: [0, 0]}\n  - {id: 2, q0: [1, 1], plant: p2}\n");
  dir.write("base/middle.yaml", "extends: root.yaml\nname: middle\nsync: {Ks: 5}\n");
  const std::string top = dir.write(
      "top.yaml",
      "extends: base/middle.yaml\ntags: [c]\nagents:\n  - {id: 2, q0: [2, 2]}\n  - {id: 7, q0: [7, 7]}\n");
  const YAML::Node merged = ConfigNode::load_with_extends(top);
  EXPECT_FALSE(merged["extends"]);
  EXPECT_EQ(merged["name"].as<std::string>(), "middle");
  EXPECT_EQ(merged["sync"]["law"].as<std::string>(), "eq17");
  EXPECT_EQ(merged["sync"]["Ks"].as<double>(), 5.0);
  EXPECT_EQ(merged["tags"].as<std::vector<std::string>>(), std::vector<std::string>{"c"});
  ASSERT_EQ(merged["agents"].size(), 3u);
  EXPECT_EQ(merged["agents"][0]["q0"].as<std::vector<double>>(), (std::vector<double>{0, 0}));
  EXPECT_EQ(merged["agents"][1]["q0"].as<std::vector<double>>(), (std::vector<double>{2, 2}));
  EXPECT_EQ(merged["agents"][1]["plant"].as<std::string>(), "p2");  // kept from the base item
  EXPECT_EQ(merged["agents"][2]["id"].as<int>(), 7);
}

TEST(ConfigNode, ExtendsRejectsCyclesAndBadReferences) {
  const test::TempDir dir;
  const std::string a = dir.write("a.yaml", "extends: b.yaml\nx: 1\n");
  dir.write("b.yaml", "extends: a.yaml\ny: 2\n");
  EXPECT_EQ(error_of([&] { ConfigNode::load_with_extends(a); }),
            a + ": extends: chain longer than 16 files (a cycle?)");
  const std::string list = dir.write("list.yaml", "extends: [b.yaml]\n");
  EXPECT_EQ(error_of([&] { ConfigNode::load_with_extends(list); }), list + ": extends: expected a file name");
  const std::string dangling = dir.write("dangling.yaml", "extends: none.yaml\n");
  EXPECT_EQ(error_of([&] { ConfigNode::load_with_extends(dangling); }),
            (dir.path() / "none.yaml").string() + ": cannot read the file");
}

TEST(ApplyOverride, SetsScalarsListsAndMapsParsedAsYaml) {
  YAML::Node root = YAML::Load("sync: {Ks: 10}\nagents:\n  - {id: 1, q0: [0, 0]}\n  - {id: 2, q0: [1, 1]}\n");
  apply_override(root, "sync.Ks=2.5");
  apply_override(root, "agents.1.q0=[0.4, 0.9]");
  apply_override(root, "agents.0.q0.1=3");
  apply_override(root, "agents.0.subtask={type: manipulability, gain: 1}");
  apply_override(root, "sync.note=a=b");  // only the first '=' separates
  apply_override(root, "sync.law=~");
  apply_override(root, "links.delay.offset=0.3");  // a map the file does not have yet
  const ConfigNode node(root, kFile, "");
  EXPECT_DOUBLE_EQ(node["sync"]["Ks"].number(), 2.5);
  EXPECT_EQ(node["agents"].items()[1]["q0"].numbers(), (std::vector<double>{0.4, 0.9}));
  EXPECT_EQ(node["agents"].items()[0]["q0"].numbers(), (std::vector<double>{0, 3}));
  EXPECT_EQ(node["agents"].items()[0]["subtask"]["type"].text(), "manipulability");
  EXPECT_EQ(node["sync"]["note"].text(), "a=b");
  EXPECT_FALSE(node["sync"].has("law"));
  EXPECT_DOUBLE_EQ(node["links"]["delay"]["offset"].number(), 0.3);
}

TEST(ApplyOverride, RejectsMalformedAssignmentsAndPaths) {
  YAML::Node root = YAML::Load("sync: {Ks: 10}\nagents: [{id: 1}]\n");
  auto message = [&](const std::string& assignment) { return error_of([&] { apply_override(root, assignment); }); };
  EXPECT_EQ(message("sync.Ks"), "--set sync.Ks: expected key.path=value");
  EXPECT_EQ(message("=3"), "--set =3: expected key.path=value");
  EXPECT_EQ(message("sync..Ks=1"), "--set sync..Ks: empty path segment");
  EXPECT_EQ(message("agents.first.id=2"), "--set agents.first.id: 'first' must be a list index");
  EXPECT_EQ(message("agents.1.id=2"), "--set agents.1.id: list index 1 out of range");
  EXPECT_EQ(message("agents.-1.id=2"), "--set agents.-1.id: list index -1 out of range");
  EXPECT_EQ(message("sync.Ks=[1,").rfind("--set sync.Ks: the value is not valid YAML: ", 0), 0u);
  EXPECT_EQ(message("sync.Ks.x=1").rfind("--set sync.Ks.x: the path does not fit the scenario", 0), 0u);
  YAML::Node list = YAML::Load("[1, 2]");
  EXPECT_EQ(error_of([&] { apply_override(list, "0=5"); }), "--set 0: the scenario is not a mapping");
  // A refused override leaves the tree as it was.
  EXPECT_EQ(root["sync"]["Ks"].as<double>(), 10.0);
  EXPECT_EQ(root["agents"].size(), 1u);
}

}  // namespace
}  // namespace tasksync
