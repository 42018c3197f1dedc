#include "rtlplan/automata/translate.h"
#include "rtlplan/core/budget.h"
#include "rtlplan/core/stack.h"

#include <algorithm>
#include <deque>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include <random>
#include "bdd_automaton.h"
#include "rtlplan/automata/product.h"
#include "rtlplan/logic/simplify.h"
#include "rtlplan/logic/word.h"
#include "scc.h"
#include "wdba.h"

namespace rtlplan::automata {
namespace {

using logic::Formula;
using logic::Op;

// One disjunct of a state's expansion: `label` now, `next` from the next step on,
// and the eventualities this choice postpones.
struct Term {
  Bdd label = kBddTrue;
  Formula next;  // conjunction of obligations; `true` when none
  AccMarks pending = 0;
};

// Builds a list of terms, merging those with the same (next, pending) by
// disjunction of their labels, in order of first appearance.
class TermList {
 public:
  explicit TermList(BddManager& m) : m_(&m) {}
  void Add(Bdd label, const Formula& next, AccMarks pending) {
    ChargeWork(4);  // a scan of a few terms, or a hash map entry
    if (label == kBddFalse || next.is_false()) return;
    const std::uint64_t key = (std::uint64_t{next.id()} << 32) | pending;
    if (terms_.size() < kLinear) {  // few terms: a scan is cheaper than a map
      for (Term& t : terms_) {
        if (t.pending == pending && t.next == next) {
          t.label = m_->Or(t.label, label);
          return;
        }
      }
    } else {
      if (index_.empty()) {
        for (std::size_t i = 0; i < terms_.size(); ++i) {
          index_.emplace((std::uint64_t{terms_[i].next.id()} << 32) | terms_[i].pending, i);
        }
      }
      if (auto it = index_.find(key); it != index_.end()) {
        Term& t = terms_[it->second];
        t.label = m_->Or(t.label, label);
        return;
      }
      index_.emplace(key, terms_.size());
    }
    terms_.push_back({label, next, pending});
  }
  std::vector<Term> Take() { return std::move(terms_); }

 private:
  static constexpr std::size_t kLinear = 16;
  BddManager* m_;
  std::vector<Term> terms_;
  std::unordered_map<std::uint64_t, std::size_t> index_;  // once there are kLinear terms
};

// The syntactic classes of Manna and Pnueli's hierarchy, on NNF formulas: safety
// (G R W X over safety), guarantee (F U M X over guarantee), and obligation (their
// Boolean combinations, X, obligation U guarantee, obligation R safety). Memoized per
// subformula: formulas share their subformulas, and a chain of 40 xor in NNF is a DAG of
// 80 nodes but a tree of 2^40 paths (found by the ltl_parse fuzzer: translate never
// ended).
class SyntacticClass {
 public:
  bool Obligation(const Formula& f) {
    if (const auto it = obligation_.find(f); it != obligation_.end()) return it->second;
    bool v = Pure(f, safety_, true) || Pure(f, guarantee_, false);
    if (!v) {
      switch (f.op()) {
        case Op::kAnd:
        case Op::kOr:
        case Op::kX:
          v = true;
          for (const Formula& c : f.children()) {
            if (!Obligation(c)) {
              v = false;
              break;
            }
          }
          break;
        case Op::kU:
          v = Obligation(f.child(0)) && Pure(f.child(1), guarantee_, false);
          break;
        case Op::kR:
          v = Obligation(f.child(0)) && Pure(f.child(1), safety_, true);
          break;
        default:
          break;
      }
    }
    obligation_.emplace(f, v);
    return v;
  }

 private:
  using Memo = std::unordered_map<Formula, bool, logic::FormulaHash>;

  // Safety (`safety`) or guarantee: no operator of the other kind anywhere below.
  bool Pure(const Formula& f, Memo& memo, bool safety) {
    if (const auto it = memo.find(f); it != memo.end()) return it->second;
    const Op op = f.op();
    const bool other = safety ? (op == Op::kF || op == Op::kU || op == Op::kM)
                              : (op == Op::kG || op == Op::kR || op == Op::kW);
    bool v = !other;
    if (v && f.num_children() > 0 && op != Op::kNot) {
      for (const Formula& c : f.children()) {
        if (!Pure(c, memo, safety)) {
          v = false;
          break;
        }
      }
    }
    memo.emplace(f, v);
    return v;
  }

