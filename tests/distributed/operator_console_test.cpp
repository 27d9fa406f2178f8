// OperatorConsole: the coordinator's parse of the live page's frames, each reason counted.

#include "tasksync/distributed/operator_console.hpp"

#include <gtest/gtest.h>

#include "../runtime/run_helpers.hpp"

namespace tasksync {
namespace {

class OperatorConsoleTest : public ::testing::Test {
 protected:
  const Scenario scenario_ = load_scenario(test::scenario_path("operator-target.yaml"));
  OperatorConsole console_{scenario_};
};

TEST_F(OperatorConsoleTest, AcceptsAFrameAndStampsIt) {
  ASSERT_TRUE(console_.submit(R"({"type":"operator","target":[1.25,0.75],"active":true})"));
  const auto c = console_.next(1.5, 42);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->seq, 0);
  EXPECT_EQ(c->send_time, 1.5);
  EXPECT_EQ(c->wall_send_ns, 42);
  EXPECT_TRUE(c->active);
  EXPECT_EQ(c->target, Eigen::Vector2d(1.25, 0.75));
  EXPECT_FALSE(console_.next(2.0, 43));  // nothing pending
  // A release needs no target: it carries the last one.
  ASSERT_TRUE(console_.submit(R"({"type":"operator","active":false})"));
  const auto release = console_.next(2.0, 43);
  ASSERT_TRUE(release);
  EXPECT_EQ(release->seq, 1);
  EXPECT_FALSE(release->active);
  EXPECT_EQ(release->target, Eigen::Vector2d(1.25, 0.75));
}

// 1000 frames in 1 s against operator-target's limits.rate of 100/s: one command per 10 ms goes
// out, the newest, and the ones it replaced are counted; the last frame (here a release) is never
// lost, it waits for its turn.
TEST_F(OperatorConsoleTest, ABurstCostsOneCommandPerPeriodAndTheNewestGoesOut) {
  ASSERT_EQ(scenario_.operator_spec.rate, 100.0);
  std::vector<OperatorCommand> sent;
  constexpr int kFrames = 1000;
  for (int k = 0; k < kFrames; ++k) {
    const std::string frame = k + 1 == kFrames ? R"({"type":"operator","active":false})"
                                               : R"({"type":"operator","target":[1,)" + std::to_string(k) +
                                                     R"(],"active":true})";
    ASSERT_TRUE(console_.submit(frame));
    if (auto c = console_.next(1e-3 * k, k)) sent.push_back(*c);
  }
  // Sent at t = 0, 0.01, ..., 0.99: the frames k = 0, 10, ..., 990; frame 999 waits.
  ASSERT_EQ(sent.size(), 100u);
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(sent[i].seq, static_cast<long>(i));
    EXPECT_EQ(sent[i].target[1], 10.0 * static_cast<double>(i)) << i;
  }
  EXPECT_FALSE(console_.next(0.995, 0));  // within the period
  const auto last = console_.next(1.0, 0);
  ASSERT_TRUE(last);
  EXPECT_FALSE(last->active);
  EXPECT_EQ(last->target[1], 998.0);  // the release carries the last target
  EXPECT_EQ(console_.superseded(), kFrames - 101);
  const nlohmann::json summary = console_.summary();
  EXPECT_EQ(summary["frames"], kFrames);
  EXPECT_EQ(summary["frames_sent"], 101);
  EXPECT_EQ(summary["frames_superseded"], kFrames - 101);
}

TEST_F(OperatorConsoleTest, RejectsBadFramesByReason) {
  const char* bad[] = {
      "not json",                                                      // malformed
      "[1, 2]",                                                        // malformed
      R"({"type":"status","target":[1,1],"active":true})",            // wrong_type
      R"({"type":"operator","target":[1,1],"active":"yes"})",         // bad_active
      R"({"type":"operator","target":[1,1]})",                        // bad_active
      R"({"type":"operator","target":[1,1,1],"active":true})",        // wrong_dimension
      R"({"type":"operator","target":[1,"x"],"active":true})",        // wrong_dimension
      R"({"type":"operator","active":true})",                          // wrong_dimension
      R"({"type":"operator","target":[1e999,1],"active":true})",      // malformed: beyond double
  };
  for (const char* frame : bad) EXPECT_FALSE(console_.submit(frame)) << frame;
  EXPECT_EQ(console_.frames(), 9);
  EXPECT_EQ(console_.rejected(FrameReject::kMalformed), 3);
  EXPECT_EQ(console_.rejected(FrameReject::kWrongType), 1);
  EXPECT_EQ(console_.rejected(FrameReject::kBadActive), 2);
  EXPECT_EQ(console_.rejected(FrameReject::kWrongDimension), 3);
  // Rejected frames use no sequence number.
  ASSERT_TRUE(console_.submit(R"({"type":"operator","target":[1,1],"active":true})"));
  const auto good = console_.next(0.0, 1);
  ASSERT_TRUE(good);
  EXPECT_EQ(good->seq, 0);
  EXPECT_EQ(console_.summary()["frames_sent"], 1);
}

}  // namespace
}  // namespace tasksync
