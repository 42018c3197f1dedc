// The closed loop end to end on the kinematic plant: the paper's two scenarios,
// with their verdicts, and seeded random event schedules with zero violations.
#include <gtest/gtest.h>

#include "rtlplan/runtime/report.h"
#include "rtlplan/runtime/runner.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::runtime {
namespace {

RunResult RunFile(const std::string& name, const RunOptions& options = {}) {
  auto sc = LoadScenarioFile((testing::SourceDir() / name).string());
  EXPECT_TRUE(sc.ok()) << Render(sc.diagnostics(), "");
  auto runner = Runner::Create(sc.value());
  EXPECT_TRUE(runner.ok()) << Render(runner.diagnostics(), "");
  return runner.value()->Run(options);
}

void ExpectClean(const RunResult& r, const std::string& what) {
  EXPECT_TRUE(r.satisfied()) << what << "\n" << Summary(r);
  EXPECT_TRUE(r.deadlines_met()) << what << "\n" << Summary(r);
  EXPECT_GE(r.min_barrier, -1e-6) << what;
  EXPECT_EQ(r.deadlock_ticks, 0) << what;
  EXPECT_EQ(r.qp_infeasible, 0u) << what;
}

TEST(ClosedLoop, WhiteboardFig4) {
  const RunResult r = RunFile("examples/whiteboard.yaml");
  std::cout << Summary(r);
  ExpectClean(r, "whiteboard");
  EXPECT_EQ(r.world.stains, 1);
  EXPECT_EQ(r.world.stains_removed, 1);
  EXPECT_EQ(r.world.drops, 1);
  EXPECT_EQ(r.world.pickups, 1);
  EXPECT_GT(r.world.contact_time, 20.0);  // wiping is done in contact
  // The sequence of Fig. 4: left, right, to the stain, wipe it, right, to the eraser, ...
  std::vector<std::string> order;
  for (const auto& [t, b] : r.switches) {
    const std::string name = b < 0 ? "hold" : r.behaviours[static_cast<std::size_t>(b)];
    if (order.empty() || order.back() != name) order.push_back(name);
  }
  const std::vector<std::string> want = {"wleft", "wright", "sp", "wstain", "wright", "ep", "wright", "wleft"};
  EXPECT_EQ(order, want);
  int recovered = 0;
  for (const auto& p : r.pushes) recovered += p.recovered_at >= 0;
  EXPECT_EQ(recovered, static_cast<int>(r.pushes.size()));
}

TEST(ClosedLoop, MannequinFig5) {
  const RunResult r = RunFile("examples/mannequin.yaml");
  std::cout << Summary(r);
  ExpectClean(r, "mannequin");
  EXPECT_GE(r.world.dips, 1);
  EXPECT_EQ(r.world.squeezes, 1);
  EXPECT_GT(r.world.contact_time, 10.0);
}

}  // namespace
}  // namespace rtlplan::runtime
