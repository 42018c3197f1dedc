// The translator against spin's (an independent translator): for random X-free
// formulas, ours(φ) × spin(¬φ) and spin(φ) × ours(¬φ) must both be empty. A
// non-empty product's witness word is evaluated exactly to say who is wrong.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <tuple>

#include "rtlplan/automata/io.h"
#include "rtlplan/automata/product.h"
#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/random.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::automata {
namespace {

// Runs `spin -f` on a formula; empty on failure.
std::string SpinNeverClaim(const logic::Formula& f) {
  // spin can take very long on some formulas: bound it, and skip those.
  const std::string cmd =
      "timeout 2 spin -f '" + logic::ToString(f, logic::Syntax::kSpin) + "' 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) return {};
  std::string out;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe.get())) out.append(buf.data(), n);
  return out;
}

std::optional<Automaton> Spin(const logic::Formula& f) {
  const std::string text = SpinNeverClaim(f);
  if (text.find("never") == std::string::npos) return std::nullopt;  // timed out
  Result<Automaton> r = ReadNeverClaim(text, "spin");
  if (!r.ok()) {
    ADD_FAILURE() << "cannot read spin's claim for " << logic::ToString(f, logic::Syntax::kSpin)
                  << ":\n"
                  << Render(r.diagnostics(), text) << text;
  }
  return r.ok() ? r.value() : Automaton();
}

int g_skipped = 0;

TEST(SpinCrossCheck, SpinIsInstalledAndReadable) {
  const std::optional<Automaton> maybe =
      Spin(logic::Formula::G(logic::Formula::F(logic::Formula::Ap("p"))));
  ASSERT_TRUE(maybe.has_value())
      << "spin -f failed: is Debian's spin installed (scripts/install-deps)?";
  const Automaton& a = *maybe;
  ASSERT_GE(a.num_states(), 1u);
  Result<logic::LassoWord> yes = logic::ParseWord("cycle{p; {}}"),
                           no = logic::ParseWord("p; cycle{{}}");
  EXPECT_TRUE(Accepts(a, yes.value()));
  EXPECT_FALSE(Accepts(a, no.value()));
  // The products see contradictions: spin(G F p) x ours(F G !p) is empty, x ours(G F p) is not.
  const Automaton fg_not =
      Translate(logic::Formula::F(logic::Formula::G(logic::Formula::Not(logic::Formula::Ap("p")))));
  EXPECT_TRUE(IsEmpty(Product(a, fg_not)));
  EXPECT_FALSE(IsEmpty(
      Product(a, Translate(logic::Formula::G(logic::Formula::F(logic::Formula::Ap("p")))))));
}

TEST(SpinCrossCheck, ProductsWithTheNegationAreEmpty) {
  const testing::PropertyRun run(120);
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    logic::RandomFormulaOptions o;
    o.aps = logic::NumberedAps(2 + static_cast<int>(rng() % 2));
    o.tree_size = 3 + static_cast<int>(rng() % 8);
    o.WithoutX();
    o.w_true = o.w_false = 0;  // spin writes constants awkwardly; propositions suffice here
    const logic::Formula f = logic::RandomFormula(o, rng);
    const logic::Formula nf = logic::Formula::Not(f);
    const Automaton ours = Translate(f, {}, o.aps), ours_neg = Translate(nf, {}, o.aps);
    const std::optional<Automaton> spin_f = Spin(f), spin_nf = Spin(nf);
    if (!spin_f || !spin_nf) {
      ++g_skipped;
      continue;
    }
    const Automaton &spin = *spin_f, &spin_neg = *spin_nf;
    for (const auto& [x, y, what] : {std::tuple{&ours, &spin_neg, "ours(f) x spin(!f)"},
                                     std::tuple{&spin, &ours_neg, "spin(f) x ours(!f)"}}) {
      const std::optional<AcceptingRun> run_w = FindAcceptingRun(Product(*x, *y));
      if (!run_w) continue;
      const Automaton p = Product(*x, *y);
      const logic::LassoWord w = run_w->Word(p.aps());
      ADD_FAILURE() << run.Reproduce(i) << "\n"
                    << what << " is not empty for " << logic::ToString(f) << "\nwitness "
                    << logic::ToString(w) << " satisfies f: " << logic::Evaluate(f, w);
      return;
    }
  }
  // spin must have answered for most formulas, or the check proves little.
  EXPECT_LE(g_skipped * 10, run.count()) << g_skipped << " formulas skipped (spin too slow)";
}

// The X-free formulas of benchmarks/ltl/rand500.ltl (106 of them, constants included):
// the first RTLPLAN_PROPERTY_N (default 40) in file order.
TEST(SpinCrossCheck, Rand500XFreeFormulas) {
  const std::string text = testing::ReadFile(testing::SourceDir() / "benchmarks/ltl/rand500.ltl");
  const logic::ParseLinesResult parsed = logic::ParseLines(text, "rand500.ltl");
  ASSERT_TRUE(parsed.ok());
  const std::vector<std::string> aps = logic::AtomicPropositions(parsed.formulas);
  const testing::PropertyRun run(40);
  int checked = 0, skipped = 0;
  for (std::size_t k = 0; k < parsed.formulas.size() && checked + skipped < run.count(); ++k) {
    const logic::Formula& f = parsed.formulas[k];
    if (!f.is_x_free()) continue;
    const logic::Formula nf = logic::Formula::Not(f);
    const std::optional<Automaton> spin_f = Spin(f), spin_nf = Spin(nf);
    if (!spin_f || !spin_nf) {
      ++skipped;
      continue;
    }
    ++checked;
    const Automaton ours = Translate(f, {}, aps), ours_neg = Translate(nf, {}, aps);
    for (const auto& [x, y, what] : {std::tuple{&ours, &*spin_nf, "ours(f) x spin(!f)"},
                                     std::tuple{&*spin_f, &ours_neg, "spin(f) x ours(!f)"}}) {
      const Automaton p = Product(*x, *y);
      const std::optional<AcceptingRun> witness = FindAcceptingRun(p);
      if (!witness) continue;
      const logic::LassoWord w = witness->Word(p.aps());
      ADD_FAILURE() << "rand500.ltl line " << parsed.lines[k] << ": " << what
                    << " is not empty for " << logic::ToString(f) << "\nwitness "
                    << logic::ToString(w) << " satisfies f: " << logic::Evaluate(f, w);
    }
  }
  EXPECT_LE(skipped * 10, checked + skipped) << skipped << " formulas skipped (spin too slow)";
}

}  // namespace
}  // namespace rtlplan::automata
