// LTL -> Büchi translation (docs/architecture.md §8: paper specs <= 50 ms). Its budgets:
// each set faster than Spot 2.12's recorded total (dac55 0.1 s, rand300 0.23 s, rand500 1.5 s), no
// formula over 1 s, and on rand500 every formula within 2x Spot's recorded time + 5 ms.
//
// `translate_benchmark --report[=per_formula.tsv]` prints instead the size record of every
// set of benchmarks/ltl/ next to Spot's (spot-sizes.tsv, rand500-spot.tsv): states, edges,
// their ratios, the time of the set and the five slowest formulas; with a file name it also
// writes one row per formula (set, line, states, edges, seconds, Spot's states/edges/seconds).
#include <cstring>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <map>

#include "bench_util.h"
#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"

namespace rtlplan::bench {
namespace {

std::vector<logic::Formula> Formulas(const std::string& file) {
  const std::string text = ReadSource(file);
  return logic::ParseLines(text, file).formulas;
}

// One formula per call; budget in µs.
void BM_TranslateFormula(benchmark::State& state, const std::string& file, double budget_us) {
  const logic::Formula f = Formulas(file).at(0);
  std::size_t states = 0;
  TimePerCall(
      state,
      [&] {
        const automata::Automaton a = automata::Translate(f);
        states = a.num_states();
      },
      budget_us);
  state.counters["states"] = static_cast<double>(states);
}

// A whole file per call.
void BM_TranslateSet(benchmark::State& state, const std::string& file, double budget_us) {
  const std::vector<logic::Formula> formulas = Formulas(file);
  std::size_t states = 0, edges = 0;
  TimePerCall(
      state,
      [&] {
        states = edges = 0;
        for (const logic::Formula& f : formulas) {
          const automata::Automaton a = automata::Translate(f);
          states += a.num_states();
          edges += a.num_edges();
        }
      },
      budget_us);
  state.counters["states"] = static_cast<double>(states);
  state.counters["edges"] = static_cast<double>(edges);
  state.counters["formulas"] = static_cast<double>(formulas.size());
}

BENCHMARK_CAPTURE(BM_TranslateFormula, whiteboard_paper,
                  std::string("examples/specs/whiteboard_paper.ltl"), 10e3)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TranslateFormula, mannequin_paper,
                  std::string("examples/specs/mannequin_paper.ltl"), 10e3)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TranslateFormula, whiteboard_authors,
                  std::string("examples/specs/whiteboard_authors.ltl"), 50e3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TranslateFormula, mannequin_authors,
                  std::string("examples/specs/mannequin_authors.ltl"), 50e3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TranslateSet, dac55, std::string("benchmarks/ltl/dac55.ltl"), 0.1e6)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(BM_TranslateSet, rand300, std::string("benchmarks/ltl/rand300.ltl"), 0.23e6)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(BM_TranslateSet, rand500, std::string("benchmarks/ltl/rand500.ltl"), 1.5e6)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// Spot's sizes: per file (spot-sizes.tsv) and per formula of rand500 (rand500-spot.tsv).
struct SpotRow {
  std::size_t states = 0, edges = 0;
  double seconds = 0;
};

std::map<std::string, SpotRow> SpotTotals() {
  std::map<std::string, SpotRow> out;
  std::istringstream in(ReadSource("benchmarks/ltl/spot-sizes.tsv"));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string file;
    std::size_t formulas = 0;
    SpotRow r;
    if (row >> file >> formulas >> r.states >> r.edges) out[file] = r;
  }
  return out;
}

std::vector<SpotRow> SpotPerFormula(const std::string& file) {
  std::vector<SpotRow> out;
  std::istringstream in(ReadSource(file));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    // formula \t states \t edges \t seconds (the formula may hold spaces, not tabs)
    const std::size_t tab = line.find('\t');
    if (tab == std::string::npos) continue;
    std::istringstream row(line.substr(tab + 1));
    SpotRow r;
    if (row >> r.states >> r.edges >> r.seconds) out.push_back(r);
  }
  return out;
}

// Runs per formula in the report.
constexpr int kRuns = 3;

