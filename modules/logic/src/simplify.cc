#include "rtlplan/logic/simplify.h"
#include "rtlplan/core/budget.h"
#include "rtlplan/core/stack.h"

#include <algorithm>
#include <map>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace rtlplan::logic {
namespace {

using F = Formula;
using FormulaSet = std::unordered_set<Formula, FormulaHash>;

// Negation normal form, memoised on (formula, polarity).
class NnfBuilder {
 public:
  Formula Run(const Formula& f, bool negated) {
    auto& memo = negated ? negative_ : positive_;
    if (auto it = memo.find(f); it != memo.end()) return it->second;
    StackGuard("simplifying a formula");
    ChargeWork(1 + f.num_children());
    Formula r = Build(f, negated);
    memo.emplace(f, r);
    return r;
  }

 private:
  std::vector<Formula> Children(const Formula& f, bool negated) {
    std::vector<Formula> out;
    out.reserve(f.num_children());
    for (std::size_t i = 0; i < f.num_children(); ++i) out.push_back(Run(f.child(i), negated));
    return out;
  }

  Formula Build(const Formula& f, bool neg) {
    switch (f.op()) {
      case Op::kTrue:
      case Op::kFalse:
        return F::Constant(f.is_true() != neg);
      case Op::kAp:
        return neg ? F::Not(f) : f;
      case Op::kNot:
        return Run(f.child(0), !neg);
      case Op::kX:
        return F::X(Run(f.child(0), neg));
      case Op::kF:
        return neg ? F::G(Run(f.child(0), true)) : F::F(Run(f.child(0), false));
      case Op::kG:
        return neg ? F::F(Run(f.child(0), true)) : F::G(Run(f.child(0), false));
      case Op::kAnd:
        return neg ? F::Or(Children(f, true)) : F::And(Children(f, false));
      case Op::kOr:
        return neg ? F::And(Children(f, true)) : F::Or(Children(f, false));
      case Op::kImplies:  // a -> b = !a | b;  !(a -> b) = a & !b
        return neg ? F::And(Run(f.child(0), false), Run(f.child(1), true))
                   : F::Or(Run(f.child(0), true), Run(f.child(1), false));
      case Op::kEquiv:
      case Op::kXor: {
        // a <-> b = (a & b) | (!a & !b);  a xor b = !(a <-> b) = (a & !b) | (!a & b)
        const bool equiv = (f.op() == Op::kEquiv) != neg;
        const Formula a = Run(f.child(0), false), na = Run(f.child(0), true);
        const Formula b = Run(f.child(1), false), nb = Run(f.child(1), true);
        return equiv ? F::Or(F::And(a, b), F::And(na, nb)) : F::Or(F::And(a, nb), F::And(na, b));
      }
      case Op::kU:  // !(a U b) = !a R !b
        return neg ? F::R(Run(f.child(0), true), Run(f.child(1), true))
                   : F::U(Run(f.child(0), false), Run(f.child(1), false));
      case Op::kR:
        return neg ? F::U(Run(f.child(0), true), Run(f.child(1), true))
                   : F::R(Run(f.child(0), false), Run(f.child(1), false));
      case Op::kW:  // !(a W b) = !a M !b
        return neg ? F::M(Run(f.child(0), true), Run(f.child(1), true))
                   : F::W(Run(f.child(0), false), Run(f.child(1), false));
      case Op::kM:
        return neg ? F::W(Run(f.child(0), true), Run(f.child(1), true))
                   : F::M(Run(f.child(0), false), Run(f.child(1), false));
    }
    return f;
  }

  std::unordered_map<Formula, Formula, FormulaHash> positive_, negative_;
};

class Simplifier {
 public:
  explicit Simplifier(bool for_states = false, bool merge_next_under_or = false)
      : for_states_(for_states), merge_next_under_or_(merge_next_under_or) {}
  Formula Run(const Formula& f) { return Simp(nnf_.Run(f, false)); }