  Memo safety_, guarantee_, obligation_;
};

bool IsSyntacticObligation(const Formula& f) { return SyntacticClass().Obligation(f); }

// A degeneralized candidate larger than this factor (in tenths) times the best reduced
// one is not reduced (candidates come smallest first).
constexpr std::size_t kSkipFactorTenths = 25;

// The transition-based automaton is reduced a second time, with every mark on the edges
// between SCCs, only up to this many states.
constexpr std::uint32_t kMaxStatesForSecondReduction = 15;

// Random lasso words tried on a WDBA candidate before the exact check.
constexpr int kWdbaWords = 64;

// A transient initial state is compared with the states of cycles on this many random
// lasso words, and at most kMaxEquivalenceChecks candidates are then checked exactly.
constexpr int kEquivalenceWords = 32;
constexpr int kMaxEquivalenceChecks = 2;

// A transient initial state of the result is tried against this many random lasso words
// per candidate state to absorb it, and at most kMaxAbsorbChecks candidates are then
// checked exactly.
constexpr int kAbsorbWords = 64;
constexpr int kMaxAbsorbChecks = 2;

constexpr std::uint32_t kNone = 0xffffffffu;

// Steps a new formula costs (interning it, its memo entries): tens of BDD operations.
constexpr std::uint64_t kFormulaSteps = 16;

// State-based results up to this size are tried for exact state merges, which stop once
// their checks have explored this many product states in all (a bound on the work: on the
// benchmark sets a formula needs at most 331,021).
constexpr std::uint32_t kMaxMergeStates = 64;
constexpr std::uint64_t kMaxMergeWork = std::uint64_t{1} << 20;

// The largest automaton built to decide an equivalence of two states.
constexpr std::uint32_t kMaxCheckStates = 1000;

bool SameAutomaton(const detail::BddAutomaton& x, const detail::BddAutomaton& y) {
  if (x.num_states() != y.num_states() || x.initial != y.initial || x.accepting != y.accepting) {
    return false;
  }
  for (std::uint32_t q = 0; q < x.num_states(); ++q) {
    if (x.out[q].size() != y.out[q].size()) return false;
    for (std::size_t i = 0; i < x.out[q].size(); ++i) {
      const detail::BEdge &a = x.out[q][i], &b = y.out[q][i];
      if (a.dst != b.dst || a.label != b.label || a.acc != b.acc) return false;
    }
  }
  return true;
}

class Translator {
 public:
  // `parent`: the translation this one is made for, to check something (it makes no
  // checks of its own, and shares the parent's simplifiers and their memos).
  // `merge_next`: simplify the input with `X a | X b = X(a | b)` (see Translate).
  // `optional`: the budget of the reductions (see Optional); a nested translator shares its
  // parent's.
  Translator(const TranslateOptions& o, std::vector<std::string> aps, WorkBudget* optional,
             Translator* parent = nullptr, bool merge_next = false)
      : options_(o),
        nested_(parent != nullptr),
        optional_(optional),
        own_simplifier_({.merge_next_under_or = merge_next}),
        own_state_simplifier_({.automaton_states = true, .merge_next_under_or = merge_next}),
        simplifier_(parent ? parent->simplifier_ : own_simplifier_),
        state_simplifier_(parent ? parent->state_simplifier_ : own_state_simplifier_) {
    a_.m = &m_;
    a_.aps = std::move(aps);
    for (std::size_t i = 0; i < a_.aps.size(); ++i)
      ap_index_.emplace(a_.aps[i], static_cast<int>(i));
  }

  // The formula Run translates.
  Formula Prepare(const Formula& input) {
    return options_.simplify ? simplifier_.Simplify(input) : logic::ToNnf(input);
  }

  // Runs a reduction (work that makes the result smaller, never needed for it) on the
  // budget of the reductions: when that budget runs out, the reduction under way is
  // abandoned (each works on a copy and commits at its end) and no later one starts; the
  // automaton stays correct, only larger. Returns whether it ran to its end.
  template <class F>
  bool Optional(F&& reduction) {
    if (optional_ == nullptr || optional_->exhausted()) return false;
    BudgetScope scope(optional_);
    try {
      reduction();
      return true;
    } catch (const BudgetExceeded&) {
      if (!optional_->exhausted()) throw;
      return false;
    }
  }

