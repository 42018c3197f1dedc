#include "rtlplan/automata/bdd.h"

#include "rtlplan/core/budget.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace rtlplan::automata {
namespace {

std::uint64_t Hash3(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  std::uint64_t h = a * 0x9e3779b97f4a7c15ULL;
  h ^= b + 0x7f4a7c159e3779b9ULL + (h << 6) + (h >> 2);
  h ^= c * 0xbf58476d1ce4e5b9ULL + (h << 6) + (h >> 2);
  h ^= h >> 31;
  return h;
}

enum : std::uint32_t { kOpAnd = 1, kOpNot = 2, kOpOr = 3, kOpExists = 4, kOpImplies = 5 };

// Steps charged for a node made (see ChargeWork): its memory and its share of the unique
// table's and the cache's growth, a few times an operation's.
constexpr std::uint64_t kNewNodeSteps = 4;

}  // namespace

BddManager::BddManager() : unique_(1 << 10, 0), cache_(1 << 11) {
  nodes_.push_back({kTerminal, 0, 0});  // false
  nodes_.push_back({kTerminal, 1, 1});  // true
}

void BddManager::GrowUnique() {
  std::vector<Bdd> bigger(unique_.size() * 2, 0);
  const std::size_t mask = bigger.size() - 1;
  for (Bdd n : unique_) {
    if (n == 0) continue;
    const Node& x = nodes_[n];
    for (std::size_t i = Hash3(x.var, x.lo, x.hi) & mask;; i = (i + 1) & mask) {
      if (bigger[i] == 0) {
        bigger[i] = n;
        break;
      }
    }
  }
  unique_.swap(bigger);
  // Past the processor's caches, every step is a memory access: it counts for more.
  step_cost_ = 1 + static_cast<std::uint32_t>(unique_.size() >> 19);
  // The operation cache grows with the table (twice its size), up to 4M entries; both
  // start small, as most managers (one per check) stay small.
  if (cache_.size() < (1u << 22) && cache_.size() < unique_.size() * 2) {
    cache_.assign(unique_.size() * 2, CacheEntry{});
  }
}

Bdd BddManager::Make(std::uint32_t var, Bdd lo, Bdd hi) {
  if (lo == hi) return lo;
  if ((nodes_.size() + 1) * 2 > unique_.size()) GrowUnique();
  const std::size_t mask = unique_.size() - 1;
  for (std::size_t i = Hash3(var, lo, hi) & mask;; i = (i + 1) & mask) {
    const Bdd n = unique_[i];
    if (n == 0) {
      if (nodes_.size() >= node_limit_ || nodes_.size() >= 0x7fffffffu) {
        throw std::length_error("BddManager: more than " + std::to_string(node_limit_) +
                                " nodes (Boolean expressions too complex)");
      }
      // A new node costs more than a cached step: memory, and the table's growth.
      ChargeWork(kNewNodeSteps);
      const Bdd id = static_cast<Bdd>(nodes_.size());
      nodes_.push_back({var, lo, hi});
      unique_[i] = id;
      return id;
    }
    const Node& x = nodes_[n];
    if (x.var == var && x.lo == lo && x.hi == hi) return n;
  }
}

BddManager::CacheEntry& BddManager::Slot(std::uint32_t op, Bdd a, Bdd b) {
  return cache_[Hash3(op, a, b) & (cache_.size() - 1)];
}

Bdd BddManager::Var(int v) { return Make(static_cast<std::uint32_t>(v), kBddFalse, kBddTrue); }
Bdd BddManager::NotVar(int v) { return Make(static_cast<std::uint32_t>(v), kBddTrue, kBddFalse); }

Bdd BddManager::Not(Bdd a) {
  if (a <= 1) return 1 - a;
  ChargeWork(step_cost_);
  CacheEntry& e = Slot(kOpNot, a, 0);
  if (e.op == kOpNot && e.a == a) return e.result;
  const Node n = nodes_[a];
  const Bdd lo = Not(n.lo);
  const Bdd hi = Not(n.hi);
  const Bdd r = Make(n.var, lo, hi);
  CacheEntry& slot = Slot(kOpNot, a, 0);  // the cache may have been resized
  slot = {kOpNot, a, 0, r};
  return r;
}