 private:
  // Simplifies an NNF formula: children first, then rewrites at the top until stable.
  Formula Simp(const Formula& f) {
    if (f.num_children() == 0) return f;
    if (auto it = memo_.find(f); it != memo_.end()) return it->second;
    StackGuard("simplifying a formula");
    ChargeWork(1 + f.num_children());
    std::vector<Formula> kids;
    kids.reserve(f.num_children());
    for (std::size_t i = 0; i < f.num_children(); ++i) kids.push_back(Simp(f.child(i)));
    Formula g = f.op() == Op::kNot ? f : F::Make(f.op(), std::move(kids));
    Formula h = RewriteTop(g);
    if (!(h == g)) {
      // The rewrite may have built new subformulas: simplify the result too.
      if (++active_ < kMaxNesting)
        g = Simp(h);
      else
        g = h;
      --active_;
    }
    memo_.emplace(f, g);
    return g;
  }

  static constexpr int kMaxNesting = 256;

  Formula RewriteTop(const Formula& g) {
    switch (g.op()) {
      case Op::kX:
        return RewriteX(g);
      case Op::kF:
        return RewriteF(g);
      case Op::kG:
        return RewriteG(g);
      case Op::kU:
        return RewriteU(g);
      case Op::kR:
        return RewriteR(g);
      case Op::kW:
        return RewriteW(g);
      case Op::kM:
        return RewriteM(g);
      case Op::kAnd:
      case Op::kOr:
        return RewriteNary(g);
      default:
        return g;
    }
  }

  Formula RewriteX(const Formula& g) {
    const Formula& a = g.child(0);
    if (a.is_constant()) return a;
    if (a.is_eventual() && a.is_universal()) return a;  // X s = s for suspendable s
    return g;
  }

  static bool Suspendable(const Formula& f) { return f.is_eventual() && f.is_universal(); }

  // The children of an n-ary `op` node split into suspendable ones and the others.
  static void SplitSuspendable(const Formula& f, std::vector<Formula>& susp,
                               std::vector<Formula>& rest) {
    for (const Formula& k : f.children()) (Suspendable(k) ? susp : rest).push_back(k);
  }

  // `f` without its top-level X, for a child of `GF(... | X f | ...)` or
  // `FG(... & X f & ...)` (GF(a | X b) = GF a | GF b = GF(a | b)).
  static Formula WithoutX(const Formula& f, Op n_ary) {
    if (f.op() == Op::kX) return f.child(0);
    if (f.op() != n_ary) return f;
    std::vector<Formula> kids;
    bool changed = false;
    for (const Formula& k : f.children()) {
      changed = changed || k.op() == Op::kX;
      kids.push_back(k.op() == Op::kX ? k.child(0) : k);
    }
    if (!changed) return f;
    return Nary(n_ary, std::move(kids));
  }

  // The suspendable children of an `n_ary` node, as one formula (0 when none, or when
  // every child is suspendable: then the node is, and other rules apply).
  static Formula SuspendableOf(const Formula& f, Op n_ary) { return PartOf(f, n_ary, Suspendable); }

  // The children of an `n_ary` node for which `pred` holds, as one formula (0 when none,
  // or when every child does).
  template <class Pred>
  static Formula PartOf(const Formula& f, Op n_ary, Pred pred) {
    if (f.op() != n_ary) return F::False();
    std::vector<Formula> part;
    for (const Formula& k : f.children()) {
      if (pred(k)) part.push_back(k);
    }
    if (part.empty() || part.size() == f.num_children()) return F::False();
    return Nary(n_ary, std::move(part));
  }
  static bool Eventual(const Formula& f) { return f.is_eventual(); }
  static bool Universal(const Formula& f) { return f.is_universal(); }

  // `f` (n-ary) without the children that make up `part`.
  static Formula Without(const Formula& f, const Formula& part) {
    std::vector<Formula> rest;
    for (const Formula& k : f.children()) {
      const bool in_part = part.op() == f.op()
                               ? std::find(part.children().begin(), part.children().end(), k) !=
                                     part.children().end()
                               : k == part;
      if (!in_part) rest.push_back(k);
    }
    return Nary(f.op(), std::move(rest));
  }

  // An n-ary node with `X k` children replaced by k where `keep(k)` holds.
  template <class Pred>
  static Formula WithoutXOf(const Formula& f, Pred keep) {
    std::vector<Formula> kids;
    bool changed = false;
    for (const Formula& k : f.children()) {
      const bool drop = k.op() == Op::kX && keep(k.child(0));
      changed = changed || drop;
      kids.push_back(drop ? k.child(0) : k);
    }
    return changed ? Nary(f.op(), std::move(kids)) : f;
  }

  static Formula Nary(Op op, std::vector<Formula> kids) {
    return op == Op::kAnd ? F::And(std::move(kids)) : F::Or(std::move(kids));
  }

