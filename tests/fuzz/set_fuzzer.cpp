// libFuzzer target over `--set` (docs/reliability.md, "Hostile input"): `tasksync check SCENARIO
// --set A --set B ...` over a shipped scenario, as fuzz_check.hpp checks it. Input: one byte that
// picks the scenario (modulo the shipped ones), then the assignments, one a line
// ("topology.rows=16"), as the CLI's repeated --set passes them to load_scenario.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_check.hpp"
#include "fuzz_files.hpp"

namespace {

/// The shipped scenarios an input may pick, the blocks of the reader between them: fleets and
/// topologies, URDF plants, the operator, jitter buffers and traces, the failure policy.
const char* const kScenarios[] = {
    "scenarios/paper-sim-delay25.yaml",          "scenarios/paper-sim-delay25-jitter.yaml",
    "scenarios/fleet-ring-16.yaml",              "scenarios/urdf-fleet-delay25.yaml",
    "scenarios/urdf-table1-lumped-delay25.yaml", "scenarios/operator-target.yaml",
    "scenarios/operator-force.yaml",             "scenarios/omni-experiment-delay25.yaml",
    "scenarios/fault-split-ring.yaml",           "scenarios/fault-partition-link.yaml",
};
constexpr std::size_t kScenarioCount = sizeof(kScenarios) / sizeof(kScenarios[0]);

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string scenario = tasksync::fuzz::shipped(kScenarios[data[0] % kScenarioCount]);
  std::vector<std::string> sets;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  for (std::size_t begin = 0; begin <= text.size();) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    if (end > begin) sets.emplace_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  tasksync::fuzz::check_scenario(scenario, sets);
  return 0;
}