  Automaton Run(const Formula& input) {
    const Formula f = Prepare(input);
    BuildTableau(f);
    a_.num_acc = static_cast<int>(promises_.size());
    // Edges carry the sets of the eventualities they do not postpone.
    const AccMarks all = a_.all_marks();
    for (auto& edges : a_.out) {
      for (detail::BEdge& e : edges) e.acc = all & ~e.acc;
    }
    a_.accepting.assign(a_.num_states(), false);
    if (options_.simplify && !nested_) Optional([&] { StartInEquivalentState(); });
    // Marks between SCCs do not matter, but simulation sees them: reduce the automaton
    // with none there and, for state-based output, with all of them too.
    std::vector<detail::BddAutomaton> tgbas;
    if (options_.simulation && options_.state_based && options_.try_variants) {
      tgbas.push_back(a_);
      tgbas.back().marks_between_sccs = true;
    }
    detail::PruneUseless(a_);
    if (options_.simulation) Reduce(a_);
    if (!options_.state_based) return detail::ToAutomaton(a_);
    // (The second reduction only pays on small automata.)
    if (a_.num_states() > kMaxStatesForSecondReduction) tgbas.clear();
    std::vector<detail::BddAutomaton> reduced;
    for (detail::BddAutomaton& t : tgbas) {
      Optional([&] {
        detail::BddAutomaton c = t;
        detail::PruneUseless(c);
        detail::SimulationReduce(c);
        reduced.push_back(std::move(c));
      });
    }
    tgbas = std::move(reduced);
    tgbas.insert(tgbas.begin(), a_);
    // Degeneralization is a heuristic: try a few variants, keep the smallest.
    // Every order of the sets when there are at most 3, else rotations and their
    // reversals; each entering SCCs at the accepting level or at level 0, with or
    // without the level cache. (Mark propagation, tried too once, almost never won.)
    std::vector<detail::DegeneralizeOptions> variants(1);
    if (options_.simulation && a_.num_acc > 1) {
      const int k = a_.num_acc;
      std::vector<std::vector<int>> orders;
      std::vector<int> order(k);
      for (int i = 0; i < k; ++i) order[i] = i;
      if (k <= 3) {
        do orders.push_back(order);
        while (std::next_permutation(order.begin(), order.end()));
      } else {
        for (int r = 0; r < k && r < 4; ++r) {
          std::vector<int> rot(k);
          for (int i = 0; i < k; ++i) rot[i] = (i + r) % k;
          orders.push_back(rot);
          std::reverse(rot.begin(), rot.end());
          orders.push_back(rot);
        }
      }
      variants.clear();
      for (const auto& o : orders) {
        variants.push_back({false, o});
      }
    }
    if (options_.simulation) {
      const std::size_t base = variants.size();
      for (std::size_t i = 0; i < base; ++i) {
        detail::DegeneralizeOptions v = variants[i];
        v.enter_accepting = false;
        variants.push_back(v);
        v.use_level_cache = false;
        variants.push_back(v);
      }
    }
    if (!options_.try_variants) variants.resize(1);
    // Degeneralize every variant (the first is the result, the others reductions); reduce
    // each distinct result, keep the smallest.
    std::vector<detail::BddAutomaton> candidates;
    for (const detail::BddAutomaton& t : tgbas) {
      for (const detail::DegeneralizeOptions& v : variants) {
        if (candidates.empty()) {
          candidates.push_back(detail::Degeneralize(t, v));
          detail::PruneUseless(candidates.back());
          continue;
        }
        Optional([&] {
          detail::BddAutomaton c = detail::Degeneralize(t, v);
          detail::PruneUseless(c);
          candidates.push_back(std::move(c));
        });
      }
    }
    std::stable_sort(candidates.begin(), candidates.end(), [](const auto& x, const auto& y) {
      return std::pair(x.num_states(), x.num_edges()) < std::pair(y.num_states(), y.num_edges());
    });
    // Many variants build the same automaton: reduce each distinct one once.
    std::vector<detail::BddAutomaton> distinct;
    for (detail::BddAutomaton& c : candidates) {
      bool seen = false;
      for (const detail::BddAutomaton& d : distinct) seen = seen || SameAutomaton(c, d);
      if (!seen) distinct.push_back(std::move(c));
    }
    candidates = std::move(distinct);
    std::optional<detail::BddAutomaton> best;
    for (detail::BddAutomaton& sba : candidates) {
      // Simulation seldom halves an automaton: skip candidates that cannot win.
      if (best && sba.num_states() * 10 > best->num_states() * kSkipFactorTenths) break;
      if (options_.simulation) Reduce(sba, true);
      if (!best || std::pair(sba.num_states(), sba.num_edges()) <
                       std::pair(best->num_states(), best->num_edges())) {
        best = std::move(sba);
      }
    }
    Automaton result = detail::ToAutomaton(*best);
    // Obligations: the minimal weak deterministic automaton, when it is no larger.
    if (options_.wdba && result.num_states() > 1)
      Optional([&] {
        // L(candidate) ⊆ L(φ): first on random lasso words (most candidates that are wrong
        // accept one of them), then exactly with an automaton for ¬φ.
        auto within = [&](const Automaton& candidate) {
          std::mt19937_64 rng(2);
          for (int k = 0; k < kWdbaWords; ++k) {
            const logic::LassoWord w = logic::RandomWord(a_.aps, 3, 4, rng);
            if (Accepts(candidate, w) && !logic::Evaluate(input, w)) return false;
          }
          const detail::BddAutomaton* negation = Negation(input);
          // (Without one, the negation is too large to check: keep the automaton we have.)
          return negation && IntersectionEmpty(detail::FromAutomaton(candidate, m_), *negation);
        };
        if (std::optional<Automaton> w =
                detail::MinimizeObligation(result, within, IsSyntacticObligation(f))) {
          if (std::pair(w->num_states(), w->num_edges()) <=
              std::pair(result.num_states(), result.num_edges())) {
            result = std::move(*w);
          }
        }
      });
    if (options_.simplify && options_.try_variants) {
      Optional([&] {
        Automaton r = result;
        AbsorbTransientInitial(r, input);
        result = std::move(r);
      });
      Optional([&] {
        Automaton r = result;
        MergeStates(r, input);
        result = std::move(r);
      });
    }
    return result;
  }