  Formula RewriteF(const Formula& g) {
    const Formula& a = g.child(0);
    if (a.is_eventual()) return a;  // covers constants, F F a, F G F a
    switch (a.op()) {
      case Op::kU:
        return F::F(a.child(1));  // F(a U b) = F b
      case Op::kM:
        return F::F(F::And(a.child(0), a.child(1)));  // F(a M b) = F(a & b)
      case Op::kX:
        return F::X(F::F(a.child(0)));  // F X a = X F a
      case Op::kAnd:
      case Op::kOr: {
        // Suspendable s (s = F s = G s) leave: F(s & b) = s & F b, F(s | b) = s | F b.
        std::vector<Formula> susp, rest;
        SplitSuspendable(a, susp, rest);
        if (susp.empty()) {
          // F(a | X u) = F(a | u) for universal u (F X u = F u is suspendable).
          if (a.op() != Op::kOr) return g;
          const Formula without = WithoutXOf(a, [](const Formula& k) { return k.is_universal(); });
          return without == a ? g : F::F(without);
        }
        susp.push_back(F::F(Nary(a.op(), std::move(rest))));
        return Nary(a.op(), std::move(susp));
      }
      case Op::kG: {  // FG(a & X b) = FG(a & b)
        const Formula inner = WithoutX(a.child(0), Op::kAnd);
        if (inner == a.child(0)) return g;
        return F::F(F::G(inner));
      }
      default:
        return g;
    }
  }

  Formula RewriteG(const Formula& g) {
    const Formula& a = g.child(0);
    if (a.is_universal()) return a;  // covers constants, G G a, G F G a
    switch (a.op()) {
      case Op::kR:
        return F::G(a.child(1));  // G(a R b) = G b
      case Op::kW:
        return F::G(F::Or(a.child(0), a.child(1)));  // G(a W b) = G(a | b)
      case Op::kM:
        return F::G(F::And(F::F(a.child(0)), a.child(1)));  // G(a M b) = G(F a & b)
      case Op::kX:
        return F::X(F::G(a.child(0)));  // G X a = X G a
      case Op::kAnd:
      case Op::kOr: {
        // G(s & b) = s & G b, G(s | b) = s | G b for suspendable s.
        std::vector<Formula> susp, rest;
        SplitSuspendable(a, susp, rest);
        if (!susp.empty()) {
          susp.push_back(F::G(Nary(a.op(), std::move(rest))));
          return Nary(a.op(), std::move(susp));
        }
        // G(a & X e) = G(a & e) for eventual e (G X e = G e is suspendable).
        if (a.op() == Op::kAnd) {
          const Formula without = WithoutXOf(a, [](const Formula& k) { return k.is_eventual(); });
          if (!(without == a)) return F::G(without);
        }
        // G(a & b) = 0 when G a contradicts G b (G(!c & F c)).
        if (a.op() == Op::kAnd && a.num_children() <= kMaxImplicationChildren) {
          for (const Formula& x : a.children()) {
            for (const Formula& y : a.children()) {
              if (!(x == y) && Implies(F::G(x), nnf_.Run(F::G(y), true))) return F::False();
            }
          }
        }
        return g;
      }
      case Op::kF: {  // GF(a | X b) = GF(a | b)
        const Formula inner = WithoutX(a.child(0), Op::kOr);
        if (inner == a.child(0)) return g;
        return F::G(F::F(inner));
      }
      default:
        return g;
    }
  }

  Formula RewriteU(const Formula& g) {
    const Formula& a = g.child(0);
    const Formula& b = g.child(1);
    if (b.is_constant()) return b;
    if (a.is_true()) return F::F(b);
    if (a.is_false() || a == b || b.is_eventual()) return b;
    if (b.op() == Op::kU && b.child(0) == a) return b;  // a U (a U b) = a U b
    if (a.op() == Op::kU && a.child(1) == b) return a;  // (a U b) U b = a U b
    if (a.op() == Op::kX && b.op() == Op::kX) return F::X(F::U(a.child(0), b.child(0)));
    if (Implies(a, b)) return b;                        // a => b: a U b = b
    if (Implies(nnf_.Run(a, true), b)) return F::F(b);  // !a => b: a U b = F b
    // a U (e | b) = e | (a U b) for eventual e (a U e = e), and a U (s & b) = s & (a U b)
    // for suspendable s.
    if (const Formula e = PartOf(b, Op::kOr, Eventual); !e.is_false()) {
      return F::Or(e, F::U(a, Without(b, e)));
    }
    if (const Formula s = SuspendableOf(b, Op::kAnd); !s.is_false()) {
      return F::And(s, F::U(a, Without(b, s)));
    }
    return g;
  }

