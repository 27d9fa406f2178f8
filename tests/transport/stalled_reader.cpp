// A reader of a run's telemetry and control channels that stops itself (SIGSTOP) once both have
// matched a writer. Stopped, it acknowledges nothing, so a reliable writer's history fills up:
// what transport_test.cpp needs to see a publish find no room. Usage: stalled_reader RUN_ID

#include <signal.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "tasksync/transport/dds_transport.hpp"

int main(int argc, char** argv) {
  using tasksync::transport::Channel;
  if (argc != 2) {
    std::fprintf(stderr, "usage: stalled_reader RUN_ID\n");
    return 2;
  }
  tasksync::transport::DdsOptions o;
  o.run_id = argv[1];
  o.read[static_cast<int>(Channel::kTelemetry)] = true;
  o.read[static_cast<int>(Channel::kControl)] = true;
  // Longer than any test: writers must not forget this reader while it is stopped.
  o.participant_lease = 3600.0;
  tasksync::transport::DdsTransport reader(o);
  // Bounded, so that a test that dies first leaves no reader behind for long.
  for (int tries = 0; tries < 6000; ++tries) {
    if (reader.matched_writers(Channel::kTelemetry) >= 1 && reader.matched_writers(Channel::kControl) >= 1) {
      raise(SIGSTOP);
      return 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::fprintf(stderr, "stalled_reader: no writer matched\n");
  return 1;
}
