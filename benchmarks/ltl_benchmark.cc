// Parse + simplify of the paper's specs. docs/architecture.md §8 gives LTL -> BA 50 ms in all; the
// front end's share here is 2 % of that (1 ms), and it should take microseconds.
#include "bench_util.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/random.h"
#include "rtlplan/logic/simplify.h"

namespace rtlplan::bench {
namespace {

// The formula on the first non-comment line of a spec file.
std::string SpecFormula(const std::string& file) {
  std::istringstream in(ReadSource("examples/specs/" + file));
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') return line;
  }
  return "";
}

void BM_ParseSimplify(benchmark::State& state, const std::string& file) {
  const std::string text = SpecFormula(file);
  TimePerCall(
      state,
      [&] {
        logic::ParseResult r = logic::Parse(text);
        logic::Formula s = logic::Simplify(r.formula);
        benchmark::DoNotOptimize(s);
      },
      1000.0);
}

void BM_Parse(benchmark::State& state, const std::string& file) {
  const std::string text = SpecFormula(file);
  TimePerCall(
      state,
      [&] {
        logic::ParseResult r = logic::Parse(text);
        benchmark::DoNotOptimize(r);
      },
      0.0);
}

void BM_SimplifyRandom(benchmark::State& state) {
  std::mt19937_64 rng(1);
  logic::RandomFormulaOptions o;
  o.aps = logic::NumberedAps(4);
  o.tree_size = static_cast<int>(state.range(0));
  std::vector<logic::Formula> formulas;
  for (int i = 0; i < 256; ++i) formulas.push_back(logic::RandomFormula(o, rng));
  std::size_t k = 0;
  TimePerCall(
      state,
      [&] {
        logic::Formula s = logic::Simplify(formulas[k++ % formulas.size()]);
        benchmark::DoNotOptimize(s);
      },
      0.0);
}

BENCHMARK_CAPTURE(BM_ParseSimplify, whiteboard_paper, std::string("whiteboard_paper.ltl"));
BENCHMARK_CAPTURE(BM_ParseSimplify, mannequin_paper, std::string("mannequin_paper.ltl"));
BENCHMARK_CAPTURE(BM_ParseSimplify, whiteboard_authors, std::string("whiteboard_authors.ltl"));
BENCHMARK_CAPTURE(BM_ParseSimplify, mannequin_authors, std::string("mannequin_authors.ltl"));
BENCHMARK_CAPTURE(BM_Parse, whiteboard_paper, std::string("whiteboard_paper.ltl"));
BENCHMARK(BM_SimplifyRandom)->Arg(15)->Arg(30);

}  // namespace
}  // namespace rtlplan::bench

BENCHMARK_MAIN();
