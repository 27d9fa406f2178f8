// libFuzzer target over the operator console's WebSocket frames (docs/reliability.md, "Hostile
// input"): OperatorConsole::submit and next, as the coordinator calls them for each text frame of
// the live page (and for each line of an operator script). Input: one byte that picks the scenario (a 2-D
// and a 3-D task space), then frames one a line; a frame longer than the status server's
// read_message_max (StatusServer::kMaxClientFrame) never reaches submit, as Beast ends the session.
// Besides what the sanitizers catch, it aborts when a frame is neither sent, superseded, pending
// nor counted as rejected, or a command does not carry m finite numbers in sequence.

#include <cmath>
#include <cstdint>
#include <string_view>

#include "fuzz_files.hpp"
#include "tasksync/distributed/operator_console.hpp"
#include "tasksync/distributed/status_server.hpp"

namespace {

using namespace tasksync;
using fuzz::require;

const Scenario& scenario(int which) {
  static const Scenario planar = load_scenario(fuzz::shipped("scenarios/operator-target.yaml"));
  static const Scenario spatial = load_scenario(fuzz::shipped("scenarios/urdf-fleet-delay25.yaml"));
  return which == 0 ? planar : spatial;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const Scenario& s = scenario(data[0] % 2);
  const int m = s.trajectory.dim();
  OperatorConsole console(s);
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  long frames = 0, commands = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view frame = text.substr(begin, end - begin);
    begin = end + 1;
    if (frame.size() > StatusServer::kMaxClientFrame) continue;
    ++frames;
    console.submit(frame);
    // Frames 1 ms apart against the leader's rate: some go out (the newest valid one, which may
    // have come before this frame), the others are superseded.
    const std::optional<OperatorCommand> c = console.next(0.001 * frames, 1'700'000'000'000'000'000 + frames);
    if (!c) continue;
    require(c->seq == commands, "commands numbered in sequence");
    require(c->target.size() == m && c->target.allFinite(), "a target of m finite numbers");
    ++commands;
  }
  long rejected = 0;
  for (int r = 0; r < static_cast<int>(FrameReject::kCount); ++r) rejected += console.rejected(static_cast<FrameReject>(r));
  const long pending = console.next(1e9, 0).has_value() ? 1 : 0;  // the newest waits for its turn, never lost
  require(console.frames() == frames && commands + pending + console.superseded() + rejected == frames,
          "every frame sent, superseded, pending or counted as rejected");
  const nlohmann::json summary = console.summary();
  require(summary["frames_sent"] == commands + pending, "summary.json's frames_sent the commands");
  return 0;
}