  Formula RewriteR(const Formula& g) {
    const Formula& a = g.child(0);
    const Formula& b = g.child(1);
    if (b.is_constant()) return b;
    if (a.is_false()) return F::G(b);
    if (a.is_true() || a == b || b.is_universal()) return b;
    if (b.op() == Op::kR && b.child(0) == a) return b;  // a R (a R b) = a R b
    if (a.op() == Op::kR && a.child(1) == b) return a;  // (a R b) R b = a R b
    if (a.op() == Op::kX && b.op() == Op::kX) return F::X(F::R(a.child(0), b.child(0)));
    if (Implies(b, a)) return b;                        // b => a: a R b = b
    if (Implies(a, nnf_.Run(b, true))) return F::G(b);  // a => !b: a R b = G b
    // a R (u & b) = u & (a R b) for universal u (a R u = u), and a R (s | b) = s | (a R b)
    // for suspendable s.
    if (const Formula u = PartOf(b, Op::kAnd, Universal); !u.is_false()) {
      return F::And(u, F::R(a, Without(b, u)));
    }
    if (const Formula s = SuspendableOf(b, Op::kOr); !s.is_false()) {
      return F::Or(s, F::R(a, Without(b, s)));
    }
    return g;
  }

  Formula RewriteW(const Formula& g) {
    const Formula& a = g.child(0);
    const Formula& b = g.child(1);
    if (b.is_true() || a.is_true()) return F::True();
    if (b.is_false()) return F::G(a);
    if (a.is_false() || a == b) return b;
    if (b.op() == Op::kW && b.child(0) == a) return b;  // a W (a W b) = a W b
    if (a.op() == Op::kW && a.child(1) == b) return a;  // (a W b) W b = a W b
    if (a.op() == Op::kX && b.op() == Op::kX) return F::X(F::W(a.child(0), b.child(0)));
    if (a.is_universal()) return F::Or(a, b);                          // u W b = u | b
    if (a.is_eventual() && b.is_eventual()) return F::Or(b, F::G(a));  // e W f = f | G e
    // A suspendable s (s = F s = G s) holds everywhere or nowhere:
    // (s | a) W b = s | (a W b) and a W (s | b) = s | (a W b).
    if (const Formula s = SuspendableOf(a, Op::kOr); !s.is_false()) {
      return F::Or(s, F::W(Without(a, s), b));
    }
    // a W (e | b) = e | (a W b) for eventual e (a W e = e | G a, and G a implies a W b).
    if (const Formula e = PartOf(b, Op::kOr, Eventual); !e.is_false()) {
      return F::Or(e, F::W(a, Without(b, e)));
    }
    if (Implies(a, b)) return b;                          // a => b: a W b = b
    if (Implies(nnf_.Run(a, true), b)) return F::True();  // !a => b: a W b = 1
    return g;
  }

  Formula RewriteM(const Formula& g) {
    const Formula& a = g.child(0);
    const Formula& b = g.child(1);
    if (b.is_false() || a.is_false()) return F::False();
    if (b.is_true()) return F::F(a);
    if (a.is_true() || a == b) return b;
    if (a.is_eventual()) return F::And(a, b);           // e M b = e & b (dual of u W b = u | b)
    if (b.op() == Op::kM && b.child(0) == a) return b;  // a M (a M b) = a M b
    if (a.op() == Op::kM && a.child(1) == b) return a;  // (a M b) M b = a M b
    if (a.op() == Op::kX && b.op() == Op::kX) return F::X(F::M(a.child(0), b.child(0)));
    if (b.is_universal()) return F::And(F::F(a), b);       // a M u = F a & u
    if (b.is_eventual()) return F::F(F::And(a, b));        // a M e = F(a & e)
    if (Implies(b, a)) return b;                           // b => a: a M b = b
    if (Implies(a, nnf_.Run(b, true))) return F::False();  // a => !b: a M b = 0
    // a M (u & b) = u & (a M b) for universal u (u holds wherever a M b needs it once it
    // holds at the start).
    if (const Formula u = PartOf(b, Op::kAnd, Universal); !u.is_false()) {
      return F::And(u, F::M(a, Without(b, u)));
    }
    return g;
  }