// CPU time of this thread: steadier than wall time on a machine shared with builds.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The report: one block per set, then (optionally) the per-formula table. Times are the
// thread's CPU time per translation, the fastest of kRuns.
int Report(const char* per_formula_path) {
  const std::map<std::string, SpotRow> spot = SpotTotals();
  // Spot's recorded time per set (benchmarks/ltl/README.md), seconds; 0 when none.
  const std::map<std::string, double> spot_seconds = {
      {"dac55.ltl", 0.1}, {"rand300.ltl", 0.23}, {"rand500.ltl", 1.5}};
  const std::vector<SpotRow> rand500_spot = SpotPerFormula("benchmarks/ltl/rand500-spot.tsv");
  std::ostringstream rows;
  rows << "set\tline\tstates\tedges\tseconds\tspot_states\tspot_edges\tspot_seconds\tformula\n";
  std::cout << std::fixed;
  for (const char* file :
       {"authors_whiteboard.ltl", "authors_mannequin.ltl", "paper_whiteboard_printed.ltl",
        "paper_mannequin_printed.ltl", "dac55.ltl", "rand300.ltl", "rand500.ltl"}) {
    const std::string path = std::string("benchmarks/ltl/") + file;
    const std::string text = ReadSource(path);
    const logic::ParseLinesResult parsed = logic::ParseLines(text, file);
    const bool per_formula_spot = std::strcmp(file, "rand500.ltl") == 0;
    std::size_t states = 0, edges = 0, above_states = 0, above_time = 0;
    double total = 0;
    std::vector<std::pair<double, std::size_t>> times;
    for (std::size_t i = 0; i < parsed.formulas.size(); ++i) {
      // The fastest of a few runs: the machine is shared, and a run can only be slowed.
      double s = 1e9;
      automata::Automaton a;
      for (int run = 0; run < kRuns; ++run) {
        const double t0 = ThreadCpuSeconds();
        a = automata::Translate(parsed.formulas[i]);
        s = std::min(s, ThreadCpuSeconds() - t0);
      }
      states += a.num_states();
      edges += a.num_edges();
      total += s;
      times.emplace_back(s, i);
      const SpotRow sr = per_formula_spot && i < rand500_spot.size() ? rand500_spot[i] : SpotRow{};
      if (per_formula_spot) {
        if (a.num_states() * 2 > sr.states * 3) ++above_states;
        if (s > 2 * sr.seconds + 5e-3) ++above_time;
      }
      rows << file << '\t' << parsed.lines[i] << '\t' << a.num_states() << '\t' << a.num_edges()
           << '\t' << std::setprecision(6) << s << '\t' << sr.states << '\t' << sr.edges << '\t'
           << sr.seconds << '\t' << logic::ToString(parsed.formulas[i]) << '\n';
    }
    const SpotRow sp = spot.count(file) ? spot.at(file) : SpotRow{};
    std::cout << std::setprecision(3) << file << ": " << parsed.formulas.size()
              << " formulas, states " << states << " (Spot " << sp.states << ", "
              << static_cast<double>(states) / static_cast<double>(sp.states) << "x), edges "
              << edges << " (Spot " << sp.edges << ", "
              << static_cast<double>(edges) / static_cast<double>(sp.edges) << "x), time "
              << std::setprecision(4) << total << " s";
    if (spot_seconds.count(file)) {
      std::cout << " (Spot " << spot_seconds.at(file) << " s, " << total / spot_seconds.at(file)
                << "x)";
    }
    std::cout << "\n";
    if (per_formula_spot) {
      std::cout << "  formulas above 1.5x Spot's states: " << above_states
                << "; above 2x Spot's time + 5 ms: " << above_time << "\n";
    }
    std::sort(times.rbegin(), times.rend());
    for (std::size_t k = 0; k < times.size() && k < 5; ++k) {
      const auto [s, i] = times[k];
      std::cout << "  " << std::setprecision(2) << s * 1e3 << " ms  line " << parsed.lines[i]
                << ": " << logic::ToString(parsed.formulas[i]);
      if (per_formula_spot && i < rand500_spot.size()) {
        std::cout << "  (Spot " << rand500_spot[i].seconds * 1e3 << " ms)";
      }
      std::cout << "\n";
    }
  }
  if (per_formula_path != nullptr && *per_formula_path != 0) {
    std::ofstream(per_formula_path) << rows.str();
  }
  return 0;
}

}  // namespace
}  // namespace rtlplan::bench

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--report", 8) == 0) {
      return rtlplan::bench::Report(argv[i][8] == '=' ? argv[i] + 9 : nullptr);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
