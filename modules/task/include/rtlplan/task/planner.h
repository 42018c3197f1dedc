#pragma once
/// @file
/// The reactive task planner: the paper's Algorithm 1 (§IV-A), made correct as
/// DESIGN §3 commits.
///
/// Given a state-based Büchi automaton over controllable propositions (one per
/// behaviour, exactly one true at a time) and uncontrollable ones (observations
/// σu), the planner picks at every tick the behaviour that keeps an accepting
/// run possible:
///
/// - An edge is enabled under σu when some one-hot behaviour valuation satisfies
///   its label together with σu; those behaviours are the edge's options.
/// - The targets under σu are the accepting states that lie on a cycle of the
///   restricted graph (accepting lassos, not merely the nearest accepting state).
/// - For every state, `distance` is the length of the shortest path of at least
///   one step to a target; the plan takes the edge that minimises it (ties: the
///   lower edge index, then the lower behaviour), so while σu stays the run visits
///   targets infinitely often. These tables are computed per σu when the planner is
///   built (for at most `max_precomputed` valuations; beyond that, lazily into a
///   preallocated cache), so a change of σu costs a lookup.
/// - The planner tracks the set of automaton states consistent with the letters so
///   far (nondeterministic automata), commits to one of them (the plan's state),
///   and replans when σu changes or the committed state leaves the set.
/// - Durative behaviours (STL reach tasks) are held, without stepping the
///   automaton, until the caller reports them complete (reached, or their
///   deadline t* passed) or σu changes.
/// - When no target is reachable from any current state, the status is
///   `kDeadlock` and the behaviour is the declared fallback.
///
/// Inputs: σu as a bit mask over `PlannerConfig::uncontrollable` (bit i = that
/// list's i-th proposition). Output: a behaviour index into `controllable`.
///
/// Allocates: in the constructor (and `Explain`). `Tick` never allocates after
/// warm-up and never throws.

#include <cstdint>
#include <string>
#include <vector>

#include "rtlplan/automata/automaton.h"

namespace rtlplan::task {

using Valuation = std::uint64_t;  ///< σu: bit i = uncontrollable proposition i

struct PlannerConfig {
  automata::Automaton automaton;       ///< state-based Büchi automaton of the spec
  std::vector<int> controllable;       ///< AP index of each behaviour's proposition
  std::vector<int> uncontrollable;     ///< AP index of each observation
  std::vector<bool> durative;          ///< per behaviour: held until complete (STL reach)
  int fallback = -1;                   ///< behaviour on deadlock; -1 = hold still
  std::size_t max_precomputed = 4096;  ///< σu tables built up front (at most)
  std::size_t cache_slots = 64;        ///< tables kept for other σu (computed on demand)
};

enum class PlanStatus : std::uint8_t {
  kOk,        ///< following a plan to an accepting lasso
  kHolding,   ///< a durative behaviour continues; the automaton did not step
  kDeadlock,  ///< no accepting lasso is reachable: fallback behaviour
  kRejected,  ///< the observed letters left every automaton state: fallback
};

/// What the planner decided this tick, and why.
struct Decision {
  int behaviour = -1;  ///< index into PlannerConfig::controllable; -1 = hold still
  PlanStatus status = PlanStatus::kOk;
  bool replanned = false;               ///< σu changed or the committed state was lost
  std::uint32_t state = 0;              ///< the committed automaton state
  std::uint32_t next_state = 0;         ///< where the chosen edge leads
  std::uint32_t edge = 0;               ///< the chosen edge: index in automaton.out(state)
  std::uint32_t distance = 0;           ///< steps to the next target along the plan
  std::uint32_t num_states_in_set = 0;  ///< size of the consistent state set
};

/// A readable account of the last decision (for logs and the dashboard).
struct Explanation {
  std::vector<std::uint32_t> state_set;  ///< states consistent with the run so far
  std::vector<std::uint32_t> plan;       ///< states along the plan to (and around) a target
  std::string edge_label;                ///< the chosen edge's label, Spot syntax
  std::string behaviour;                 ///< the behaviour's proposition name
  std::string reason;                    ///< one sentence
};

class Planner {
 public:
  /// @throws std::invalid_argument on an automaton that is not state-based, more than
  /// 64 behaviours or observations, or propositions listed twice or out of range.
  explicit Planner(PlannerConfig config);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// One tick (200 Hz). `sigma_u` is the current observation; `behaviour_complete`
  /// says whether the durative behaviour running since the last tick is done.
  /// Real-time safe: no allocation after the first tick for a σu, no throw.
  Decision Tick(Valuation sigma_u, bool behaviour_complete = true) noexcept;

  /// Back to the initial state, no behaviour yet.
  void Reset() noexcept;

  /// The last tick's decision.
  const Decision& last_decision() const noexcept { return last_; }

  /// The last decision, explained. Allocates.
  Explanation Explain() const;

  /// What the plan does from `state` under σu with `current` behaviour running
  /// (-1: none): behaviour -1 when no accepting lasso is reachable. Pure.
  struct Choice {
    int behaviour = -1;
    std::uint32_t edge = 0, next_state = 0;
    std::uint32_t distance = UINT32_MAX;
  };
  Choice Choose(Valuation sigma_u, std::uint32_t state, int current = -1) const;

  /// Distance from `state` to a target under σu (∞ as UINT32_MAX). For tests
  /// and the static analysis.
  std::uint32_t DistanceToTarget(Valuation sigma_u, std::uint32_t state) const;
  /// Behaviours allowed on `edge` of `state` under σu (bit b = behaviour b).
  std::uint64_t EdgeOptions(Valuation sigma_u, std::uint32_t state, std::uint32_t edge) const;

  const PlannerConfig& config() const noexcept { return config_; }
  std::uint32_t num_states() const noexcept { return config_.automaton.num_states(); }

 private:
  struct Tables;
  const Tables& TablesFor(Valuation sigma_u) const noexcept;
  Choice ChooseIn(const Tables& t, std::uint32_t state, int current) const noexcept;
  void Compute(Valuation sigma_u, Tables& t) const noexcept;

  PlannerConfig config_;
  // Flattened edges: for state q, edges [first_edge_[q], first_edge_[q + 1]).
  std::vector<std::uint32_t> first_edge_;
  std::vector<std::uint32_t> edge_src_, edge_dst_;
  std::vector<std::vector<automata::Cube>> edge_label_;
  std::vector<std::vector<std::uint32_t>> in_edges_;  // per state, incoming edge ids
  mutable std::vector<Tables*> tables_;               // precomputed, by σu
  mutable std::vector<Tables*> cache_;                // on-demand slots
  mutable std::vector<Valuation> cache_key_;
  mutable std::vector<std::uint64_t> cache_use_;
  mutable std::uint64_t clock_ = 0;
  mutable std::vector<std::uint32_t> queue_;  // BFS scratch
  // Run state.
  std::vector<std::uint64_t> set_, next_set_;  // bitsets over automaton states
  bool started_ = false;
  Valuation last_sigma_u_ = 0;
  int current_behaviour_ = -1;
  std::uint32_t committed_ = 0;
  Decision last_;
};

}  // namespace rtlplan::task