  // Rules for `&` (and, dually, `|`): complements, absorption, merging.
  Formula RewriteNary(const Formula& g) {
    const bool is_and = g.op() == Op::kAnd;
    const Op dual = is_and ? Op::kOr : Op::kAnd;
    const std::vector<Formula>& kids = g.children();
    ChargeWork(kids.size());
    const FormulaSet present(kids.begin(), kids.end());

    // p & !p = 0 (and any f with its NNF negation); p | !p = 1.
    for (const Formula& k : kids) {
      const Formula negated = k.op() == Op::kNot ? k.child(0) : nnf_.Run(k, true);
      if (present.count(negated) != 0) return F::Constant(!is_and);
    }

    // Syntactic implication (Somenzi & Bloem): in a conjunction a child implied by
    // another goes, and a child implying another's negation makes it false; dually
    // for disjunctions.
    if (kids.size() <= kMaxImplicationChildren) {
      for (std::size_t i = 0; i < kids.size(); ++i) {
        for (std::size_t j = 0; j < kids.size(); ++j) {
          if (i == j) continue;
          if (is_and ? Implies(kids[i], nnf_.Run(kids[j], true))
                     : Implies(nnf_.Run(kids[i], true), kids[j])) {
            return F::Constant(!is_and);
          }
        }
      }
      std::vector<Formula> kept_impl;
      std::vector<char> gone(kids.size(), 0);
      bool dropped = false;
      for (std::size_t i = 0; i < kids.size(); ++i) {
        bool redundant = false;
        for (std::size_t j = 0; j < kids.size() && !redundant; ++j) {
          // Only a child still kept may cover another: a cycle of covers keeps one.
          if (i == j || gone[j]) continue;
          // In `&`, kids[i] goes when another implies it; in `|`, when it implies
          // another. Equal strength: keep the first.
          // For automaton states, a conjunct goes only when another one contains it step by
          // step (see StepwiseImplies).
          const bool covered =
              is_and ? ConjunctImplies(kids[j], kids[i]) : Implies(kids[i], kids[j]);
          if (!covered) continue;
          const bool mutual =
              is_and ? ConjunctImplies(kids[i], kids[j]) : Implies(kids[j], kids[i]);
          redundant = !mutual || j < i;
        }
        if (redundant) {
          dropped = true;
          gone[i] = 1;
        } else {
          kept_impl.push_back(kids[i]);
        }
      }
      if (dropped) return is_and ? F::And(std::move(kept_impl)) : F::Or(std::move(kept_impl));
    }

    // Absorption: a & (a | b) = a;  a | (a & b) = a.
    std::vector<Formula> kept;
    kept.reserve(kids.size());
    bool changed = false;
    for (const Formula& k : kids) {
      bool absorbed = false;
      if (k.op() == dual) {
        for (std::size_t i = 0; i < k.num_children() && !absorbed; ++i) {
          absorbed = present.count(k.child(i)) != 0;
        }
      }
      if (absorbed) {
        changed = true;
        continue;
      }
      // a | (!a & b) = a | b;  a & (!a | b) = a & b.
      if (k.op() == dual) {
        std::vector<Formula> inner;
        for (const Formula& x : k.children()) {
          const Formula negated = x.op() == Op::kNot ? x.child(0) : nnf_.Run(x, true);
          if (present.count(negated) == 0) inner.push_back(x);
        }
        if (inner.size() < k.num_children()) {
          changed = true;
          kept.push_back(Nary(dual, std::move(inner)));
          continue;
        }
      }
      kept.push_back(k);
    }

    // Merging. For `&`: G, X, F G children merge; U and W by their right operand,
    // R and M by their left. For `|`: F, X, G F; U and W by left, R and M by right.
    const Op unary_merge = is_and ? Op::kG : Op::kF;
    const Op inner_merge = is_and ? Op::kF : Op::kG;  // F G a & F G b, G F a | G F b
    std::vector<Formula> unary_args, x_args, nested_args, rest;
    std::map<std::pair<Op, std::uint32_t>, std::vector<Formula>> groups;  // (op, shared id)
    std::map<std::pair<Op, std::uint32_t>, Formula> shared;
    for (const Formula& k : kept) {
      const Op op = k.op();
      if (op == unary_merge) {
        unary_args.push_back(k.child(0));
      } else if (op == Op::kX && (is_and || merge_next_under_or_)) {
        x_args.push_back(k.child(0));
      } else if (op == inner_merge && k.child(0).op() == unary_merge) {
        nested_args.push_back(k.child(0).child(0));
      } else if (op == Op::kU || op == Op::kW || op == Op::kR || op == Op::kM) {
        // Which operand is shared for this operator under this connective.
        const bool share_right = (op == Op::kU || op == Op::kW) == is_and;
        const Formula common = share_right ? k.child(1) : k.child(0);
        const auto key = std::make_pair(op, common.id());
        groups[key].push_back(share_right ? k.child(0) : k.child(1));
        shared.emplace(key, common);
      } else {
        rest.push_back(k);
      }
    }
    auto combine = [&](std::vector<Formula> args) {
      return is_and ? F::And(std::move(args)) : F::Or(std::move(args));
    };
    std::vector<Formula> out = rest;
    auto emit = [&](std::vector<Formula>& args, auto make) {
      if (args.empty()) return;
      if (args.size() > 1) changed = true;
      out.push_back(args.size() == 1 ? make(args[0]) : make(combine(args)));
    };
    emit(unary_args, [&](const Formula& a) { return F::Make(unary_merge, {a}); });
    emit(x_args, [](const Formula& a) { return F::X(a); });
    emit(nested_args,
         [&](const Formula& a) { return F::Make(inner_merge, {F::Make(unary_merge, {a})}); });
    for (auto& [key, args] : groups) {
      const Op op = key.first;
      const Formula& common = shared.at(key);
      const bool share_right = (op == Op::kU || op == Op::kW) == is_and;
      emit(args, [&](const Formula& a) {
        return share_right ? F::Make(op, {a, common}) : F::Make(op, {common, a});
      });
    }
    if (!changed) return g;
    return combine(std::move(out));
  }

