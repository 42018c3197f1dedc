#pragma once
/// @file
/// ω-automata with Boolean edge labels: the output of the translator and the
/// input of the task planner (paper §II-A, "Büchi automaton" B = (S, s0, AP, Δ, F)).
///
/// Edge labels are sums of products (`Cube`s) over the automaton's atomic
/// propositions, proposition i being variable i; a letter (the set of true
/// propositions, bit i = aps()[i]) takes an edge when some cube matches it.
///
/// Acceptance comes in two kinds:
/// - state-based Büchi (`state_based() == true`): a run is accepting when it
///   visits an accepting state infinitely often; this is what the planner uses;
/// - transition-based generalized Büchi with `num_acc_sets()` sets: each edge
///   carries a bit mask of the sets it belongs to, and a run is accepting when
///   it takes edges of every set infinitely often (0 sets: every infinite run).
///
/// At most 64 propositions and 32 acceptance sets. Building allocates; the
/// accessors do not. Throws: std::invalid_argument on out-of-range ids.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "rtlplan/automata/bdd.h"
#include "rtlplan/logic/word.h"

namespace rtlplan::automata {

using AccMarks = std::uint32_t;
using Letter = logic::Letter;

/// Whether `letter` satisfies the sum of products `cubes` (empty = false).
inline bool Matches(std::span<const Cube> cubes, Letter letter) noexcept {
  for (const Cube& c : cubes) {
    if (((letter ^ c.value) & c.care) == 0) return true;
  }
  return false;
}

struct Edge {
  std::uint32_t dst = 0;    ///< destination state
  std::vector<Cube> label;  ///< sum of products over aps(); {Cube{}} is `true`
  AccMarks acc = 0;         ///< acceptance sets (transition-based automata only)
};

class Automaton {
 public:
  /// An automaton over `aps` with no states yet.
  /// @throws std::invalid_argument with more than 64 propositions or 32 sets.
  explicit Automaton(std::vector<std::string> aps = {}, bool state_based = true,
                     int num_acc_sets = 1);

  std::uint32_t AddState(std::string name = {});
  void AddEdge(std::uint32_t src, std::uint32_t dst, std::vector<Cube> label, AccMarks acc = 0);
  void SetAccepting(std::uint32_t s, bool accepting = true);
  void SetInitial(std::uint32_t s);

  const std::vector<std::string>& aps() const noexcept { return aps_; }
  bool state_based() const noexcept { return state_based_; }
  int num_acc_sets() const noexcept { return num_acc_sets_; }
  std::uint32_t num_states() const noexcept { return static_cast<std::uint32_t>(out_.size()); }
  std::size_t num_edges() const noexcept;
  std::uint32_t initial() const noexcept { return initial_; }
  bool is_accepting(std::uint32_t s) const noexcept { return accepting_[s]; }
  const std::vector<Edge>& out(std::uint32_t s) const noexcept { return out_[s]; }
  const std::string& state_name(std::uint32_t s) const noexcept { return names_[s]; }
  /// Index of a proposition by name, -1 if absent.
  int ap_index(const std::string& name) const noexcept;

  /// Every edge label satisfiable and every successor present in a deterministic
  /// way: at most one edge matches each letter in each state.
  bool IsDeterministic() const;

 private:
  std::vector<std::string> aps_;
  bool state_based_ = true;
  int num_acc_sets_ = 1;
  std::uint32_t initial_ = 0;
  std::vector<std::vector<Edge>> out_;
  std::vector<bool> accepting_;
  std::vector<std::string> names_;
};

/// Whether the automaton accepts the lasso word u·v^ω. Propositions are matched
/// by name; those the word does not list are false. O(|edges| · |u·v|).
bool Accepts(const Automaton& a, const logic::LassoWord& word);

/// A label as text in Spot's syntax over the automaton's propositions
/// ("a & !b | c", "1", "0").
std::string LabelToString(std::span<const Cube> cubes, const std::vector<std::string>& aps);

}  // namespace rtlplan::automata