  // Simulation reduction of `a` as a reduction (Optional): on a copy, committed at its end.
  void Reduce(detail::BddAutomaton& a, bool prune_backward = false) {
    Optional([&] {
      detail::BddAutomaton c = a;
      detail::SimulationReduce(c, prune_backward);
      a = std::move(c);
    });
  }

 private:
  // Greedy exact state merging on a small state-based result: merging q into p (edges
  // into q go to p, p takes q's edges, p accepts if either did) only adds runs, so the
  // language can only grow; the merge is kept when the result still has no word of ¬φ.
  // Simulation merges only states that simulate each other; this finds merges that
  // hold for the language as a whole.
  void MergeStates(Automaton& result, const Formula& input) {
    if (result.num_states() < 2 || result.num_states() > kMaxMergeStates) return;
    const detail::BddAutomaton* negation = Negation(input);
    if (!negation) return;  // too large to check: keep the automaton we have
    detail::BddAutomaton a = detail::FromAutomaton(result, m_);
    bool changed = false;
    for (std::uint32_t p = 0; p < a.num_states(); ++p) {
      for (std::uint32_t q = p + 1; q < a.num_states();) {
        if (merge_work_ > kMaxMergeWork) break;
        if (IntersectionEmpty(a, *negation, p, q)) {
          a = Quotient(a, p, q);  // q is gone: the next state is now q
          changed = true;
        } else {
          ++q;
        }
      }
    }
    if (!changed) return;
    detail::PruneUseless(a);
    result = detail::ToAutomaton(a);
  }

  // `a` (state-based) with q merged into p (p < q).
  static detail::BddAutomaton Quotient(const detail::BddAutomaton& a, std::uint32_t p,
                                       std::uint32_t q) {
    detail::BddAutomaton b = a;
    for (const detail::BEdge& e : a.out[q]) b.out[p].push_back(e);
    b.accepting[p] = a.accepting[p] || a.accepting[q];
    b.out.erase(b.out.begin() + q);
    b.accepting.erase(b.accepting.begin() + q);
    auto id = [p, q](std::uint32_t s) { return s == q ? p : s < q ? s : s - 1; };
    for (auto& edges : b.out) {
      for (detail::BEdge& e : edges) e.dst = id(e.dst);
    }
    b.initial = id(b.initial);
    detail::MergeParallelEdges(b);
    return b;
  }