  static constexpr std::size_t kMaxImplicationChildren = 16;

  bool ConjunctImplies(const Formula& f, const Formula& g) {
    return for_states_ ? StepwiseImplies(f, g) : Implies(f, g);
  }

  // f => g such that every step f's expansion allows is one g's expansion allows with the
  // same or fewer postponed eventualities: f carries each obligation of g itself (G a => a,
  // a R b => b, c => a U c, ...), never through a delay (F x => F y when x => F y holds,
  // but F x postponed is not F y postponed). Only such a g may be dropped from an automaton
  // state: an implied eventuality dropped through a delay is never tracked, and a run
  // could postpone it forever (G F(a & F b) with F b dropped accepts (a !b)^w).
  bool StepwiseImplies(const Formula& f, const Formula& g) {
    if (f == g || f.is_false() || g.is_true()) return true;
    if (f.is_true() || g.is_false()) return false;
    if (f.is_boolean() && g.is_boolean()) return Implies(f, g);
    const std::uint64_t key = (std::uint64_t{f.id()} << 32) | g.id();
    if (auto it = stepwise_memo_.find(key); it != stepwise_memo_.end()) return it->second;
    if (++implies_depth_ > 64) {
      --implies_depth_;
      return false;
    }
    ChargeWork();
    const bool r = StepwiseUncached(f, g);
    --implies_depth_;
    stepwise_memo_.emplace(key, r);
    return r;
  }