// And and Or share one recursion; they differ only in which constant absorbs.
Bdd BddManager::Apply(std::uint32_t op, Bdd a, Bdd b) {
  const Bdd absorbing = op == kOpAnd ? kBddFalse : kBddTrue;
  const Bdd neutral = op == kOpAnd ? kBddTrue : kBddFalse;
  if (a == absorbing || b == absorbing) return absorbing;
  if (a == neutral) return b;
  if (b == neutral || a == b) return a;
  if (a > b) std::swap(a, b);
  ChargeWork(step_cost_);
  {
    const CacheEntry& e = Slot(op, a, b);
    if (e.op == op && e.a == a && e.b == b) return e.result;
  }
  const Node na = nodes_[a], nb = nodes_[b];
  const std::uint32_t v = std::min(na.var, nb.var);
  const Bdd lo = Apply(op, na.var == v ? na.lo : a, nb.var == v ? nb.lo : b);
  const Bdd hi = Apply(op, na.var == v ? na.hi : a, nb.var == v ? nb.hi : b);
  const Bdd r = Make(v, lo, hi);
  Slot(op, a, b) = {op, a, b, r};  // the cache may have been resized: index afresh
  return r;
}

Bdd BddManager::And(Bdd a, Bdd b) { return Apply(kOpAnd, a, b); }

// a => b on both cofactors of the top variable; the cache holds the answer as 0 or 1.
bool BddManager::Implies(Bdd a, Bdd b) {
  if (a == kBddFalse || b == kBddTrue || a == b) return true;
  if (a == kBddTrue || b == kBddFalse) return false;
  ChargeWork(step_cost_);
  {
    const CacheEntry& e = Slot(kOpImplies, a, b);
    if (e.op == kOpImplies && e.a == a && e.b == b) return e.result != 0;
  }
  const Node na = nodes_[a], nb = nodes_[b];
  const std::uint32_t v = std::min(na.var, nb.var);
  const bool r = Implies(na.var == v ? na.lo : a, nb.var == v ? nb.lo : b) &&
                 Implies(na.var == v ? na.hi : a, nb.var == v ? nb.hi : b);
  Slot(kOpImplies, a, b) = {kOpImplies, a, b, r ? 1u : 0u};
  return r;
}
Bdd BddManager::Or(Bdd a, Bdd b) { return Apply(kOpOr, a, b); }

Bdd BddManager::ExistsFrom(Bdd a, int first_var) {
  if (a <= 1) return a;
  ChargeWork(step_cost_);
  const Node n = nodes_[a];
  if (n.var < static_cast<std::uint32_t>(first_var)) {
    const std::uint32_t key = kOpExists + (static_cast<std::uint32_t>(first_var) << 3);
    {
      const CacheEntry& e = Slot(key, a, 0);
      if (e.op == key && e.a == a) return e.result;
    }
    const Bdd lo = ExistsFrom(n.lo, first_var);
    const Bdd hi = ExistsFrom(n.hi, first_var);
    const Bdd r = Make(n.var, lo, hi);
    Slot(key, a, 0) = {key, a, 0, r};
    return r;
  }
  // Every variable below is quantified: the result is true unless a is false.
  return kBddTrue;
}

Bdd BddManager::FromCube(const Cube& c) {
  // Bottom-up, one node per literal: each variable lies above the ones already placed.
  ChargeWork(step_cost_);
  Bdd r = kBddTrue;
  for (int v = 63; v >= 0; --v) {
    if (((c.care >> v) & 1) == 0) continue;
    const auto var = static_cast<std::uint32_t>(v);
    r = ((c.value >> v) & 1) ? Make(var, kBddFalse, r) : Make(var, r, kBddFalse);
  }
  return r;
}