  // Whether L(a) ∩ L(n) is empty: a state-based or transition-based, n transition-based
  // generalized Büchi, both labelled in this translator's manager. The product is explored on the
  // fly, depth first, merging the SCCs of back edges with the marks seen (Couvreur's check): it
  // stops at the first SCC with every set (n's, and a's accepting sources), so a merge
  // that adds a word of ¬φ is refuted without building the whole product.
  // With `into` and `merged` (state numbers of a), a is taken with `merged` merged into
  // `into`, as Quotient would make it, without building it.
  bool IntersectionEmpty(const detail::BddAutomaton& a, const detail::BddAutomaton& n,
                         std::uint32_t into = kNone, std::uint32_t merged = kNone) {
    const std::uint32_t nb = n.num_states();
    if (a.num_states() == 0 || nb == 0) return true;
    // Marks of the product: n's sets, then a's accepting sources (state-based) or sets.
    const int a_sets = a.state_based ? 1 : a.num_acc;
    if (n.num_acc + a_sets > 63) throw std::length_error("Translate: too many sets to check");
    const std::uint64_t a_mark = std::uint64_t{1} << n.num_acc;
    const std::uint64_t all = (std::uint64_t{1} << (n.num_acc + a_sets)) - 1;
    constexpr std::uint32_t kDead = 0xffffffffu;
    // The DFS number of each product state (0: not seen), in a table when the product
    // space is small and in a hash map otherwise (it is explored only where it is reached).
    const std::size_t space = std::size_t{a.num_states()} * nb;
    const bool dense = space <= (std::size_t{1} << 20);
    std::vector<std::uint32_t> table(dense ? space : 0, 0);
    std::unordered_map<std::size_t, std::uint32_t> sparse;
    auto key = [nb](std::uint32_t x, std::uint32_t y) { return std::size_t{x} * nb + y; };
    auto num = [&](std::size_t k) -> std::uint32_t& { return dense ? table[k] : sparse[k]; };
    struct Frame {
      std::uint32_t x, y;
      std::uint32_t i = 0, j = 0;  // next pair of edges: a.out[x][i], n.out[y][j]
    };
    struct Root {
      std::uint32_t num;
      std::uint64_t marks;  // of the SCC's inner edges
      std::uint64_t entry;  // of the edge it was entered by
    };
    std::vector<Frame> dfs;  // the depth-first search's stack
    std::vector<Root> roots;
    std::vector<std::size_t> live;  // visited states not yet in a finished SCC, in order
    std::uint32_t count = 0;
    auto push = [&](std::uint32_t x, std::uint32_t y, std::uint64_t entry) {
      num(key(x, y)) = ++count;
      ++merge_work_;
      roots.push_back({count, 0, entry});
      live.push_back(key(x, y));
      dfs.push_back({x, y});
    };
    auto state = [&](std::uint32_t x) { return x == merged ? into : x; };
    static const std::vector<detail::BEdge> kNoEdges;
    push(state(a.initial), n.initial, 0);
    while (!dfs.empty()) {
      Frame& f = dfs.back();
      const auto& ea = a.out[f.x];
      const auto& more = f.x == into ? a.out[merged] : kNoEdges;  // the merged state's edges
      const auto& en = n.out[f.y];
      const bool accepting = a.accepting[f.x] || (f.x == into && a.accepting[merged]);
      bool stepped = false;
      while (f.i < ea.size() + more.size()) {
        if (f.j >= en.size()) {
          ++f.i;
          f.j = 0;
          continue;
        }
        const detail::BEdge& e1 = f.i < ea.size() ? ea[f.i] : more[f.i - ea.size()];
        const detail::BEdge& e2 = en[f.j++];
        ChargeWork();
        if (m_.And(e1.label, e2.label) == kBddFalse) continue;
        const std::uint64_t marks =
            (a.state_based ? (accepting ? a_mark : 0) : std::uint64_t{e1.acc} << n.num_acc) |
            e2.acc;
        const std::uint32_t to = state(e1.dst);
        const std::uint32_t d = num(key(to, e2.dst));
        if (d == kDead) continue;
        if (d == 0) {
          push(to, e2.dst, marks);  // invalidates f
          stepped = true;
          break;
        }
        // A back or cross edge into the stack: everything above d's root is one SCC.
        std::uint64_t acc = marks;
        while (roots.back().num > d) {
          acc |= roots.back().marks | roots.back().entry;
          roots.pop_back();
        }
        roots.back().marks |= acc;
        if (roots.back().marks == all) return false;
      }
      if (stepped) continue;
      const std::uint32_t done = num(key(f.x, f.y));
      dfs.pop_back();
      if (roots.back().num == done) {  // the root of an SCC: all of it is finished
        roots.pop_back();
        while (!live.empty() && num(live.back()) >= done) {
          num(live.back()) = kDead;
          live.pop_back();
        }
      }
    }
    return true;
  }

  // When the state-based result starts in a transient state q0 (no edge comes back to
  // it), q0 can often go: its edges move to a state p on a cycle, which becomes initial.
  // Every run from q0 is then one from p, so the language can only grow; the change is
  // kept when it stays within L(φ) (random lasso words first, then exactly: the product
  // with an automaton for ¬φ is empty). E.g. GF b | FG !d: 5 states, 4 this way.
  void AbsorbTransientInitial(Automaton& result, const Formula& input) {
    const std::uint32_t n = result.num_states();
    const std::uint32_t q0 = result.initial();
    if (n < 2) return;
    for (std::uint32_t q = 0; q < n; ++q) {
      for (const Edge& e : result.out(q)) {
        if (e.dst == q0) return;  // q0 is on a cycle
      }
    }
    const std::vector<char> cyclic = OnCycle(n, [&](std::uint32_t v, auto&& visit) {
      for (const Edge& e : result.out(v)) visit(e.dst);
    });
    std::mt19937_64 rng(3);
    std::vector<logic::LassoWord> words;
    for (int k = 0; k < kAbsorbWords; ++k) words.push_back(logic::RandomWord(a_.aps, 3, 4, rng));
    std::vector<std::optional<bool>> in_language(words.size());
    int checks = kMaxAbsorbChecks;
    for (std::uint32_t p = 0; p < n && checks > 0; ++p) {
      if (p == q0 || !cyclic[p]) continue;
      Automaton candidate = WithInitialMovedTo(result, p);
      bool plausible = true;
      for (std::size_t k = 0; k < words.size() && plausible; ++k) {
        if (!Accepts(candidate, words[k])) continue;
        if (!in_language[k]) in_language[k] = logic::Evaluate(input, words[k]);
        plausible = *in_language[k];
      }
      if (!plausible) continue;
      --checks;
      const detail::BddAutomaton* negation = Negation(input);
      if (!negation) return;  // too large to check: keep the automaton we have
      if (!IntersectionEmpty(detail::FromAutomaton(candidate, m_), *negation)) continue;
      result = std::move(candidate);
      return;
    }
  }

