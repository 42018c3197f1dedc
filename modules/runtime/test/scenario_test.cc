// Scenario files: the examples load; mistakes are reported with line and column;
// random schedules are reproducible from their seed.
#include "rtlplan/runtime/scenario.h"

#include "rtlplan/runtime/runner.h"
#include "rtlplan/runtime/scene_file.h"
#include "rtlplan/sim/scene_world.h"

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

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

std::vector<yaml::YamlOverride> Overrides(std::initializer_list<const char*> texts) {
  std::vector<yaml::YamlOverride> out;
  std::vector<Diagnostic> bad;
  for (const char* t : texts) {
    auto o = yaml::ParseOverride(t, bad);
    EXPECT_TRUE(o.has_value()) << t << ": " << Render(bad, "");
    if (o) out.push_back(std::move(*o));
  }
  return out;
}

TEST(Scenario, OverridesSetValuesOfTheScenarioItsSceneAndItsSpec) {
  const std::string path = (testing::SourceDir() / "examples/whiteboard.yaml").string();
  const auto plain = LoadScenarioFile(path);
  ASSERT_TRUE(plain.ok());
  const auto r = LoadScenarioFile(
      path, Overrides({"random.push=4", "random.seed=9", "duration=55", "events.3.push=[0, -30, 0]",
                       "scene:random.push.force=[30, 40]", "scene:observations.stain.latency=0.25",
                       "spec:controllable.sp.speed=0.3"}));
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), "");
  const Scenario& sc = r.value();
  EXPECT_EQ(sc.random.push, 4);  // added: the file has no random: section
  EXPECT_EQ(sc.random.seed, 9u);
  EXPECT_EQ(sc.duration, 55.0);
  ASSERT_GE(sc.scripted.size(), 4u);
  EXPECT_EQ(sc.scripted[3].force, Vec3(0, -30, 0));
  EXPECT_EQ(sc.scene.random.push_force[0], 30.0);
  EXPECT_EQ(sc.scene.random.push_force[1], 40.0);
  int pushes = 0;
  for (const sim::WorldEvent& e : sc.events) {
    if (e.kind != sim::WorldEvent::Kind::kPush || e.t == sc.scripted[3].t) continue;
    ++pushes;
    EXPECT_GE(e.force.head<2>().norm(), 30.0 - 1e-9);
  }
  EXPECT_EQ(pushes, 4);
  EXPECT_EQ(sc.overrides.size(), 7u);
  // Without overrides, the same file as before.
  EXPECT_EQ(plain.value().random.push, 0);
  EXPECT_EQ(plain.value().duration, 60.0);
  // The spec's overrides reach the spec when the runner loads it.
  const auto bad_spec = LoadScenarioFile(path, Overrides({"spec:controllable.sp.speed=-1"}));
  ASSERT_TRUE(bad_spec.ok());
  const auto runner = Runner::Create(bad_spec.value());
  ASSERT_FALSE(runner.ok());
  EXPECT_EQ(runner.diagnostics().at(0).source, "--set spec:controllable.sp.speed=-1");
  // A key the spec would only warn about refuses an override: it would change nothing.
  const auto typo = LoadScenarioFile(path, Overrides({"spec:controllable.sp.sped=0.1"}));
  ASSERT_TRUE(typo.ok());
  const auto refused = Runner::Create(typo.value());
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.diagnostics().at(0).message.find("an override must take effect"),
            std::string::npos)
      << refused.diagnostics().at(0).message;
  EXPECT_TRUE(Runner::Create(sc).ok());
}

