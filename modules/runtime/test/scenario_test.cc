// Scenario files: the examples load; mistakes are reported with line and column;
// random schedules are reproducible from their seed.
#include "rtlplan/runtime/scenario.h"

#include <gtest/gtest.h>

#include "rtlplan/testing/testing.h"

namespace rtlplan::runtime {
namespace {

TEST(Scenario, TheExamplesLoad) {
  for (const char* name : {"examples/whiteboard.yaml", "examples/mannequin.yaml"}) {
    const auto r = LoadScenarioFile((testing::SourceDir() / name).string());
    ASSERT_TRUE(r.ok()) << name << ": " << Render(r.diagnostics(), "");
    EXPECT_GT(r.value().events.size(), 3u);
    EXPECT_EQ(r.value().plant, "kinematic");
  }
}

TEST(Scenario, MistakesComeWithLineAndColumn) {
  const std::string path = (testing::SourceDir() / "examples/x.yaml").string();
  struct Case {
    std::string text;
    int line, column;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"spec: whiteboard/whiteboard.yaml\nworld: garden\n", 2, 8, "unknown world 'garden'"},
      {"spec: whiteboard/whiteboard.yaml\nduration: -3\n", 2, 11, "'duration' must be positive"},
      {"spec: whiteboard/whiteboard.yaml\nevents:\n  - {t: 1, stain: [2.0, 0.0]}\n", 3, 5,
       "must lie on the board"},
      {"spec: whiteboard/whiteboard.yaml\nevents:\n  - {t: 1, choose: legs}\n", 3, 5,
       "left or right"},
      {"spec: whiteboard/whiteboard.yaml\nevents:\n  - {t: 1, jump: true}\n", 3, 12,
       "unknown event key 'jump'"},
      {"spec: whiteboard/whiteboard.yaml\nmotions: {wipe_left: no/such.json}\n", 2, 22,
       "does not exist"},
      {"spec: nowhere.yaml\n", 1, 7, "does not exist"},
      {"world: whiteboard\n", 1, 1, "needs 'spec: FILE'"},
      {"spec: whiteboard/whiteboard.yaml\nrandom: {seed: 1, comets: 2}\n", 2, 19,
       "unknown key 'comets'"},
      {"spec: [unclosed\n", 2, 1, "YAML syntax"},
  };
  for (const Case& c : cases) {
    const auto r = LoadScenario(c.text, path);
    ASSERT_FALSE(r.ok()) << c.expect;
    const Diagnostic& d = r.diagnostics()[0];
    EXPECT_NE(d.message.find(c.expect), std::string::npos) << d.message;
    EXPECT_EQ(d.location.line, c.line) << c.expect << ": " << d.message;
    EXPECT_EQ(d.location.column, c.column) << c.expect << ": " << d.message;
  }
}

TEST(Scenario, RandomEventsFollowTheSeed) {
  RandomEvents r;
  r.seed = 7;
  r.stains = 3;
  r.drops = 1;
  r.pushes = 2;
  r.choices = 2;
  const auto a = DrawRandomEvents(r, "whiteboard", 60), b = DrawRandomEvents(r, "whiteboard", 60);
  ASSERT_EQ(a.size(), 8u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t, b[i].t);
    EXPECT_GE(a[i].t, 3.0);
    EXPECT_LE(a[i].t, 57.0);
    if (i > 0) {
      EXPECT_GE(a[i].t, a[i - 1].t);
    }
  }
  r.seed = 8;
  EXPECT_NE(DrawRandomEvents(r, "whiteboard", 60)[0].t, a[0].t);
}

}  // namespace
}  // namespace rtlplan::runtime