  // `a` without its initial state, whose edges go to `p`, the new initial state.
  Automaton WithInitialMovedTo(const Automaton& a, std::uint32_t p) {
    detail::BddAutomaton b = detail::FromAutomaton(a, m_);
    const std::uint32_t q0 = b.initial;
    for (const detail::BEdge& e : b.out[q0]) b.out[p].push_back(e);
    detail::MergeParallelEdges(b);
    auto id = [q0](std::uint32_t q) { return q < q0 ? q : q - 1; };
    b.out.erase(b.out.begin() + q0);
    b.accepting.erase(b.accepting.begin() + q0);
    for (auto& edges : b.out) {
      for (detail::BEdge& e : edges) e.dst = id(e.dst);
    }
    b.initial = id(p);
    return detail::ToAutomaton(b);
  }

  // The unreduced transition-based automaton of ¬input in this translator's manager, for
  // the exact checks of the result's reductions (built once, on first need); null when
  // it has more than `max_states` tableau states.
  const detail::BddAutomaton* Negation(const Formula& input) {
    if (!negation_built_) {
      negation_built_ = true;
      try {
        negation_ = detail::FromAutomaton(Plain(Formula::Not(input), options_.max_states), m_);
      } catch (const BudgetExceeded&) {
        throw;
      } catch (const std::length_error&) {
        negation_.reset();
      }
    }
    return negation_ ? &*negation_ : nullptr;
  }

  // A plain transition-based automaton for `f`, for checks: its language is all that
  // matters. @throws std::length_error past `max_states` tableau states.
  Automaton Plain(const Formula& f, std::uint32_t max_states) {
    TranslateOptions o;
    o.state_based = false;
    o.simulation = false;
    o.wdba = false;
    o.max_states = max_states;
    return Translator(o, a_.aps, optional_, this).Run(f);
  }

  // Whether L(f) ⊆ L(g): f & !g has no accepting run ("no" when that automaton is large).
  bool Contained(const Formula& f, const Formula& g) {
    try {
      return IsEmpty(Plain(Formula::And(f, Formula::Not(g)), kMaxCheckStates));
    } catch (const BudgetExceeded&) {
      throw;
    } catch (const std::length_error&) {
      return false;
    }
  }

  // When the initial state is transient (on no cycle), start instead in a state of a
  // cycle with the same language, if there is one: the states before it then go.
  void StartInEquivalentState() {
    const std::uint32_t n = a_.num_states();
    std::vector<Formula> formula(n);
    for (const auto& [f, id] : state_ids_) formula[id] = f;
    const std::vector<char> cyclic = OnCycle(n, [&](std::uint32_t v, auto&& visit) {
      for (const detail::BEdge& e : a_.out[v]) visit(e.dst);
    });
    const std::uint32_t q0 = a_.initial;
    if (cyclic[q0]) return;
    std::mt19937_64 rng(1);
    std::vector<logic::LassoWord> words;
    std::vector<bool> expected;
    for (int k = 0; k < kEquivalenceWords; ++k) {
      words.push_back(logic::RandomWord(a_.aps, 3, 4, rng));
      expected.push_back(logic::Evaluate(formula[q0], words.back()));
    }
    int checks = kMaxEquivalenceChecks;
    for (std::uint32_t p = 0; p < n && checks > 0; ++p) {
      if (!cyclic[p]) continue;
      bool same = true;
      for (std::size_t k = 0; k < words.size() && same; ++k) {
        same = logic::Evaluate(formula[p], words[k]) == expected[k];
      }
      if (!same) continue;
      --checks;
      if (Contained(formula[q0], formula[p]) && Contained(formula[p], formula[q0])) {
        a_.initial = p;
        return;
      }
    }
  }

  // Index of the acceptance set of an eventuality, assigned on first sight.
  AccMarks PromiseBit(const Formula& f) {
    auto it = promises_.find(f);
    if (it == promises_.end()) {
      if (promises_.size() >= 32) {
        throw std::length_error("more than 32 eventualities (U, F, M) in the formula");
      }
      it = promises_.emplace(f, static_cast<int>(promises_.size())).first;
    }
    return AccMarks{1} << it->second;
  }

  std::vector<Term> Product(const std::vector<Term>& x, const std::vector<Term>& y) {
    ChargeWork(x.size() * y.size());
    TermList out(m_);
    for (const Term& a : x) {
      for (const Term& b : y) {
        const Bdd l = m_.And(a.label, b.label);
        if (l == kBddFalse) continue;
        out.Add(l, Conjunction(a.next, b.next), a.pending | b.pending);
      }
    }
    return out.Take();
  }