TEST(Scenario, AMistakeInAnOverrideIsPlacedInTheOverride) {
  const std::string path = (testing::SourceDir() / "examples/whiteboard.yaml").string();
  struct Case {
    const char* text;
    int column;
    const char* expect;
  };
  for (const Case& c : std::vector<Case>{
           {"random.push=abc", 19, "'push' must be a whole number"},
           {"random.pushy=3", 7, "unknown key 'pushy'"},
           {"events.9.t=3", 7, "a list of 5 items"},
           {"name.x=3", 7, "'name' is a single value"},
           {"events.1.t=[3", 20, "YAML syntax"},
           {"duration=-4", 16, "'duration' must lie in [0, 3600] s"},
           {"scene:observations.stain.latency=99", 40, "'latency' must lie in [0, 60]"},
           {"events.3.t=70", 18, "the event comes after the end of the episode"},
       }) {
    const auto r = LoadScenarioFile(path, Overrides({c.text}));
    ASSERT_FALSE(r.ok()) << c.text;
    bool found = false;
    for (const Diagnostic& d : r.diagnostics()) {
      if (d.source != std::string("--set ") + c.text) continue;
      found = true;
      EXPECT_EQ(d.location.line, 1) << c.text;
      EXPECT_EQ(d.location.column, c.column) << c.text << ": " << d.message;
      EXPECT_NE(d.message.find(c.expect), std::string::npos) << c.text << ": " << d.message;
    }
    EXPECT_TRUE(found) << c.text << ": " << Render(r.diagnostics(), "");
  }
  // Malformed overrides are refused before any file is read.
  for (const char* text :
       {"random.push", "=3", "random..push=3", "random.push=", "a b=1", "random.push=1\n2"}) {
    std::vector<Diagnostic> bad;
    EXPECT_FALSE(yaml::ParseOverride(text, bad).has_value()) << text;
    ASSERT_EQ(bad.size(), 1u) << text;
    EXPECT_EQ(bad[0].source.rfind("--set ", 0), 0u);
  }
  std::vector<Diagnostic> bad;
  EXPECT_FALSE(yaml::ParseOverride(std::string(5000, 'a') + "=1", bad).has_value());
}

// A scenario made of another: base: FILE and set: (a falsification's worst case).
TEST(Scenario, ABaseScenarioWithValuesSetLoadsAsTheOverridesDo) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("rtlplan_derived_scenario_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string base = (testing::SourceDir() / "examples/whiteboard.yaml").string();
  const std::string derived = (dir / "worst.yaml").string();
  {
    std::ofstream f(derived);
    f << "name: pushed\nbase: " << base
      << "\nset:\n  random.push: 2\n  random.seed: 5\n  scene:random.push.force: [30, 40]\n";
  }
  const auto d = LoadScenarioFile(derived);
  ASSERT_TRUE(d.ok()) << Render(d.diagnostics(), "");
  const auto o = LoadScenarioFile(
      base, Overrides({"random.push=2", "random.seed=5", "scene:random.push.force=[30, 40]"}));
  ASSERT_TRUE(o.ok());
  EXPECT_EQ(d.value().name, "pushed");
  EXPECT_EQ(d.value().source, derived);
  ASSERT_EQ(d.value().events.size(), o.value().events.size());
  for (std::size_t i = 0; i < o.value().events.size(); ++i) {
    EXPECT_EQ(d.value().events[i].t, o.value().events[i].t);
    EXPECT_EQ(d.value().events[i].force, o.value().events[i].force);
  }
  // Overrides from outside come after the file's own.
  const auto later = LoadScenarioFile(derived, Overrides({"random.push=1"}));
  ASSERT_TRUE(later.ok());
  EXPECT_EQ(later.value().random.push, 1);
  // Only name and set go with base; a loop of bases ends.
  struct Case {
    std::string text;
    const char* expect;
  };
  for (const Case& c : std::vector<Case>{
           {"base: " + base + "\nevents: []\n", "unknown key 'events'"},
           {"base: nowhere.yaml\n", "does not exist"},
           {"base: loop.yaml\n", "more than 4 times"},
           {"base: " + base + "\nset: [a]\n", "'set' maps KEY.PATH"},
           {"base: " + base + "\nset: {random.bogus: 1}\n", "unknown key 'bogus'"},
       }) {
    const std::string path = (dir / "loop.yaml").string();
    std::ofstream(path) << c.text;
    const auto r = LoadScenarioFile(path);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(Render(r.diagnostics(), "").find(c.expect), std::string::npos)
        << c.text << ": " << Render(r.diagnostics(), "");
  }
}

