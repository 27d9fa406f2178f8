// libFuzzer target over the campaign loader and planner (docs/reliability.md, "Hostile input"):
// a campaign file's text, written where the shipped campaigns are (fuzz_files.hpp), through what
// `tasksync sweep` does before it runs anything: load_campaign, expand_points (each point's
// scenario resolved and loaded for its run id) and make_plan. A refusal is ConfigError; any other
// exception escapes and is a finding, as is a plan that does not list each point once.

#include <cstdint>
#include <set>
#include <string_view>

#include "fuzz_files.hpp"
#include "tasksync/campaign/campaign.hpp"
#include "tasksync/campaign/plan.hpp"
#include "tasksync/scenario/config_node.hpp"

namespace {

/// Grids larger than this are loaded but not planned here: each point loads its scenario (up to
/// 10 s under the sanitizers for a URDF fleet), so more would pass the per-input time limit. The
/// campaign's own points limit belongs to the campaign loader (issue 27, item 2).
constexpr std::size_t kMaxFuzzPoints = 8;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tasksync::campaign;
  using tasksync::fuzz::require;
  static tasksync::fuzz::InputFile input("campaigns", "fuzz-input.yaml");
  const std::string& file = input.write({reinterpret_cast<const char*>(data), size});
  try {
    const Campaign c = load_campaign(file);
    std::size_t points = static_cast<std::size_t>(c.repeat);
    for (const Axis& a : c.axes) {
      require(!a.keys.empty() && !a.values.empty(), "an axis with keys and values");
      for (const auto& entry : a.values) require(entry.size() == a.keys.size(), "one value per key of an axis");
      points = a.values.size() > kMaxFuzzPoints ? kMaxFuzzPoints + 1 : points * a.values.size();
      if (points > kMaxFuzzPoints) return 0;
    }
    if (points > kMaxFuzzPoints) return 0;
    const Plan plan = make_plan(c, expand_points(c));
    require(plan.points.size() == points, "one point per grid cell and repeat");
    std::set<std::string> ids;
    for (const Point& p : plan.points) {
      require(ids.insert(p.run_id).second, "distinct run ids");
      require(plan.find(p.run_id) == &p, "each point found by its run id");
    }
  } catch (const tasksync::ConfigError&) {
  }
  return 0;
}
