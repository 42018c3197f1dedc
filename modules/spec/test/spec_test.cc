#include "rtlplan/spec/spec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "rtlplan/logic/printer.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::spec {
namespace {

TEST(Spec, LoadsTheHotPanExample) {
  Result<Spec> r = LoadSpecFile((testing::SourceDir() / "examples/hot_pan/hot_pan.yaml").string());
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), "");
  const Spec& s = r.value();
  EXPECT_EQ(s.task, "hot pan");
  ASSERT_EQ(s.observations.size(), 1u);
  EXPECT_EQ(s.observations[0].description, "the pan is hot");
  ASSERT_EQ(s.behaviours.size(), 2u);
  EXPECT_EQ(s.behaviours[0].motion, "stir");
  EXPECT_TRUE(s.behaviours[1].durative());
  EXPECT_EQ(s.behaviours[1].reach.target, "button");
  EXPECT_DOUBLE_EQ(s.behaviours[1].reach.epsilon, 0.02);
  EXPECT_EQ(s.fallback, -1);
  EXPECT_EQ(logic::ToString(s.full_formula),
            "G(hot -> stir) & G(!hot -> Fpress) & G(press & !stir | !press & stir)");
  EXPECT_TRUE(CheckGrammar(s).all_in_fragment());
}

TEST(Spec, ErrorsPointIntoTheFile) {
  const std::string text =
      "task: t\n"
      "uncontrollable:\n"
      "  hot: warm\n"
      "controllable:\n"
      "  stir: {motion: stir}\n"
      "  hot: {motion: x}\n"
      "  idle: {}\n"
      "formula: |\n"
      "  G(hot -> stir) &\n"
      "    G(!hot -> F press)\n";
  Result<Spec> r = LoadSpec(text, "pan.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(Render(r.diagnostics(), text),
            "pan.yaml:6:3: error: 'hot' is declared twice\n"
            "    hot: {motion: x}\n"
            "    ^\n"
            "pan.yaml:7:9: error: behaviour 'idle' is bound to nothing: give {motion: NAME}, "
            "{reach: TARGET} or hold\n"
            "    idle: {}\n"
            "          ^\n"
            "pan.yaml:10:17: error: proposition 'press' is not declared (add it under "
            "'controllable' or 'uncontrollable')\n"
            "      G(!hot -> F press)\n"
            "                  ^~~~~\n"
            "pan.yaml:8:10: warning: proposition 'idle' is declared but not used in the formula\n"
            "  formula: |\n"
            "           ^\n");
}

TEST(Spec, FormulaErrorsKeepTheirColumnOnTheKeyLine) {
  const std::string text = "controllable:\n  a: {motion: m}\nformula: G (a -> F a\n";
  Result<Spec> r = LoadSpec(text, "s.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics().at(0).location, (SourceLocation{3, 21}));
}

TEST(Spec, YamlSyntaxErrorsHaveAPlace) {
  Result<Spec> r = LoadSpec("controllable: [a, b\nformula: x", "bad.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics().at(0).location.line, 2);
  EXPECT_NE(r.diagnostics().at(0).message.find("YAML syntax"), std::string::npos);
  EXPECT_FALSE(LoadSpecFile("/no/such/spec.yaml").ok());
}

TEST(Spec, ReachTasksAndFallback) {
  Result<Spec> r = LoadSpec(
      "controllable:\n  go: {reach: [0.5, 0, 0.1], deadline: 5}\n  wait: {motion: hold}\n"
      "uncontrollable: {obs: ''}\nformula: G(obs -> go) & G(!obs -> wait)\nfallback: wait\n");
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), "");
  EXPECT_EQ(r.value().fallback, 1);
  ASSERT_TRUE(r.value().behaviours[0].reach.target_position.has_value());
  EXPECT_DOUBLE_EQ(r.value().behaviours[0].reach.target_position->x(), 0.5);
  EXPECT_DOUBLE_EQ(r.value().behaviours[0].reach.deadline, 5.0);
  EXPECT_FALSE(LoadSpec("controllable:\n  go: {reach: t, speed: -1}\nformula: G go\n").ok());
  EXPECT_FALSE(LoadSpec("controllable:\n  go: {motion: m}\nformula: G go\nfallback: fly\n").ok());
}