TEST(Scenario, MistakesComeWithLineAndColumn) {
  const std::string path = (testing::SourceDir() / "examples/x.yaml").string();
  struct Case {
    std::string text;
    int line, column;
    std::string expect;
  };
  const std::string head = "spec: whiteboard/whiteboard.yaml\nscene: whiteboard/scene.yaml\n";
  const std::vector<Case> cases = {
      {"spec: whiteboard/whiteboard.yaml\nworld: garden\n", 2, 8, "'world' is gone"},
      {"spec: whiteboard/whiteboard.yaml\nscene: no/such.yaml\n", 2, 8, "does not exist"},
      {"spec: whiteboard/whiteboard.yaml\n", 1, 1, "needs 'scene: FILE'"},
      {head + "duration: -3\n", 3, 11, "'duration' must lie in [0, 3600] s"},
      {head + "duration: .nan\n", 3, 11, "'duration' must be a number"},
      {head + "duration: 100000\n", 3, 11, "must lie in [0, 3600]"},
      {head + "start: [0, .nan, 0, -2, 0, 2, 0.8]\n", 3, 12, "'start' must be a number"},
      {head + "start: [0, 0, 0, 0, 0, 2, 0.8]\n", 3, 18,
       "joint 4 of 'start' is outside the Panda's limits"},
      {head + "events:\n  - {t: 1, push: [0, .inf, 0]}\n", 4, 22, "'push' must be a number"},
      {head + "events:\n  - {t: 1, stain: [0.4, 0.1], push: [0, 9, 0]}\n", 4, 31,
       "an event does one thing"},
      {head + "random: {stain: 1000000000}\n", 3, 17, "'stain' must lie in [0, 1000]"},
      {head + "random: {stains: 3}\n", 3, 10, "unknown key 'stains'"},
      {head + "random: {seed: -2}\n", 3, 16, "'seed' must lie in"},
      {head + "random: {enter: 2}\n", 3, 17, "the scene's 'random:' section does not say how"},
      {head + "name: a\nname: b\n", 4, 1, "key 'name' is given twice"},
      {head + "---\nname: b\n", 4, 1, "a second YAML document"},
      {"spec: /dev/zero\n", 1, 7, "is a device, not a regular file"},
      // A motion bound to the model's plot loaded the .json beside it;
      // a FIFO or a device named as a model "does not exist".
      {head + "motions: {wipe_left: models/wipe_left.svg}\n", 3, 22,
       "'" + (testing::SourceDir() / "examples/models/wipe_left.svg").string() +
           "' is not a model file"},
      {head + "motions: {wipe_left: /dev/null/x.json}\n", 3, 22,
       "does not exist (a part of its path is not a directory)"},
      {head + "events:\n  - {t: 1, stain: [2.0, 0.0]}\n", 4, 12, "a stain must lie on the board"},
      {head + "events:\n  - {t: 1, choose: legs}\n", 4, 12,
       "no choice of the scene has the option 'legs'"},
      {head + "events:\n  - {t: 1, set: back}\n", 4, 12, "no flag 'back'"},
      {head + "events:\n  - {t: 1, enter: person}\n", 4, 12, "no person 'person'"},
      {head + "events:\n  - {t: 1, jump: true}\n", 4, 12, "unknown event key 'jump'"},
      {head + "events:\n  - {t: 1, choose: left, radius: 3}\n", 4, 26,
       "'choose' takes no 'radius'"},
      {head + "motions: {wipe_left: no/such.json}\n", 3, 22, "does not exist"},
      {"spec: nowhere.yaml\n", 1, 7, "does not exist"},
      {"scene: whiteboard/scene.yaml\n", 1, 1, "needs 'spec: FILE'"},
      {head + "random: {seed: 1, comets: 2}\n", 3, 19, "unknown key 'comets'"},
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

// A model that is a FIFO or a link to /dev/urandom exists; it is said what
// it is (and never opened).
TEST(Scenario, AModelThatIsNotARegularFileIsNamedAsSuch) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("rtlplan_scenario_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ASSERT_EQ(mkfifo((dir / "fifo.json").c_str(), 0600), 0);
  std::filesystem::create_symlink("/dev/urandom", dir / "random.json");
  const std::string path = (testing::SourceDir() / "examples/x.yaml").string();
  const std::string head = "spec: whiteboard/whiteboard.yaml\nscene: whiteboard/scene.yaml\n";
  for (const auto& [model, says] :
       {std::pair{"fifo.json", "is a FIFO (a named pipe), not a regular file"},
        std::pair{"random.json", "is a device, not a regular file"}}) {
    const auto r =
        LoadScenario(head + "motions: {wipe_left: " + (dir / model).string() + "}\n", path);
    ASSERT_FALSE(r.ok()) << model;
    EXPECT_NE(r.diagnostics()[0].message.find(says), std::string::npos)
        << r.diagnostics()[0].message;
  }
  std::filesystem::remove_all(dir);
}

TEST(Scenario, RandomEventsFollowTheSeed) {
  const auto scene =
      LoadSceneFile((testing::SourceDir() / "examples/whiteboard/scene.yaml").string());
  ASSERT_TRUE(scene.ok()) << Render(scene.diagnostics(), "");
  RandomEvents r;
  r.seed = 7;
  r.stain = 3;
  r.drop = 1;
  r.push = 2;
  r.choose = 2;
  const auto a = DrawRandomEvents(r, scene.value(), 60), b = DrawRandomEvents(r, scene.value(), 60);
  ASSERT_EQ(a.size(), 8u);
  const auto world = sim::MakeSceneWorld(scene.value());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t, b[i].t);
    EXPECT_GE(a[i].t, 3.0);
    EXPECT_LE(a[i].t, 45.0);  // the last quarter is left alone
    if (i > 0) {
      EXPECT_GE(a[i].t, a[i - 1].t);
    }
    std::string why;
    EXPECT_TRUE(world->Accepts(a[i], why)) << why;  // every draw is an event the scene takes
  }
  r.seed = 8;
  EXPECT_NE(DrawRandomEvents(r, scene.value(), 60)[0].t, a[0].t);
}

