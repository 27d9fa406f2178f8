// The fuzz targets' findings, replayed in the regular build (docs/reliability.md, "Hostile
// input"): every input under tests/fuzz/regressions/<surface>/ goes through the entry point its
// target fuzzes and must be refused with the message that names the limit. An input there without
// a row here fails the test, so a finding cannot be checked in unreplayed.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz/fuzz_check.hpp"
#include "fuzz/fuzz_files.hpp"
#include "tasksync/campaign/campaign.hpp"
#include "tasksync/plant/urdf_chain.hpp"

namespace tasksync {
namespace {

struct Regression {
  const char* surface;   ///< the fuzz target: scenario, set, urdf, campaign, operator
  const char* input;     ///< its file under tests/fuzz/regressions/<surface>/
  const char* expected;  ///< a fragment of the refusal
};

const Regression kRegressions[] = {
    {"scenario", "trace-dev-zero.yaml", "links[0].delay.trace: the trace file /dev/zero: cannot read the file: not a regular file"},
    {"scenario", "operator-script-dev-zero.yaml", "operator.script: expected an operator script: /dev/zero: cannot read the file: not a regular file"},
    {"scenario", "extends-dev-zero.yaml", "/dev/zero: cannot read the file: not a regular file"},
    {"set", "trace-dev-zero", "links[0].delay.trace: the trace file /dev/zero: cannot read the file: not a regular file"},
    {"scenario", "list-as-key.yaml", "links[0]: expected text keys, got a list or a mapping as a key"},
    {"set", "list-as-key", "--set links.0: expected text keys in the value, got a list or a mapping as a key"},
    {"campaign", "seed-not-an-integer.yaml", "repeat: the scenario's seed 'abc' is not an integer, so the repeats cannot move it"},
    {"urdf", "deep-nesting.urdf", "elements nested more than 32 deep, the most a URDF may nest"},
    {"urdf", "too-many-links.urdf", "1001 <link> elements, more than the 1000 a URDF may have"},
    {"urdf", "too-many-joints.urdf", "1001 <joint> elements, more than the 1000 a URDF may have"},
};

const std::filesystem::path kRegressionDir = std::filesystem::path(TASKSYNC_SOURCE_DIR) / "tests/fuzz/regressions";

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// What the surface's fuzz target does with the input: the refusal's message, "" if accepted.
std::string replay(const std::string& surface, const std::string& text) {
  if (surface == "scenario") {
    fuzz::InputFile file("scenarios", "fuzz-input.yaml");
    return fuzz::check_scenario(file.write(text), {});
  }
  if (surface == "set") {  // set_fuzzer.cpp: a byte that picks the scenario, then one --set a line
    const char* const scenarios[] = {"scenarios/paper-sim-delay25.yaml"};
    EXPECT_EQ(text.at(0), 0) << "regression inputs of the set target use its first scenario";
    std::vector<std::string> sets;
    std::istringstream lines(text.substr(1));
    for (std::string line; std::getline(lines, line);) {
      if (!line.empty()) sets.push_back(line);
    }
    return fuzz::check_scenario(fuzz::shipped(scenarios[0]), sets);
  }
  if (surface == "urdf") {  // urdf_fuzzer.cpp: "ROOT TIP", then the URDF
    const std::size_t newline = text.find('\n'), space = text.find(' ');
    fuzz::InputFile file("robots", "fuzz-input.urdf");
    try {
      load_urdf_chain(file.write(text.substr(newline + 1)), text.substr(0, space),
                      text.substr(space + 1, newline - space - 1), {0.0, 0.0, -9.81});
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }
  if (surface == "campaign") {
    fuzz::InputFile file("campaigns", "fuzz-input.yaml");
    try {
      campaign::expand_points(campaign::load_campaign(file.write(text)));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  ADD_FAILURE() << "no replay for the surface " << surface;
  return "";
}

TEST(FuzzRegressions, EachIsRefusedNamingItsLimit) {
  for (const Regression& r : kRegressions) {
    SCOPED_TRACE(std::string(r.surface) + "/" + r.input);
    const std::string message = replay(r.surface, read(kRegressionDir / r.surface / r.input));
    EXPECT_NE(message.find(r.expected), std::string::npos) << message;
  }
}

TEST(FuzzRegressions, EveryCheckedInInputIsReplayed) {
  std::set<std::string> listed;
  for (const Regression& r : kRegressions) listed.insert(std::string(r.surface) + "/" + r.input);
  for (const auto& surface : std::filesystem::directory_iterator(kRegressionDir)) {
    for (const auto& input : std::filesystem::directory_iterator(surface.path())) {
      const std::string name = surface.path().filename().string() + "/" + input.path().filename().string();
      EXPECT_TRUE(listed.count(name)) << name << " has no row in kRegressions";
    }
  }
}

}  // namespace
}  // namespace tasksync