// The built-in hold (`NAME: hold`) and a reach's via points; 'hold' itself is not a name.
TEST(Spec, TheBuiltInHoldAndViaPoints) {
  Result<Spec> r = LoadSpec(
      "controllable:\n  go: {reach: [0.5, 0, 0.1], via: [[0.4, 0.2, 0.3], [0.5, 0.2, 0.3]]}\n"
      "  wait: hold\nuncontrollable: {obs: ''}\nformula: G(obs -> go) & G(!obs -> wait)\n");
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), "");
  EXPECT_EQ(r.value().behaviours[1].kind, BehaviourKind::kHold);
  EXPECT_FALSE(r.value().behaviours[1].durative());
  ASSERT_EQ(r.value().behaviours[0].reach.via.size(), 2u);
  EXPECT_DOUBLE_EQ(r.value().behaviours[0].reach.via[1].x(), 0.5);
  const std::string named = "controllable:\n  hold: hold\nformula: G hold\n";
  Result<Spec> n = LoadSpec(named, "h.yaml");
  ASSERT_FALSE(n.ok());
  EXPECT_NE(Render(n.diagnostics(), named)
                .find("h.yaml:2:3: error: 'hold' names holding still (the fallback, the logs)"),
            std::string::npos)
      << Render(n.diagnostics(), named);
  const std::string bad =
      "controllable:\n  go: {reach: [0.5, 0, 0.1], via: [0.4, 0.2, 0.3]}\nformula: G go\n";
  Result<Spec> b = LoadSpec(bad, "v.yaml");
  ASSERT_FALSE(b.ok());
  EXPECT_NE(Render(b.diagnostics(), bad)
                .find("v.yaml:2:36: error: 'a via point' must be a list of 3 numbers"),
            std::string::npos)
      << Render(b.diagnostics(), bad);
  std::string many = "controllable:\n  go: {reach: [0.5, 0, 0.1], via: [";
  for (int i = 0; i < 17; ++i) many += std::string(i ? ", " : "") + "[0, 0, 0]";
  many += "]}\nformula: G go\n";
  EXPECT_FALSE(LoadSpec(many).ok());
}

TEST(Spec, GrammarReportFlagsConjunctsOutsideTheFragment) {
  Result<Spec> r = LoadSpec(
      "uncontrollable: {e: '', s: ''}\ncontrollable: {a: {motion: m}, b: {motion: n}}\n"
      "formula: G(e -> a) & (e -> b) & G((e & a) -> b) & F b\n");
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), "");
  const GrammarReport g = CheckGrammar(r.value());
  ASSERT_EQ(g.conjuncts.size(), 4u);
  EXPECT_FALSE(g.all_in_fragment());
  int outside = 0;
  for (const auto& c : g.conjuncts) outside += !c.in_fragment;
  EXPECT_EQ(outside, 2) << g.conjuncts[0].text;
}

// Full pose: a reach's orientation and angle tolerance, and their mistakes at their place.
TEST(Spec, AReachMayNameAnOrientation) {
  const std::string good =
      "uncontrollable: {hot: ''}\n"
      "controllable:\n"
      "  stir: {motion: stir}\n"
      "  tip: {reach: [0.4, 0, 0.1], orientation: [0, 0.8776, 0, -0.4794], angle_tolerance: 0.05}\n"
      "formula: G(hot -> stir) & G(!hot -> F tip)\n";
  const Result<Spec> ok = LoadSpec(good, "t.yaml");
  ASSERT_TRUE(ok.ok()) << Render(ok.diagnostics(), good);
  const ReachTask& tip = ok.value().behaviours[1].reach;
  ASSERT_TRUE(tip.orientation.has_value());
  EXPECT_NEAR(tip.orientation->norm(), 1.0, 1e-12);
  EXPECT_NEAR(tip.orientation->x(), 0.8776 / std::hypot(0.8776, 0.4794), 1e-12);
  EXPECT_DOUBLE_EQ(tip.angle_tolerance, 0.05);
  EXPECT_FALSE(ok.value().behaviours[0].reach.orientation.has_value());
  struct Case {
    std::string text, says;
  };
  for (const Case& c : std::vector<Case>{
           {std::string(good).replace(good.find("0, 0.8776"), 9, "0, 0.5"), "unit quaternion"},
           {std::string(good).replace(good.find("[0, 0.8776, 0, -0.4794]"), 23, "[0, 1, 0]"),
            "'orientation' must"},
           {std::string(good).replace(good.find("-0.4794"), 7, ".nan"), "'orientation' must"},
           {std::string(good).replace(good.find("0.05"), 4, "-1"), "'angle_tolerance' must"},
           {std::string(good).replace(good.find("0.05"), 4, "4"), "'angle_tolerance' must"},
           {std::string(good).replace(good.find("orientation: [0, 0.8776, 0, -0.4794], "), 38, ""),
            "'angle_tolerance' needs an 'orientation'"},
       }) {
    const Result<Spec> r = LoadSpec(c.text, "t.yaml");
    ASSERT_FALSE(r.ok()) << c.says;
    bool found = false;
    for (const Diagnostic& d : r.diagnostics()) {
      if (d.message.find(c.says) != std::string::npos) {
        found = true;
        EXPECT_EQ(d.location.line, 4) << c.says;
        EXPECT_GT(d.location.column, 8) << c.says;
      }
    }
    EXPECT_TRUE(found) << c.says << "\n" << Render(r.diagnostics(), c.text);
  }
  // A block scalar's lines are text: a ',' or a '[' starting one is no flow syntax.
  const std::string block = "task: |\n  , stirs when hot\n  [the pan\n" + good;
  const Result<Spec> r = LoadSpec(block, "t.yaml");
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), block);
  EXPECT_EQ(r.value().task, ", stirs when hot\n[the pan\n");
}

}  // namespace
}  // namespace rtlplan::spec