// Random flags that stay up until the robot clears them, flags lowered after a drawn
// hold, visits that end after a drawn stay, and moves of a person's hand within a box.
TEST(Scenario, RandomSetsStaysAndMovesFollowTheScene) {
  std::string text;
  {
    std::ifstream in(testing::SourceDir() / "examples/mannequin/scene.yaml");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t cut = text.find("random:");
  ASSERT_NE(cut, std::string::npos);
  text = text.substr(0, cut);
  // A second flag, a hand on the person, and the random section under test.
  text.replace(text.find("flags:\n"), 7, "flags:\n  hot: false\n");
  text.replace(text.find("      body: {sphere"), 0,
               "      hand: {sphere: {center: [0.7, 0.2, 0.3], radius: 0.05}}\n");
  text += R"(random:
  set:
    - {flag: back, hold: none}
    - {flag: hot, hold: [1, 2]}
  enter: {person: person, stay: [3, 4]}
  move:
    - {body: person/hand, min: [0.5, -0.1, 0.2], max: [0.6, 0.1, 0.4], duration: [0.5, 1]}
)";
  const auto scene = LoadScene(text, "scene.yaml");
  ASSERT_TRUE(scene.ok()) << Render(scene.diagnostics(), text);
  RandomEvents r;
  r.seed = 3;
  r.set = 4;
  r.enter = 3;
  r.move = 5;
  const auto events = DrawRandomEvents(r, scene.value(), 600);
  const auto world = sim::MakeSceneWorld(scene.value());
  int back_up = 0, back_down = 0, hot_up = 0, hot_down = 0, enters = 0, leaves = 0, moves = 0;
  std::vector<double> hot_on, enter_at;
  for (const sim::WorldEvent& e : events) {
    std::string why;
    EXPECT_TRUE(world->Accepts(e, why)) << why;
    using K = sim::WorldEvent::Kind;
    if (e.kind == K::kSet && e.name == "back") (e.flag ? back_up : back_down)++;
    if (e.kind == K::kSet && e.name == "hot") {
      if (e.flag) {
        ++hot_up;
        hot_on.push_back(e.t);
      } else {
        // Lowered 1-2 s after the rise it belongs to (the draws come in pairs).
        ++hot_down;
        ASSERT_FALSE(hot_on.empty());
        EXPECT_GE(e.t - hot_on.back(), 1.0);
        EXPECT_LE(e.t - hot_on.back(), 2.0);
      }
    }
    if (e.kind == K::kEnter) {
      ++enters;
      enter_at.push_back(e.t);
    }
    if (e.kind == K::kLeave) {
      ++leaves;
      ASSERT_FALSE(enter_at.empty());
      EXPECT_GE(e.t - enter_at.back(), 3.0);
      EXPECT_LE(e.t - enter_at.back(), 4.0);
    }
    if (e.kind == K::kMove) {
      ++moves;
      EXPECT_EQ(e.name, "person/hand");
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(e.position[a], (a == 0 ? 0.5 : a == 1 ? -0.1 : 0.2));
        EXPECT_LE(e.position[a], (a == 0 ? 0.6 : a == 1 ? 0.1 : 0.4));
      }
      EXPECT_GE(e.duration, 0.5);
      EXPECT_LE(e.duration, 1.0);
    }
  }
  EXPECT_EQ(back_up, 4);
  EXPECT_EQ(back_down, 0);  // held until a reach clears it
  EXPECT_EQ(hot_up, 4);
  EXPECT_EQ(hot_down, 4);
  EXPECT_EQ(enters, 3);
  EXPECT_EQ(leaves, 3);
  EXPECT_EQ(moves, 5);
}

}  // namespace
}  // namespace rtlplan::runtime

