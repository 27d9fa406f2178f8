// libFuzzer target over the URDF loader (docs/reliability.md, "Hostile input"): XML text to a
// serial chain through load_urdf_chain, the one entry point the scenario loader uses (urdfdom's
// parse, the tree check, the walk, kdl_parser's tree and the mass-matrix check). Input: a first
// line "ROOT TIP" naming the chain's end links, then the URDF text, written to a file of this
// process's own. A refusal is std::invalid_argument naming the file; any other exception escapes
// and is a finding, as is an accepted chain that is not finite or has a joint count the arms
// cannot take.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_files.hpp"
#include "tasksync/plant/urdf_chain.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static tasksync::fuzz::InputFile input("robots", "fuzz-input.urdf");
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::size_t newline = text.find('\n');
  if (newline == std::string_view::npos) return 0;
  const std::string_view ends = text.substr(0, newline);
  const std::size_t space = ends.find(' ');
  if (space == std::string_view::npos) return 0;
  const std::string root(ends.substr(0, space)), tip(ends.substr(space + 1));
  const std::string& file = input.write(text.substr(newline + 1));
  try {
    const tasksync::UrdfChain chain = tasksync::load_urdf_chain(file, root, tip, {0.0, 0.0, -9.81});
    const int n = chain.chain.dof();
    bool finite = chain.chain.tip.allFinite();
    for (const tasksync::ChainBody& b : chain.chain.bodies) {
      finite = finite && b.inertia.allFinite() && b.axis.allFinite() && b.origin.allFinite() && b.rotation.allFinite();
    }
    if (n < 1 || n > tasksync::kMaxDof || static_cast<int>(chain.kdl.getNrOfJoints()) != n || !finite) {
      std::fprintf(stderr, "urdf_fuzzer: accepted a chain of %d joints (KDL: %u), finite: %d\n", n,
                   chain.kdl.getNrOfJoints(), finite);
      std::abort();
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
