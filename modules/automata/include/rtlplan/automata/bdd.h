#pragma once
/// @file
/// A small reduced ordered binary decision diagram package: the Boolean
/// engine of the translator (edge labels, simulation signatures) and of the
/// HOA reader.
///
/// Nodes live in one `BddManager` and are named by 32-bit indices (`Bdd`);
/// 0 is false and 1 is true. Variables are ordered by index. Nodes are never
/// freed before the manager: a manager serves one translation or one file.
/// Every operation is memoised in direct-mapped caches.
///
/// Every operation's steps are charged to the calling thread's current WorkBudget
/// (core/budget.h), when there is one: the translator and the HOA reader bound their time
/// so.
///
/// Allocates: when it creates nodes.  Throws: std::length_error past `node_limit()`
/// nodes (default 2^24, about 200 MB), so hostile labels cannot exhaust memory;
/// BudgetExceeded (a std::length_error) past the current budget.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rtlplan::automata {

using Bdd = std::uint32_t;
inline constexpr Bdd kBddFalse = 0;
inline constexpr Bdd kBddTrue = 1;

/// A conjunction of literals over variables 0..63: variable v is in the cube
/// when bit v of `care` is set, positive when bit v of `value` is set too.
struct Cube {
  std::uint64_t care = 0;   ///< which variables appear
  std::uint64_t value = 0;  ///< their polarity (subset of care)
  friend bool operator==(const Cube&, const Cube&) = default;
};

class BddManager {
 public:
  BddManager();

  /// The variable v (a positive literal) and its negation.
  Bdd Var(int v);
  Bdd NotVar(int v);

  Bdd Not(Bdd a);
  Bdd And(Bdd a, Bdd b);
  Bdd Or(Bdd a, Bdd b);
  /// a & !b
  Bdd Diff(Bdd a, Bdd b) { return And(a, Not(b)); }
  Bdd Ite(Bdd c, Bdd t, Bdd e) { return Or(And(c, t), And(Not(c), e)); }
  /// Whether a => b; builds no node.
  bool Implies(Bdd a, Bdd b);

  /// Existential quantification of the variables at or above `first_var`.
  Bdd ExistsFrom(Bdd a, int first_var);

  /// The BDD of a cube (variables < 64).
  Bdd FromCube(const Cube& c);
  /// The BDD of a sum of cubes, joined pairwise (a balanced tree of Or: far fewer steps
  /// than adding them one by one to a growing sum).
  Bdd FromCubes(std::span<const Cube> cubes);
  /// The BDD of a set of valuations of variables 0..n-1 (bit v of a valuation is variable
  /// v), given sorted and without repeats: built top-down, one node per node of the result
  /// (no intermediate sums), in O(|valuations| · n).
  Bdd FromValuations(std::span<const std::uint64_t> valuations, int n);

  /// An irredundant sum of products of `a` (Minato–Morreale), over variables < 64.
  std::vector<Cube> Isop(Bdd a);

  /// Value of `a` under an assignment of variables 0..63 (bit v = variable v).
  bool Evaluate(Bdd a, std::uint64_t assignment) const;

  /// One satisfying cube of `a` (empty cube for true); `a` must not be false.
  Cube SatOne(Bdd a) const;

  int var(Bdd a) const { return static_cast<int>(nodes_[a].var); }
  Bdd low(Bdd a) const { return nodes_[a].lo; }
  Bdd high(Bdd a) const { return nodes_[a].hi; }
  std::size_t num_nodes() const { return nodes_.size(); }
  std::size_t node_limit() const { return node_limit_; }
  void set_node_limit(std::size_t n) { node_limit_ = n; }

 private:
  struct Node {
    std::uint32_t var;
    Bdd lo, hi;
  };
  struct CacheEntry {
    std::uint32_t op = 0xffffffffu;
    Bdd a = 0, b = 0, result = 0;
  };
  static constexpr std::uint32_t kTerminal = 0xffffffffu;

  Bdd Make(std::uint32_t var, Bdd lo, Bdd hi);
  Bdd Apply(std::uint32_t op, Bdd a, Bdd b);
  void GrowUnique();
  CacheEntry& Slot(std::uint32_t op, Bdd a, Bdd b);
  Bdd IsopRec(Bdd lower, Bdd upper, std::vector<Cube>& out, Cube prefix, Bdd& cover);

  std::vector<Node> nodes_;
  std::vector<Bdd> unique_;  // open addressing, 0 = empty slot
  std::vector<CacheEntry> cache_;
  std::size_t node_limit_ = std::size_t{1} << 24;
  std::uint32_t step_cost_ = 1;  // steps charged per operation step (grows with the tables)
};

}  // namespace rtlplan::automata
