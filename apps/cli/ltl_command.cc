// `rtlplan ltl`: parse, print, simplify, generate and evaluate LTL formulas.
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.h"
#include "inputs.h"
#include "rtlplan/automata/translate.h"
#include "rtlplan/core/budget.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/random.h"
#include "rtlplan/logic/simplify.h"
#include "rtlplan/logic/word.h"

namespace rtlplan::cli {
namespace {

struct LtlOptions {
  std::vector<std::string> formulas;
  std::vector<std::string> spot_formulas;  // -f FORMULA, as Spot's tools take them
  std::vector<std::string> files;
  std::string syntax = "spot";
  bool stats = false;
  // random
  std::vector<std::string> aps;
  int num_aps = 3;
  int size = 15;
  int count = 10;
  std::uint64_t seed = 1;
  std::uint64_t max_work = automata::kDefaultMaxWork;
  bool simplify = false;
  bool no_x = false;
  // eval
  std::string word;
};

// The formulas named on the command line or in -F FILE; diagnostics go to `err`.
// The formulas given plainly and with -f, in that order.
std::vector<std::string> Given(const LtlOptions& o) {
  std::vector<std::string> given = o.formulas;
  given.insert(given.end(), o.spot_formulas.begin(), o.spot_formulas.end());
  return given;
}

bool ReadFormulas(const LtlOptions& o, Streams& s, std::vector<logic::Formula>& out) {
  const bool ok = ReadFormulaInputs(Given(o), o.files, s, out);
  if (out.empty() && ok && o.files.empty()) {
    s.err << "rtlplan ltl: error: no formula given (pass one, or -F FILE)\n";
    return false;
  }
  return ok;
}

bool SyntaxOf(const LtlOptions& o, Streams& s, logic::Syntax& syntax) {
  if (logic::ParseSyntaxName(o.syntax, syntax)) return true;
  s.err << "rtlplan ltl: error: unknown syntax '" << o.syntax << "' (spot, spin or unicode)\n";
  return false;
}

int RunPrint(const LtlOptions& o, Streams& s, bool simplify) {
  logic::Syntax syntax;
  if (!SyntaxOf(o, s, syntax)) return 1;
  std::vector<logic::Formula> formulas;
  std::vector<std::string> texts, places;
  bool ok = ReadFormulaInputs(Given(o), o.files, s, formulas, &texts, &places);
  if (formulas.empty() && ok && o.files.empty()) {
    s.err << "rtlplan ltl: error: no formula given (pass one, or -F FILE)\n";
    return 1;
  }
  for (std::size_t i = 0; i < formulas.size(); ++i) {
    const logic::Formula& f = formulas[i];
    // Simplifying is bounded in steps (--max-work); the text written out in bytes.
    logic::Formula g = f;
    std::string text;
    try {
      WorkBudget budget(o.max_work, "simplifying the formula", "--max-work");
      BudgetScope scope(&budget);
      if (simplify) g = logic::Simplify(f);
      text = logic::ToString(g, syntax);
    } catch (const std::length_error& e) {
      s.err << places[i] << ": error: " << e.what() << "\n";
      ok = false;
      continue;
    }
    s.out << text;
    if (o.stats) {
      s.out << "\t# size " << f.tree_size();
      if (simplify) s.out << " -> " << g.tree_size();
      s.out << ", " << logic::AtomicPropositions(g).size() << " propositions";
    }
    s.out << "\n";
  }
  return ok ? 0 : 1;
}

// Bounds of `ltl random`: a formula of at most kMaxRandomSize nodes nests at most that
// deep, which the parser reads back (ParseOptions::max_depth).
constexpr int kMaxRandomSize = 1000;
constexpr std::size_t kMaxRandomAps = 1000;
constexpr int kMaxRandomCount = 1000000;

int RunRandom(const LtlOptions& o, Streams& s) {
  logic::Syntax syntax;
  if (!SyntaxOf(o, s, syntax)) return 1;
  // (The option checks bound --size, --num-aps and -n.)
  if (o.aps.size() > kMaxRandomAps) {
    s.err << "rtlplan ltl random: error: --aps lists " << o.aps.size() << " propositions; at most "
          << kMaxRandomAps << "\n";
    return 1;
  }
  for (const std::string& ap : o.aps) {
    if (ap.empty()) {
      s.err << "rtlplan ltl random: error: --aps: a proposition's name must not be empty\n";
      return 1;
    }
  }
  logic::RandomFormulaOptions ro;
  ro.aps = o.aps.empty() ? logic::NumberedAps(o.num_aps) : o.aps;
  ro.tree_size = o.size;
  if (o.no_x) ro.WithoutX();
  std::mt19937_64 rng(o.seed);
  for (int i = 0; i < o.count; ++i) {
    logic::Formula f = logic::RandomFormula(ro, rng);
    if (o.simplify) f = logic::Simplify(f);
    s.out << logic::ToString(f, syntax) << "\n";
  }
  return 0;
}

int RunEval(const LtlOptions& o, Streams& s) {
  std::vector<logic::Formula> formulas;
  if (!ReadFormulas(o, s, formulas)) return 1;
  Result<logic::LassoWord> w =
      logic::ParseWord(o.word, logic::AtomicPropositions(formulas), "<word>", true);
  s.err << Render(w.diagnostics(), o.word);
  if (!w.ok()) return 1;
  for (const logic::Formula& f : formulas) {
    s.out << (logic::Evaluate(f, w.value()) ? "true" : "false") << "\n";
  }
  return 0;
}

void AddFormulaInputs(CLI::App* cmd, LtlOptions& o) {
  cmd->add_option("formula", o.formulas, "LTL formulas in Spot's syntax");
  cmd->add_option("-f,--formula", o.spot_formulas,
                  "a formula, as Spot's tools take it (repeatable; the same as giving it plainly)")
      ->allow_extra_args(false);
  cmd->add_option("-F,--file", o.files, "read formulas from FILE, one a line ('-' for stdin)")
      ->allow_extra_args(false);
}

}  // namespace

void AddLtlCommand(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<LtlOptions>();
  CLI::App* ltl = app.add_subcommand("ltl", "parse, print, simplify, generate and evaluate LTL");
  ltl->require_subcommand(1);

  CLI::App* print = ltl->add_subcommand("print", "parse formulas and print them again");
  AddFormulaInputs(print, *o);
  print->add_option("-s,--syntax", o->syntax, "output syntax: spot, spin or unicode");
  print->add_flag("--stats", o->stats, "append the size of each formula");
  print->callback([o, &runner] { runner = [o](Streams& s) { return RunPrint(*o, s, false); }; });

  CLI::App* simplify = ltl->add_subcommand("simplify", "rewrite formulas to a smaller equivalent");
  AddFormulaInputs(simplify, *o);
  simplify->add_option("-s,--syntax", o->syntax, "output syntax: spot, spin or unicode");
  simplify->add_flag("--stats", o->stats, "append the size before and after");
  AddMaxWork(simplify, o->max_work, "simplifying each formula");
  simplify->callback([o, &runner] { runner = [o](Streams& s) { return RunPrint(*o, s, true); }; });

  CLI::App* random = ltl->add_subcommand("random", "generate random formulas (like randltl)");
  random->add_option("--aps", o->aps, "propositions to use (default p0, p1, ...)")->delimiter(',');
  random->add_option("--num-aps", o->num_aps, "number of propositions p0..p{N-1}, 1 to 1000")
      ->check(WholeIn(1, static_cast<std::int64_t>(kMaxRandomAps)));
  random->add_option("--size", o->size, "tree size of each formula, 1 to 1000")
      ->check(WholeIn(1, kMaxRandomSize));
  random->add_option("-n,--count", o->count, "how many formulas, 0 to 1000000")
      ->check(WholeIn(0, kMaxRandomCount));
  random->add_option("--seed", o->seed, "random seed, 0 to 2^63 - 1")->check(Seed());
  random->add_flag("--simplify", o->simplify, "simplify each formula");
  random->add_flag("--no-x", o->no_x, "do not use X (for spin)");
  random->add_option("-s,--syntax", o->syntax, "output syntax: spot, spin or unicode");
  random->callback([o, &runner] { runner = [o](Streams& s) { return RunRandom(*o, s); }; });

  CLI::App* eval = ltl->add_subcommand(
      "eval", "evaluate formulas on an ultimately periodic word, e.g. 'a & !b; cycle{b; {}}'");
  AddFormulaInputs(eval, *o);
  eval->add_option("-w,--word", o->word, "the word u;cycle{v}; unmentioned propositions are false")
      ->required();
  eval->callback([o, &runner] { runner = [o](Streams& s) { return RunEval(*o, s); }; });
}

}  // namespace rtlplan::cli