  bool StepwiseUncached(const Formula& f, const Formula& g) {
    // Structure of g first.
    switch (g.op()) {
      case Op::kAnd:
        if (std::all_of(g.children().begin(), g.children().end(),
                        [&](const Formula& k) { return StepwiseImplies(f, k); })) {
          return true;
        }
        break;
      case Op::kOr:
        for (const Formula& k : g.children()) {
          if (StepwiseImplies(f, k)) return true;
        }
        break;
      case Op::kF:  // every step of f fulfils F h
      case Op::kU:
        if (StepwiseImplies(f, g.child(g.op() == Op::kF ? 0 : 1))) return true;
        break;
      case Op::kW:
        if (StepwiseImplies(f, g.child(1))) return true;
        if (f.op() == Op::kG && StepwiseImplies(f.child(0), g.child(0))) return true;
        break;
      case Op::kR:
      case Op::kM:
        if (StepwiseImplies(f, g.child(0)) && StepwiseImplies(f, g.child(1))) return true;
        if (g.op() == Op::kR && f.op() == Op::kG && StepwiseImplies(f.child(0), g.child(1))) {
          return true;
        }
        break;
      case Op::kG:
        if (f.op() == Op::kG && StepwiseImplies(f.child(0), g.child(0))) return true;
        break;
      case Op::kX:
        if (f.op() == Op::kX && StepwiseImplies(f.child(0), g.child(0))) return true;
        if (f.op() == Op::kG && StepwiseImplies(f, g.child(0))) return true;
        break;
      default:
        break;
    }
    // Then structure of f.
    switch (f.op()) {
      case Op::kAnd:
        for (const Formula& k : f.children()) {
          if (StepwiseImplies(k, g)) return true;
        }
        return false;
      case Op::kOr:
        return std::all_of(f.children().begin(), f.children().end(),
                           [&](const Formula& k) { return StepwiseImplies(k, g); });
      case Op::kG:  // G a = a & X G a
        return StepwiseImplies(f.child(0), g);
      case Op::kU:  // a U b = b | a & X(a U b)
      case Op::kW:
        return StepwiseImplies(f.child(0), g) && StepwiseImplies(f.child(1), g);
      case Op::kR:  // a R b = b & (a | X(a R b))
      case Op::kM:  // a M b = b & (a | X(a M b))
        return StepwiseImplies(f.child(1), g);
      default:
        return false;
    }
  }

  // f => g, decided syntactically (sound, incomplete), on NNF formulas; memoised.
  bool Implies(const Formula& f, const Formula& g) {
    if (f == g || f.is_false() || g.is_true()) return true;
    if (f.is_true() || g.is_false()) return false;
    if (f.is_literal() && g.is_literal()) return false;  // distinct literals: no memo needed
    if (g.is_literal() && f.op() != Op::kAnd && f.op() != Op::kOr && f.op() != Op::kG &&
        f.op() != Op::kR && f.op() != Op::kM && f.op() != Op::kU && f.op() != Op::kW) {
      return false;  // only these can imply a literal other than itself
    }
    const std::uint64_t key = (std::uint64_t{f.id()} << 32) | g.id();
    if (auto it = implies_memo_.find(key); it != implies_memo_.end()) return it->second;
    if (++implies_depth_ > 64) {
      --implies_depth_;
      return false;
    }
    ChargeWork();
    const bool r = ImpliesUncached(f, g);
    --implies_depth_;
    implies_memo_.emplace(key, r);
    return r;
  }

