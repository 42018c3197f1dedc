// Size regression test of the translator on the benchmark sets in
// benchmarks/ltl/: never worse than what we reached (rtlplan-sizes.tsv), and
// within the targets relative to Spot 2.12's sizes (spot-sizes.tsv per file,
// rand500-spot.tsv per formula of rand500.ltl).
// Regenerate the record after an improvement: RTLPLAN_UPDATE_GOLDEN=1 ctest -L golden.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::automata {
namespace {

struct Sizes {
  std::size_t formulas = 0, states = 0, edges = 0;
  std::vector<std::size_t> states_per_formula;
};

std::map<std::string, Sizes> ReadTable(const std::string& text) {
  std::map<std::string, Sizes> out;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string file;
    Sizes s;
    if (row >> file >> s.formulas >> s.states >> s.edges) out[file] = s;
  }
  return out;
}

// Spot's states for each formula of a per-formula table (formula, states, edges, seconds).
std::vector<std::size_t> ReadSpotPerFormula(const std::string& text) {
  std::vector<std::size_t> out;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const std::size_t tab = line.find('\t');
    if (tab != std::string::npos) out.push_back(std::stoul(line.substr(tab + 1)));
  }
  return out;
}

Sizes Measure(const std::string& file) {
  const std::string text = testing::ReadFile(testing::SourceDir() / "benchmarks/ltl" / file);
  const logic::ParseLinesResult r = logic::ParseLines(text, file);
  EXPECT_TRUE(r.ok()) << Render(r.diagnostics, text);
  Sizes s;
  for (const logic::Formula& f : r.formulas) {
    const Automaton a = Translate(f);
    ++s.formulas;
    s.states += a.num_states();
    s.edges += a.num_edges();
    s.states_per_formula.push_back(a.num_states());
  }
  return s;
}

TEST(TranslatorSizes, WithinTargetsAndNoRegression) {
  const auto spot =
      ReadTable(testing::ReadFile(testing::SourceDir() / "benchmarks/ltl/spot-sizes.tsv"));
  const std::vector<std::string> files = {"authors_whiteboard.ltl",
                                          "authors_mannequin.ltl",
                                          "paper_whiteboard_printed.ltl",
                                          "paper_mannequin_printed.ltl",
                                          "dac55.ltl",
                                          "rand300.ltl",
                                          "rand500.ltl"};
  std::string table = "file\tformulas\tstates\tedges\n";
  std::map<std::string, Sizes> ours;
  for (const std::string& f : files) {
    ours[f] = Measure(f);
    table += f + "\t" + std::to_string(ours[f].formulas) + "\t" + std::to_string(ours[f].states) +
             "\t" + std::to_string(ours[f].edges) + "\n";
  }
  // No more than Spot on the robot formulas.
  for (const char* f : {"authors_whiteboard.ltl", "authors_mannequin.ltl",
                        "paper_whiteboard_printed.ltl", "paper_mannequin_printed.ltl"}) {
    EXPECT_LE(ours[f].states, spot.at(f).states) << f;
    EXPECT_LE(ours[f].edges, spot.at(f).edges) << f;
  }
  // Total states no more than Spot's on every set, total edges within 1.10x
  // Spot's, and no formula of rand500 above 1.5x Spot's states.
  for (const char* f : {"dac55.ltl", "rand300.ltl", "rand500.ltl"}) {
    EXPECT_LE(ours[f].states, spot.at(f).states) << f;
    EXPECT_LE(ours[f].edges * 100, spot.at(f).edges * 110) << f;
  }
  const std::vector<std::size_t> spot500 = ReadSpotPerFormula(
      testing::ReadFile(testing::SourceDir() / "benchmarks/ltl/rand500-spot.tsv"));
  ASSERT_EQ(spot500.size(), ours["rand500.ltl"].states_per_formula.size());
  for (std::size_t i = 0; i < spot500.size(); ++i) {
    EXPECT_LE(ours["rand500.ltl"].states_per_formula[i] * 2, spot500[i] * 3)
        << "rand500.ltl line " << i + 1;
  }

  // No regression against the recorded sizes.
  const std::string record = "benchmarks/ltl/rtlplan-sizes.tsv";
  if (const char* u = std::getenv("RTLPLAN_UPDATE_GOLDEN"); u && *u == '1') {
    testing::ExpectMatchesGolden(record, table);
    return;
  }
  const auto before = ReadTable(testing::ReadFile(testing::SourceDir() / record));
  for (const std::string& f : files) {
    ASSERT_TRUE(before.count(f)) << f << " missing from " << record;
    EXPECT_LE(ours[f].states, before.at(f).states) << f << ": more states than recorded";
    EXPECT_LE(ours[f].edges, before.at(f).edges) << f << ": more edges than recorded";
  }
  std::cout << table;
}

}  // namespace
}  // namespace rtlplan::automata
