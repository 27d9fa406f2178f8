// libFuzzer target over the scenario loader (docs/reliability.md, "Hostile input"): the input is
// a scenario file's text, written where the shipped scenarios are (fuzz_files.hpp) so that its
// `extends`, URDF, trace and script references reach shipped files, then checked as `tasksync
// check FILE` checks it (fuzz_check.hpp). Seeds: every shipped scenario and campaign
// (tests/fuzz/scenario_seeds.sh); dictionary: every key the scenario library declares
// (scenario_dict.cpp).

#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static tasksync::fuzz::InputFile input("scenarios", "fuzz-input.yaml");
  const std::string& file = input.write({reinterpret_cast<const char*>(data), size});
  tasksync::fuzz::check_scenario(file, {});
  return 0;
}