namespace rtlplan::spec {
namespace {

// Errors inside formulas written as multi-line plain or quoted YAML
// scalars, with escapes, tags or CRLF line ends, were placed on the wrong line or
// column. `undeclared` is the name to find; its place is given as (line, column).
TEST(Spec, FormulaErrorsArePlacedInEveryScalarStyle) {
  const std::string head =
      "uncontrollable: {hot: ''}\n"
      "controllable: {stir: {motion: stir}, press: {motion: press}}\n";
  struct Case {
    std::string formula;  // the text after "formula:"
    int line, column;     // of 'oops' in the file
  };
  const std::vector<Case> cases = {
      {" G(hot -> stir) & F oops\n", 3, 29},
      {" G(hot -> stir) &\n  G(!hot -> F press) &\n  F oops\n", 5, 5},
      {" \"G(hot ->\\tstir) & F oops\"\n", 3, 31},
      {" \"G(hot -> stir) &\n  F oops\"\n", 4, 5},
      {" 'G(hot -> stir) &\n  F oops'\n", 4, 5},
      {" !!str G(hot -> stir) & F oops\n", 3, 35},
      {" |\n  G(hot -> stir) &\n    F oops\n", 5, 7},
      {" >\n  G(hot -> stir) &\n  F oops\n", 5, 5},
      {" |\r\n  G(hot -> stir) &\r\n  F oops\r\n", 5, 5},
      {" \"G(hot -> stir) & \\\n  F oops\"\n", 4, 5},
  };
  for (const Case& c : cases) {
    std::string text = head + "formula:" + c.formula;
    if (c.formula.find('\r') != std::string::npos) {
      // CRLF throughout.
      std::string crlf;
      for (const char ch : head) {
        if (ch == '\n') crlf += '\r';
        crlf += ch;
      }
      text = crlf + "formula:" + c.formula;
    }
    const Result<Spec> r = LoadSpec(text, "t.yaml");
    ASSERT_FALSE(r.ok()) << c.formula;
    const Diagnostic* found = nullptr;
    for (const Diagnostic& d : r.diagnostics()) {
      if (d.message.find("'oops' is not declared") != std::string::npos) found = &d;
    }
    ASSERT_NE(found, nullptr) << c.formula << "\n" << Render(r.diagnostics(), text);
    EXPECT_EQ(found->location.line, c.line) << c.formula;
    EXPECT_EQ(found->location.column, c.column) << c.formula;
    EXPECT_EQ(SourceLine(text, found->location.line)
                  .substr(static_cast<std::size_t>(found->location.column - 1), 4),
              "oops")
        << c.formula;
  }
}

// A key given twice (the last one won), a second document, NaN and
// out-of-range numbers were accepted without a word.
// `fallback: ''` was taken as hold, `reach: ''` as an empty target.
TEST(Spec, AnEmptyNameIsRefusedAtItsLine) {
  const std::string good =
      "uncontrollable: {hot: ''}\n"
      "controllable:\n"
      "  stir: {motion: stir}\n"
      "  press: {reach: button, epsilon: 0.02, speed: 0.2}\n"
      "formula: G(hot -> stir) & G(!hot -> F press)\n";
  ASSERT_TRUE(LoadSpec(good, "t.yaml").ok());
  for (const auto& [text, line, says] :
       {std::tuple{good + "fallback: ''\n", 6, "empty name: 'fallback' must name something"},
        std::tuple{std::string(good).replace(good.find("button"), 6, "''"), 4,
                   "empty name: 'reach' must name something"},
        std::tuple{std::string(good).replace(good.find("motion: stir"), 12, "motion: ' '"), 3,
                   "empty name: 'motion' must name something"}}) {
    const Result<Spec> r = LoadSpec(text, "t.yaml");
    ASSERT_FALSE(r.ok()) << says;
    EXPECT_EQ(r.diagnostics()[0].location.line, line) << says;
    EXPECT_EQ(r.diagnostics()[0].message, says);
  }
}

// An event listed after a later one was sorted before it, one after
// the end was dropped: both are mistakes at their 't'.
TEST(Spec, TimelineEventsOutOfOrderOrAfterTheEndAreRefused) {
  const Result<Spec> spec =
      LoadSpecFile((testing::SourceDir() / "examples/hot_pan/hot_pan.yaml").string());
  ASSERT_TRUE(spec.ok());
  const std::string head = "rate: 200\nduration: 4\nevents:\n  - {t: 0, hot: true}\n";
  struct Case {
    std::string text;
    int line, column;
    std::string says;
  };
  for (const Case& c : std::vector<Case>{
           {head + "  - {t: 1.5, hot: false}\n  - {t: 1.0, hot: true}\n", 6, 9,
            "'t' goes back: 1 s after the event at 1.5 s (list the events in time order)"},
           {head + "  - {t: 30.0, hot: true}\n", 5, 9,
            "the event at t = 30 s comes after the end of the replay (duration 4 s)"},
       }) {
    const Result<Timeline> r = LoadTimeline(c.text, spec.value(), "t.yaml");
    ASSERT_FALSE(r.ok()) << c.says;
    EXPECT_EQ(r.diagnostics()[0].location, (SourceLocation{c.line, c.column})) << c.says;
    EXPECT_EQ(r.diagnostics()[0].message, c.says);
  }
  // In order, at the end, and without a duration (1 s after the last event): fine.
  EXPECT_TRUE(LoadTimeline(head + "  - {t: 4, hot: false}\n", spec.value()).ok());
  EXPECT_TRUE(LoadTimeline(
                  "events:\n  - {t: 0, hot: true}\n  - {t: 0, hot: false}\n  - {t: 9, hot: true}\n",
                  spec.value())
                  .ok());
}

TEST(Spec, RefusesWhatYamlWouldSilentlyAccept) {
  const std::string good =
      "uncontrollable: {hot: ''}\n"
      "controllable:\n"
      "  stir: {motion: stir}\n"
      "  press: {reach: [0.4, 0, 0.1], epsilon: 0.02, speed: 0.2}\n"
      "formula: G(hot -> stir) & G(!hot -> F press)\n";
  ASSERT_TRUE(LoadSpec(good, "t.yaml").ok());
  struct Case {
    std::string text, says;
    int line;
  };
  for (const Case& c : std::vector<Case>{
           {good + "formula: G stir\n", "key 'formula' is given twice", 6},
           {good + "---\ntask: other\n", "a second YAML document", 7},
           {std::string(good).replace(good.find("0.02"), 4, ".nan"), "'epsilon' must be a number",
            4},
           {std::string(good).replace(good.find("0.02"), 4, "-1"), "'epsilon' must lie in", 4},
           {std::string(good).replace(good.find("speed: 0.2"), 10, "deadline: .inf"),
            "'deadline' must be a number", 4},
           {std::string(good).replace(good.find("[0.4, 0, 0.1]"), 13, "[1e300, 0, 0.1]"),
            "'reach' must lie in", 4},
           {"task: " + std::string(5000, '[') + std::string(5000, ']') + "\n",
            "nested more than 64", 1},
           {std::string(good).replace(0, 0, "task: a\x01\n"), "control character", 1},
           // yaml-cpp allocated without bound on these (found by the spec_load fuzzer).
           {good + ",\n", "',' outside brackets", 6},
           {"task: a\n  , b\n" + good, "',' outside brackets", 2},
           {"[a, b], c\n", "',' outside brackets", 1},
           // And yaml-cpp 0.7's LoadAll looped for ever on a ',' after a quoted scalar, an
           // anchor or a tag at the top (found by the fuzzers, round two).
           {"&(ol,", "more follows the document here", 1},
           {"!a,", "more follows the document here", 1},
           {"\" \" ,s", "more follows the document here", 1},
           {"task: x\n&a,\n", "YAML syntax", 2},
       }) {
    const Result<Spec> r = LoadSpec(c.text, "t.yaml");
    ASSERT_FALSE(r.ok()) << c.says;
    bool found = false;
    for (const Diagnostic& d : r.diagnostics()) {
      if (d.message.find(c.says) != std::string::npos) {
        found = true;
        EXPECT_EQ(d.location.line, c.line) << c.says;
        EXPECT_EQ(d.source, "t.yaml");
      }
    }
    EXPECT_TRUE(found) << c.says << "\n" << Render(r.diagnostics(), c.text);
  }
  // A block scalar's lines are text: a ',' or a '[' starting one is no flow syntax.
  const std::string block = "task: |\n  , stirs when hot\n  [the pan\n" + good;
  const Result<Spec> r = LoadSpec(block, "t.yaml");
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), block);
  EXPECT_EQ(r.value().task, ", stirs when hot\n[the pan\n");
}

}  // namespace
}  // namespace rtlplan::spec
