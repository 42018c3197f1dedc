// `rtlplan translate`: LTL to Büchi automata, printed as HOA, DOT or statistics;
// `rtlplan hoa FILE`: read an automaton (e.g. from Spot) and report on it.
#include <bit>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include "commands.h"
#include "inputs.h"
#include "rtlplan/automata/io.h"
#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"

namespace rtlplan::cli {
namespace {

struct TranslateCliOptions {
  std::vector<std::string> formulas;
  std::vector<std::string> spot_formulas;  // -f FORMULA, as Spot's tools take them
  std::vector<std::string> files;
  bool dot = false, stats = false, hoa = false, tgba = false;
  bool no_simplify = false, no_simulation = false;
  std::uint32_t max_states = automata::TranslateOptions{}.max_states;
  std::uint64_t max_work = automata::kDefaultMaxWork;
  std::string hoa_file;
  std::string stats_format;  // --stats=FORMAT, Spot's fields
};

// The letters that satisfy a sum of products over `free` propositions, counted exactly
// by splitting on a proposition a cube tests (false: more than `budget` steps).
bool CountLetters(const std::vector<automata::Cube>& cubes, std::uint64_t free, double& count,
                  std::uint64_t& budget) {
  if (budget-- == 0) return false;
  if (cubes.empty()) {
    count = 0;
    return true;
  }
  const int n = std::popcount(free);
  for (const automata::Cube& c : cubes) {
    if ((c.care & free) == 0) {
      count = std::ldexp(1.0, n);  // a cube that tests nothing left: every letter
      return true;
    }
  }
  const std::uint64_t v = cubes.front().care & free & (~(cubes.front().care & free) + 1);
  double total = 0;
  for (const bool value : {false, true}) {
    std::vector<automata::Cube> rest;
    for (const automata::Cube& c : cubes) {
      if ((c.care & v) != 0 && ((c.value & v) != 0) != value) continue;  // contradicts
      rest.push_back(c);
    }
    double part = 0;
    if (!CountLetters(rest, free & ~v, part, budget)) return false;
    total += part;
  }
  count = total;
  return true;
}

// Spot's --stats=FORMAT: %s states, %e edges, %t transitions (edges times the letters on
// them), %a acceptance sets, %d deterministic (1 or 0), %f the formula, %r seconds, %%.
bool FormatStats(const std::string& format, const automata::Automaton& a,
                 const std::string& formula, double ms, std::string& out, std::string& error) {
  out.clear();
  for (std::size_t i = 0; i < format.size(); ++i) {
    if (format[i] != '%') {
      out += format[i];
      continue;
    }
    if (i + 1 == format.size()) {
      error = "--stats: a '%' ends the format (write %% for a '%')";
      return false;
    }
    const char f = format[++i];
    switch (f) {
      case 's':
        out += std::to_string(a.num_states());
        break;
      case 'e':
        out += std::to_string(a.num_edges());
        break;
      case 't': {
        double total = 0;
        std::uint64_t budget = 1000000;
        const std::uint64_t all = a.aps().size() >= 64 ? ~0ull : (1ull << a.aps().size()) - 1;
        for (std::uint32_t st = 0; st < a.num_states(); ++st) {
          for (const automata::Edge& e : a.out(st)) {
            double n = 0;
            if (!CountLetters(e.label, all, n, budget)) {
              error = "--stats: %t (transitions) is too costly to count for this automaton";
              return false;
            }
            total += n;
          }
        }
        std::ostringstream t;
        t << std::setprecision(17) << total;
        out += t.str();
        break;
      }
      case 'a':
        out += std::to_string(a.state_based() ? 1 : a.num_acc_sets());
        break;
      case 'd':
        out += a.IsDeterministic() ? "1" : "0";
        break;
      case 'f':
        out += formula;
        break;
      case 'r': {
        std::ostringstream t;
        t << std::fixed << std::setprecision(6) << ms / 1000.0;
        out += t.str();
        break;
      }
      case '%':
        out += '%';
        break;
      default:
        error = std::string("--stats: unknown field %") + f +
                " (known: %s states, %e edges, %t transitions, %a acceptance sets, %d "
                "deterministic, %f formula, %r seconds, %%)";
        return false;
    }
  }
  return true;
}

int RunTranslate(const TranslateCliOptions& o, Streams& s) {
  std::vector<logic::Formula> formulas;
  std::vector<std::string> texts, places;
  std::vector<std::string> given = o.formulas;
  given.insert(given.end(), o.spot_formulas.begin(), o.spot_formulas.end());
  bool ok = ReadFormulaInputs(given, o.files, s, formulas, &texts, &places);
  if (formulas.empty()) {
    if (ok) s.err << "rtlplan translate: error: no formula given (pass one, or -F FILE)\n";
    return 1;
  }
  automata::TranslateOptions to;
  to.state_based = !o.tgba;
  to.simplify = !o.no_simplify;
  to.simulation = !o.no_simulation;
  to.max_states = o.max_states;
  to.max_work = o.max_work;
  std::size_t total_states = 0, total_edges = 0;
  double total_ms = 0, worst_ms = 0;
  for (std::size_t i = 0; i < formulas.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    automata::Automaton a;
    try {
      a = automata::Translate(formulas[i], to);
    } catch (const std::exception& e) {
      // Too many propositions or eventualities, or over the state budget: say which.
      s.err << places[i] << ": error: cannot translate "
            << logic::ToString(formulas[i]).substr(0, 80)
            << (logic::ToString(formulas[i]).size() > 80 ? "..." : "") << ": " << e.what() << "\n";
      ok = false;
      continue;
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    total_states += a.num_states();
    total_edges += a.num_edges();
    total_ms += ms;
    worst_ms = std::max(worst_ms, ms);
    if (!o.stats_format.empty()) {
      std::string line, error;
      if (!FormatStats(o.stats_format, a, logic::ToString(formulas[i]), ms, line, error)) {
        s.err << "rtlplan translate: error: " << error << "\n";
        return 2;
      }
      s.out << line << "\n";
    } else if (o.stats) {
      s.out << a.num_states() << " states, " << a.num_edges() << " edges, " << std::fixed
            << std::setprecision(3) << ms << " ms";
      if (!a.state_based()) s.out << ", " << a.num_acc_sets() << " acceptance sets";
      if (a.IsDeterministic()) s.out << ", deterministic";
      s.out << "\t" << logic::ToString(formulas[i]) << "\n";
    } else if (o.dot) {
      s.out << automata::ToDot(a, logic::ToString(formulas[i], logic::Syntax::kUnicode));
    } else {
      s.out << automata::ToHoa(a, {.name = logic::ToString(formulas[i])});
    }
  }
  if (o.stats && o.stats_format.empty() && formulas.size() > 1) {
    s.out << "total: " << formulas.size() << " formulas, " << total_states << " states, "
          << total_edges << " edges, " << std::fixed << std::setprecision(1) << total_ms
          << " ms (slowest " << std::setprecision(3) << worst_ms << " ms)\n";
  }
  return ok ? 0 : 1;
}

int RunHoa(const TranslateCliOptions& o, Streams& s) {
  std::string text;
  if (!ReadFileText(o.hoa_file, s, text)) return 1;
  Result<automata::Automaton> r = automata::ReadHoa(
      text, {.source_name = o.hoa_file, .state_based = !o.tgba, .max_work = o.max_work});
  s.err << Render(r.diagnostics(), text);
  if (!r.ok()) return 1;
  const automata::Automaton& a = r.value();
  if (o.dot) {
    s.out << automata::ToDot(a, o.hoa_file);
  } else if (o.hoa) {
    s.out << automata::ToHoa(a);
  } else {
    s.out << a.num_states() << " states, " << a.num_edges() << " edges, " << a.aps().size()
          << " propositions, " << (a.state_based() ? "state-based Büchi" : "generalized Büchi")
          << (a.IsDeterministic() ? ", deterministic" : "") << "\n";
  }
  return 0;
}

}  // namespace

void AddTranslateCommand(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<TranslateCliOptions>();
  CLI::App* tr = app.add_subcommand("translate", "translate LTL formulas to Büchi automata");
  tr->add_option("formula", o->formulas, "LTL formulas in Spot's syntax");
  tr->add_option("-f,--formula", o->spot_formulas,
                 "a formula, as Spot's tools take it (repeatable; the same as giving it plainly)")
      ->allow_extra_args(false);
  tr->add_option("-F,--file", o->files, "read formulas from FILE, one a line");
  tr->add_flag("--hoa", o->hoa, "print HOA v1 (the default)");
  tr->add_flag("--dot", o->dot, "print Graphviz DOT");
  tr->add_flag("--stats", o->stats, "print states, edges and time per formula");
  tr->add_option("--stats-format", o->stats_format,
                 "print these fields per formula, as Spot's --stats=FORMAT (which is also "
                 "taken): %s states, %e edges, %t transitions, %a acceptance sets, "
                 "%d deterministic, %f formula, %r seconds, %%");
  tr->add_flag("--tgba", o->tgba, "transition-based generalized Büchi instead of state-based");
  tr->add_flag("--no-simplify", o->no_simplify, "skip formula simplification");
  tr->add_flag("--no-simulation", o->no_simulation, "skip simulation-based reductions");
  tr->add_option("--max-states", o->max_states,
                 "refuse formulas whose construction needs more states than this")
      ->capture_default_str()
      ->check(WholeIn(1, 10000000));
  AddMaxWork(tr, o->max_work, "the translation of each formula");
  tr->callback([o, &runner] { runner = [o](Streams& s) { return RunTranslate(*o, s); }; });

  CLI::App* hoa = app.add_subcommand("hoa", "read a HOA automaton and report on it");
  hoa->add_option("file", o->hoa_file, "the HOA file")->required();
  hoa->add_flag("--stats", o->stats, "print its size (the default)");
  hoa->add_flag("--dot", o->dot, "print Graphviz DOT");
  hoa->add_flag("--hoa", o->hoa, "print it again as HOA (after degeneralization)");
  hoa->add_flag("--tgba", o->tgba, "keep generalized acceptance");
  AddMaxWork(hoa, o->max_work, "reading the automaton");
  hoa->callback([o, &runner] { runner = [o](Streams& s) { return RunHoa(*o, s); }; });
}

}  // namespace rtlplan::cli