  // a & b, memoised: term products build the same conjunctions again and again.
  Formula Conjunction(const Formula& a, const Formula& b) {
    if (a.is_true()) return b;
    if (b.is_true() || a == b) return a;
    auto [it, fresh] = conjunctions_.try_emplace(a < b ? std::pair(a, b) : std::pair(b, a));
    if (fresh) {
      // (Building a conjunction flattens, sorts and hashes its operands.)
      ChargeWork(kFormulaSteps * (1 + a.num_children() + b.num_children()));
      it->second = Formula::And(a, b);
    }
    return it->second;
  }

  std::vector<Term> Union(const std::vector<Term>& x, const std::vector<Term>& y) {
    TermList out(m_);
    for (const Term& t : x) out.Add(t.label, t.next, t.pending);
    for (const Term& t : y) out.Add(t.label, t.next, t.pending);
    return out.Take();
  }

  std::vector<Term> Single(Bdd label, const Formula& next, AccMarks pending = 0) {
    return {Term{label, next, pending}};
  }

  // Expansion of an NNF formula into "label ∧ X next" terms (memoised).
  const std::vector<Term>& Expand(const Formula& f) {
    if (auto it = memo_.find(f); it != memo_.end()) return it->second;
    StackGuard("translating a formula");
    std::vector<Term> r = Compute(f);
    return memo_.emplace(f, std::move(r)).first->second;
  }

  Bdd ApBdd(const Formula& ap, bool positive) {
    auto it = ap_index_.find(ap.ap_name());
    if (it == ap_index_.end()) {
      throw std::invalid_argument("Translate: proposition '" + ap.ap_name() +
                                  "' is not in the given proposition list");
    }
    return positive ? m_.Var(it->second) : m_.NotVar(it->second);
  }

  std::vector<Term> Compute(const Formula& f) {
    const Formula T = Formula::True();
    switch (f.op()) {
      case Op::kTrue:
        return Single(kBddTrue, T);
      case Op::kFalse:
        return {};
      case Op::kAp:
        return Single(ApBdd(f, true), T);
      case Op::kNot:
        return Single(ApBdd(f.child(0), false), T);
      case Op::kX:
        return Single(kBddTrue, f.child(0));
      case Op::kAnd: {
        // Boolean children first: they prune the product early.
        std::vector<Formula> kids = f.children();
        std::stable_sort(kids.begin(), kids.end(), [](const Formula& a, const Formula& b) {
          return a.is_boolean() > b.is_boolean();
        });
        std::vector<Term> acc = Single(kBddTrue, T);
        for (const Formula& k : kids) {
          acc = Product(acc, Expand(k));
          if (acc.empty()) break;
        }
        return acc;
      }
      case Op::kOr: {
        std::vector<Term> acc;
        for (const Formula& k : f.children()) acc = Union(acc, Expand(k));
        return acc;
      }
      case Op::kU: {  // b | (a & X(a U b)), postponing the eventuality
        const AccMarks p = PromiseBit(f);
        return Union(Expand(f.child(1)), Product(Expand(f.child(0)), Single(kBddTrue, f, p)));
      }
      case Op::kF: {  // b | X F b
        const AccMarks p = PromiseBit(f);
        return Union(Expand(f.child(0)), Single(kBddTrue, f, p));
      }
      case Op::kM: {  // (a & b) | (b & X(a M b))
        const AccMarks p = PromiseBit(f);
        const std::vector<Term> both = Product(Expand(f.child(0)), Expand(f.child(1)));
        return Union(both, Product(Expand(f.child(1)), Single(kBddTrue, f, p)));
      }
      case Op::kR: {  // b & (a | X(a R b))
        return Product(Expand(f.child(1)), Union(Expand(f.child(0)), Single(kBddTrue, f)));
      }
      case Op::kW: {  // b | (a & X(a W b))
        return Union(Expand(f.child(1)), Product(Expand(f.child(0)), Single(kBddTrue, f)));
      }
      case Op::kG:  // b & X G b
        return Product(Expand(f.child(0)), Single(kBddTrue, f));
      default:
        throw std::logic_error("Translate: formula not in negation normal form");
    }
  }

  // Successor obligations, simplified so that equivalent conjunctions meet in
  // one state and contradictory ones vanish (sound: a state's language is that
  // of its formula, and the marks come from the source state's expansion).
  Formula Canonical(const Formula& f) {
    if (!options_.simplify) return f;
    auto it = canonical_.find(f);
    if (it != canonical_.end()) return it->second;
    Formula s = state_simplifier_.Simplify(f);
    canonical_.emplace(f, s);
    return s;
  }

  std::uint32_t StateOf(const Formula& f) {
    auto [it, fresh] = state_ids_.emplace(f, a_.num_states());
    if (fresh) {
      if (a_.num_states() >= options_.max_states) {
        throw std::length_error("the translation needs more than " +
                                WithSeparators(options_.max_states) +
                                " tableau states (--max-states raises it)");
      }
      a_.out.emplace_back();
      queue_.push_back(f);
    }
    return it->second;
  }