#include <filesystem>
#include <fstream>

#include "rtlplan/runtime/runner.h"

namespace rtlplan::runtime {
namespace {

// Problems found when a scenario meets its spec and world used to name the
// scenario file with no line; an unused motion binding went unnoticed.
TEST(Runner, ProblemsBetweenTheScenarioAndItsSpecArePlaced) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rtlplan_runner_places_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string models = (testing::SourceDir() / "examples/models").string();
  std::ofstream(dir / "spec.yaml") << "uncontrollable:\n"
                                      "  smoke: not in the world\n"
                                      "controllable:\n"
                                      "  wl: {motion: wipe_left}\n"
                                      "  go: {reach: nowhere}\n"
                                      "formula: G(smoke -> go) & G(!smoke -> wl)\n";
  std::ofstream(dir / "scenario.yaml")
      << "spec: spec.yaml\n"
         "scene: "
      << (testing::SourceDir() / "examples/whiteboard/scene.yaml").string()
      << "\n"
         "motions:\n"
         "  wipe_left: "
      << models
      << "/wipe_left.json\n"
         "  wipe_rihgt: "
      << models << "/wipe_right.json\n";
  const auto sc = LoadScenarioFile((dir / "scenario.yaml").string());
  ASSERT_TRUE(sc.ok()) << Render(sc.diagnostics(), "");
  const auto r = Runner::Create(sc.value());
  ASSERT_FALSE(r.ok());
  const std::vector<Diagnostic>& d = r.diagnostics();
  auto find = [&](const std::string& fragment) -> const Diagnostic* {
    for (const Diagnostic& x : d) {
      if (x.message.find(fragment) != std::string::npos) return &x;
    }
    return nullptr;
  };
  const Diagnostic* smoke = find("observes 'smoke'");
  ASSERT_NE(smoke, nullptr);
  EXPECT_EQ(smoke->location.line, 2);
  EXPECT_NE(smoke->source.find("spec.yaml"), std::string::npos);
  const Diagnostic* go = find("reaches 'nowhere'");
  ASSERT_NE(go, nullptr);
  EXPECT_EQ(go->location.line, 5);
  const Diagnostic* unused = find("motion 'wipe_rihgt' is bound but no behaviour");
  ASSERT_NE(unused, nullptr);
  EXPECT_EQ(unused->severity, Severity::kWarning);
  EXPECT_EQ(unused->location.line, 5);
  EXPECT_NE(unused->source.find("scenario.yaml"), std::string::npos);
  // The rendering reads each file for its caret line.
  const std::string text = RenderFromFiles(d);
  EXPECT_NE(text.find("  smoke: not in the world"), std::string::npos) << text;
}

}  // namespace
}  // namespace rtlplan::runtime