Bdd BddManager::FromCubes(std::span<const Cube> cubes) {
  if (cubes.empty()) return kBddFalse;
  if (cubes.size() == 1) return FromCube(cubes.front());
  const std::size_t half = cubes.size() / 2;
  const Bdd left = FromCubes(cubes.first(half));
  return Or(left, FromCubes(cubes.subspan(half)));
}

Bdd BddManager::FromValuations(std::span<const std::uint64_t> valuations, int n) {
  // Splits by the lowest variable still free: its 0s and its 1s, each on the others.
  struct Rec {
    BddManager& m;
    int n;
    Bdd Run(std::vector<std::uint64_t> set, int v) {
      if (set.empty()) return kBddFalse;
      ChargeWork(m.step_cost_ * set.size());
      if (v == n) return kBddTrue;
      // Every valuation of the remaining n - v variables: true.
      if (n - v < 64 && set.size() == (std::uint64_t{1} << (n - v))) return kBddTrue;
      std::vector<std::uint64_t> zero, one;
      for (const std::uint64_t x : set) ((x & 1) ? one : zero).push_back(x >> 1);
      set.clear();
      set.shrink_to_fit();
      const Bdd lo = Run(std::move(zero), v + 1);
      const Bdd hi = Run(std::move(one), v + 1);
      return m.Make(static_cast<std::uint32_t>(v), lo, hi);
    }
  };
  return Rec{*this, n}.Run(std::vector<std::uint64_t>(valuations.begin(), valuations.end()), 0);
}

bool BddManager::Evaluate(Bdd a, std::uint64_t assignment) const {
  while (a > 1) {
    const Node& n = nodes_[a];
    a = ((assignment >> n.var) & 1) ? n.hi : n.lo;
  }
  return a == kBddTrue;
}

Cube BddManager::SatOne(Bdd a) const {
  Cube c;
  while (a > 1) {
    const Node& n = nodes_[a];
    const std::uint64_t bit = std::uint64_t{1} << n.var;
    c.care |= bit;
    if (n.lo != kBddFalse) {
      a = n.lo;
    } else {
      c.value |= bit;
      a = n.hi;
    }
  }
  return c;
}

// Minato–Morreale: an irredundant cover C with lower <= C <= upper; returns C.
Bdd BddManager::IsopRec(Bdd lower, Bdd upper, std::vector<Cube>& out, Cube prefix, Bdd& cover) {
  ChargeWork(step_cost_);
  if (lower == kBddFalse) {
    cover = kBddFalse;
    return kBddFalse;
  }
  if (upper == kBddTrue) {
    out.push_back(prefix);
    cover = kBddTrue;
    return kBddTrue;
  }
  const std::uint32_t vl = lower <= 1 ? kTerminal : nodes_[lower].var;
  const std::uint32_t vu = upper <= 1 ? kTerminal : nodes_[upper].var;
  const std::uint32_t v = std::min(vl, vu);
  const Bdd l0 = vl == v ? nodes_[lower].lo : lower, l1 = vl == v ? nodes_[lower].hi : lower;
  const Bdd u0 = vu == v ? nodes_[upper].lo : upper, u1 = vu == v ? nodes_[upper].hi : upper;
  const std::uint64_t bit = std::uint64_t{1} << v;
  // Cubes that need !v, cubes that need v, then cubes free of v.
  Cube c0 = prefix, c1 = prefix;
  c0.care |= bit;
  c1.care |= bit;
  c1.value |= bit;
  Bdd r0, r1, rd;
  IsopRec(Diff(l0, u1), u0, out, c0, r0);
  IsopRec(Diff(l1, u0), u1, out, c1, r1);
  const Bdd lower_d = Or(Diff(l0, r0), Diff(l1, r1));
  IsopRec(lower_d, And(u0, u1), out, prefix, rd);
  cover = Or(Or(And(NotVar(static_cast<int>(v)), r0), And(Var(static_cast<int>(v)), r1)), rd);
  return cover;
}

std::vector<Cube> BddManager::Isop(Bdd a) {
  std::vector<Cube> out;
  Bdd cover;
  IsopRec(a, a, out, Cube{}, cover);
  return out;
}

}  // namespace rtlplan::automata