  void BuildTableau(const Formula& f) {
    a_.initial = StateOf(f);
    std::uint32_t q = 0;
    while (!queue_.empty()) {
      const Formula state = queue_.front();
      queue_.pop_front();
      std::vector<Term> terms = Expand(state);
      ChargeWork(terms.size() * (1 + terms.size() / 8));  // grouping and the letters kept
      // A term postponing more than another with the same successor only keeps the
      // letters the better one lacks.
      // (Terms grouped by successor, each group in the order of the list.)
      std::unordered_map<std::uint32_t, std::vector<std::size_t>> by_next;
      for (std::size_t i = 0; i < terms.size(); ++i) by_next[terms[i].next.id()].push_back(i);
      for (Term& t : terms) {
        for (const std::size_t j : by_next[t.next.id()]) {
          const Term& u = terms[j];
          if (&t == &u) continue;
          if ((u.pending & ~t.pending) == 0 && u.pending != t.pending) {
            t.label = m_.Diff(t.label, u.label);
          }
        }
      }
      for (const Term& t : terms) {
        if (t.label == kBddFalse) continue;
        const Formula next = Canonical(t.next);
        if (next.is_false()) continue;
        const std::uint32_t dst = StateOf(next);
        // Marks are stored as "pending" for now; Run() complements them.
        a_.out[q].push_back({dst, t.label, t.pending});
      }
      ++q;
    }
  }

  const TranslateOptions& options_;
  const bool nested_ = false;
  WorkBudget* optional_ = nullptr;
  BddManager m_;
  detail::BddAutomaton a_;
  std::unordered_map<std::string, int> ap_index_;
  std::unordered_map<Formula, int, logic::FormulaHash> promises_;
  std::unordered_map<Formula, std::vector<Term>, logic::FormulaHash> memo_;
  std::unordered_map<Formula, std::uint32_t, logic::FormulaHash> state_ids_;
  std::unordered_map<Formula, Formula, logic::FormulaHash> canonical_;
  struct PairHash {
    std::size_t operator()(const std::pair<Formula, Formula>& p) const noexcept {
      return static_cast<std::size_t>(p.first.hash() * 0x9e3779b97f4a7c15ULL ^ p.second.hash());
    }
  };
  std::unordered_map<std::pair<Formula, Formula>, Formula, PairHash> conjunctions_;
  logic::FormulaSimplifier own_simplifier_;
  logic::FormulaSimplifier own_state_simplifier_;
  logic::FormulaSimplifier& simplifier_;
  logic::FormulaSimplifier& state_simplifier_;
  std::deque<Formula> queue_;
  std::uint64_t merge_work_ = 0;  // product states explored by the exact checks
  bool negation_built_ = false;
  std::optional<detail::BddAutomaton> negation_;
};

}  // namespace

Automaton Translate(const logic::Formula& f, const TranslateOptions& options,
                    const std::vector<std::string>& aps, TranslateWork* work) {
  std::vector<std::string> names = aps.empty() ? logic::AtomicPropositions(f) : aps;
  if (names.size() > 64) {
    throw std::length_error("more than 64 propositions (" + std::to_string(names.size()) + ")");
  }
  // Two budgets of max_work steps: the translation's own work, whose end is an error, and
  // the reductions', whose end only stops reducing.
  WorkBudget needed(options.max_work, "the translation", "--max-work");
  WorkBudget reductions(options.max_work, "the reductions", "--max-work");
  struct Report {
    TranslateWork* work;
    const WorkBudget &needed, &reductions;
    ~Report() {
      if (work) *work = {needed.used(), reductions.used(), reductions.exhausted()};
    }
  } report{work, needed, reductions};
  BudgetScope scope(&needed);
  Translator first(options, names, &reductions);
  Automaton a = first.Run(f);
  // Whether `X a | X b` is better kept apart or merged depends on the formula: when the
  // choice changes the simplified input, translate it both ways and keep the smaller (a
  // reduction too: on the reductions' budget).
  if (options.simplify && options.try_variants && !reductions.exhausted()) {
    std::optional<Automaton> b;
    {
      BudgetScope second_scope(&reductions);
      try {
        Translator second(options, names, &reductions, nullptr, /*merge_next=*/true);
        if (!(second.Prepare(f) == first.Prepare(f))) b = second.Run(f);
      } catch (const BudgetExceeded&) {
        if (!reductions.exhausted()) throw;
      } catch (const std::length_error&) {
        // (Over max_states this way: the first form stands.)
      }
    }
    if (b && std::pair(b->num_states(), b->num_edges()) < std::pair(a.num_states(), a.num_edges()))
      return std::move(*b);
  }
  return a;
}

}  // namespace rtlplan::automata
