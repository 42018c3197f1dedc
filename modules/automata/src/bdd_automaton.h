#pragma once
// The translator's working form of an automaton: BDD edge labels in one
// manager, so that Boolean reasoning (merging, simulation) is cheap. Private
// to the automata module.
#include <cstdint>
#include <string>
#include <vector>

#include "rtlplan/automata/automaton.h"
#include "rtlplan/automata/bdd.h"

namespace rtlplan::automata::detail {

struct BEdge {
  std::uint32_t dst = 0;
  Bdd label = kBddTrue;
  AccMarks acc = 0;
};

struct BddAutomaton {
  BddManager* m = nullptr;
  std::vector<std::string> aps;
  int num_acc = 0;           // transition-based generalized Büchi sets
  bool state_based = false;  // then `accepting` holds the acceptance
  std::uint32_t initial = 0;
  std::vector<std::vector<BEdge>> out;
  std::vector<bool> accepting;
  /// What PruneUseless puts on edges between SCCs, where marks cannot matter: every mark
  /// (such an edge then dominates its siblings) or none (it is then dominated).
  bool marks_between_sccs = false;

  std::uint32_t num_states() const { return static_cast<std::uint32_t>(out.size()); }
  std::size_t num_edges() const {
    std::size_t n = 0;
    for (const auto& o : out) n += o.size();
    return n;
  }
  AccMarks all_marks() const {
    return num_acc >= 32 ? ~AccMarks{0} : ((AccMarks{1} << num_acc) - 1);
  }
};

/// Merges edges with the same destination (and marks), dropping false labels.
void MergeParallelEdges(BddAutomaton& a);

/// Removes states that are unreachable or cannot reach an accepting cycle, and
/// clears acceptance that cannot matter (on edges between SCCs, in rejecting SCCs).
void PruneUseless(BddAutomaton& a);

/// Direct-simulation reduction: merges states that simulate each other (forward, and
/// backward: the same pasts) and trims edges whose letters a "bigger brother" edge from
/// the same state already covers. Repeats with PruneUseless until the automaton stops
/// shrinking. With `prune_backward`, then also trims edges covered by an edge into the
/// same state from a backward-simulating source (the final pass: it makes states that
/// would have merged later unequal).
void SimulationReduce(BddAutomaton& a, bool prune_backward = false);

/// Transition-based generalized Büchi to state-based Büchi: SCC-aware, with
/// level skipping and reuse of the level an SCC was first entered with.
struct DegeneralizeOptions {
  bool propagate_marks = false;  ///< copy marks shared by all in/out edges of a state
  std::vector<int> order;        ///< order in which the levels wait for the sets (empty: 0..k-1)
  bool enter_accepting = true;   ///< enter an SCC in its accepting copy (else at level 0)
  bool use_level_cache = true;   ///< re-enter a state at the level it was first made with
};
BddAutomaton Degeneralize(const BddAutomaton& a, const DegeneralizeOptions& options = {});

/// Converts to the public form: labels as irredundant sums of products.
Automaton ToAutomaton(const BddAutomaton& a);

/// Converts from the public form, labels as BDDs in `m`.
BddAutomaton FromAutomaton(const Automaton& a, BddManager& m);

}  // namespace rtlplan::automata::detail
