// The closed loop allocates nothing once it runs: every tick of both scenarios —
// planner, motion planner, output stage, plant, world, events, log — is
// allocation-free (everything is sized before the first tick).
#include <gtest/gtest.h>

#include <optional>

#include "rtlplan/runtime/runner.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::runtime {
namespace {

TEST(Runner, TheLoopDoesNotAllocate) {
  for (const char* file : {"examples/whiteboard.yaml", "examples/mannequin.yaml"}) {
    auto sc = LoadScenarioFile((testing::SourceDir() / file).string());
    ASSERT_TRUE(sc.ok());
    auto runner = Runner::Create(sc.value());
    ASSERT_TRUE(runner.ok());
    RunOptions warm;
    warm.duration = 2.0;
    runner.value()->Run(warm);  // warm-up: the planner's lazy tables
    std::uint64_t in_loop = 0;
    std::optional<testing::AllocationGuard> guard;
    RunOptions o;
    o.loop_hook = [&](bool start) {
      if (start) {
        guard.emplace();
      } else {
        in_loop = guard->count();
        guard.reset();
      }
    };
    const RunResult r = runner.value()->Run(o);
    EXPECT_EQ(in_loop, 0u) << file;
    EXPECT_GT(r.switches.size(), 3u) << file;  // the episode did things
  }
}

}  // namespace
}  // namespace rtlplan::runtime