  bool ImpliesUncached(const Formula& f, const Formula& g) {
    // A purely eventual g (g = F g) follows from F x, x U b, a M b, X x as soon as the
    // operand that must eventually hold implies g.
    if (g.is_eventual()) {
      switch (f.op()) {
        case Op::kF:
        case Op::kX:
          if (Implies(f.child(0), g)) return true;
          break;
        case Op::kU:
          if (Implies(f.child(1), g)) return true;
          break;
        case Op::kM:  // a M b => F a and F b
          if (Implies(f.child(0), g) || Implies(f.child(1), g)) return true;
          break;
        default:
          break;
      }
    }
    // A purely universal f (f = G f) implies G h, X h, a W h, a R h whenever it implies h.
    const bool universal = f.is_universal();
    // Structure of g first.
    switch (g.op()) {
      case Op::kAnd:
        if (std::all_of(g.children().begin(), g.children().end(),
                        [&](const Formula& k) { return Implies(f, k); })) {
          return true;
        }
        break;
      case Op::kOr:
        for (const Formula& k : g.children()) {
          if (Implies(f, k)) return true;
        }
        break;
      case Op::kF:  // f => g1 => F g1
        if (Implies(f, g.child(0))) return true;
        break;
      case Op::kG:
        if (universal && Implies(f, g.child(0))) return true;
        if (f.op() == Op::kG && Implies(f.child(0), g.child(0))) return true;
        if (f.op() == Op::kR && f.child(0).is_false() && Implies(f.child(1), g.child(0)))
          return true;
        break;
      case Op::kU:  // f => b implies f => a U b
        if (Implies(f, g.child(1))) return true;
        if (f.op() == Op::kU && Implies(f.child(0), g.child(0)) &&
            Implies(f.child(1), g.child(1))) {
          return true;
        }
        // c M d = d U (c & d)
        if (f.op() == Op::kM && Implies(f.child(1), g.child(0)) &&
            (Implies(f.child(0), g.child(1)) || Implies(f.child(1), g.child(1)))) {
          return true;
        }
        break;
      case Op::kW:
        if (Implies(f, g.child(1))) return true;
        if (universal && Implies(f, g.child(0))) return true;
        if ((f.op() == Op::kU || f.op() == Op::kW) && Implies(f.child(0), g.child(0)) &&
            Implies(f.child(1), g.child(1))) {
          return true;
        }
        if (f.op() == Op::kG && Implies(f.child(0), g.child(0))) return true;
        // c R d = d W (c & d), and likewise for M
        if ((f.op() == Op::kR || f.op() == Op::kM) && Implies(f.child(1), g.child(0)) &&
            (Implies(f.child(0), g.child(1)) || Implies(f.child(1), g.child(1)))) {
          return true;
        }
        break;
      case Op::kR:  // a & b => a R b
        if (Implies(f, g.child(0)) && Implies(f, g.child(1))) return true;
        if (universal && Implies(f, g.child(1))) return true;
        if ((f.op() == Op::kR || f.op() == Op::kM) && Implies(f.child(0), g.child(0)) &&
            Implies(f.child(1), g.child(1))) {
          return true;
        }
        if (f.op() == Op::kG && Implies(f.child(0), g.child(1))) return true;
        // a R b = b W (a & b)
        if ((f.op() == Op::kU || f.op() == Op::kW) && Implies(f.child(0), g.child(1)) &&
            Implies(f.child(1), g.child(0)) && Implies(f.child(1), g.child(1))) {
          return true;
        }
        break;
      case Op::kM:
        if (Implies(f, g.child(0)) && Implies(f, g.child(1))) return true;
        if (f.op() == Op::kM && Implies(f.child(0), g.child(0)) &&
            Implies(f.child(1), g.child(1))) {
          return true;
        }
        // a M b = b U (a & b)
        if (f.op() == Op::kU && Implies(f.child(0), g.child(1)) &&
            Implies(f.child(1), g.child(0)) && Implies(f.child(1), g.child(1))) {
          return true;
        }
        break;
      case Op::kX:
        if (f.op() == Op::kX && Implies(f.child(0), g.child(0))) return true;
        if (universal && Implies(f, g.child(0))) return true;  // G a => X G a
        break;
      default:
        break;
    }
    // Then structure of f.
    switch (f.op()) {
      case Op::kAnd:
        for (const Formula& k : f.children()) {
          if (Implies(k, g)) return true;
        }
        return false;
      case Op::kOr:
        return std::all_of(f.children().begin(), f.children().end(),
                           [&](const Formula& k) { return Implies(k, g); });
      case Op::kG:  // G a => a
        return Implies(f.child(0), g);
      case Op::kU:  // a U b => a | b
      case Op::kW:
        return Implies(f.child(0), g) && Implies(f.child(1), g);
      case Op::kR:  // a R b => b
        return Implies(f.child(1), g);
      case Op::kM:  // a M b => b
        return Implies(f.child(1), g);
      default:
        return false;
    }
  }

  NnfBuilder nnf_;
  std::unordered_map<Formula, Formula, FormulaHash> memo_;
  std::unordered_map<std::uint64_t, bool> implies_memo_, stepwise_memo_;
  bool for_states_ = false;
  bool merge_next_under_or_ = false;
  int implies_depth_ = 0;
  int active_ = 0;
};

}  // namespace

Formula ToNnf(const Formula& f) { return NnfBuilder().Run(f, false); }
Formula NegateNnf(const Formula& f) { return NnfBuilder().Run(f, true); }
Formula Simplify(const Formula& f) { return Simplifier().Run(f); }

struct FormulaSimplifier::Impl {
  explicit Impl(const FormulaSimplifierOptions& o)
      : simplifier(o.automaton_states, o.merge_next_under_or) {}
  Simplifier simplifier;
};
FormulaSimplifier::FormulaSimplifier(const FormulaSimplifierOptions& options)
    : impl_(new Impl(options)) {}
FormulaSimplifier::~FormulaSimplifier() { delete impl_; }
Formula FormulaSimplifier::Simplify(const Formula& f) { return impl_->simplifier.Run(f); }

}  // namespace rtlplan::logic
