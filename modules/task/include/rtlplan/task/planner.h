#pragma once
/// @file
/// The reactive task planner: the paper's Algorithm 1 (§IV-A), made correct as
/// docs/architecture.md §5 sets out.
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
///   edge that allows the running behaviour, then the lower edge index, then the
///   lower behaviour), so while σu stays the run visits targets infinitely often.
/// - Valuations that restrict the automaton identically form a class and share
///   one table. Classes are found when the planner is built (when at most
///   `kMaxClassObservations` observations appear on the edges) and their tables
///   computed up front (at most `max_precomputed`; beyond that, lazily into a
///   preallocated cache), so a change of σu costs a lookup.
/// - The planner tracks the set of automaton states consistent with the letters so
///   far (nondeterministic automata), commits to one of them (the plan's state),
///   and replans when σu changes or the committed state leaves the set.
///
/// The run's word (one definition, shared by the planner, `rtlplan plan`,
/// `rtlplan run`, the reports and the dashboard): a letter is (σu, behaviour) for
/// one period of the run, and a period ends at every tick where the automaton
/// steps (`Decision::stepped`). A nominal motion is continuous, so each tick it
/// runs is one letter; a durative behaviour (STL reach) is one letter while held:
/// its period ends when the caller reports it complete or σu changes. Ticks where
/// no behaviour runs (hold still, after a deadlock with the `hold` fallback) add
/// no letter.
///
/// A behaviour instance (`Decision::new_instance`) starts at a switch of
/// behaviour, and when a durative behaviour reported complete is chosen again: a
/// reach chosen again after it completed is a new reach with its own start and
/// deadline. A reach whose period ended because σu changed, and that the planner
/// chooses again, goes on: same instance, same start, same deadline.
///
/// Inputs: σu as a bit mask over `PlannerConfig::uncontrollable` (bit i = that
/// list's i-th proposition). Output: a behaviour index into `controllable`.
///
/// Allocates: in the constructor, `Explain` and `PlanWalk`. `Tick` and `Step`
/// never allocate after warm-up and never throw.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/automata/automaton.h"

namespace rtlplan::task {

using Valuation = std::uint64_t;  ///< σu: bit i = uncontrollable proposition i

/// Valuation classes are built when at most this many observations occur on edges.
inline constexpr int kMaxClassObservations = 16;

struct PlannerConfig {
  automata::Automaton automaton;       ///< state-based Büchi automaton of the spec
  std::vector<int> controllable;       ///< AP index of each behaviour's proposition
  std::vector<int> uncontrollable;     ///< AP index of each observation
  std::vector<bool> durative;          ///< per behaviour: held until complete (STL reach)
  int fallback = -1;                   ///< behaviour on deadlock; -1 = hold still
  std::size_t max_precomputed = 4096;  ///< class tables built up front (at most)
  std::size_t cache_slots = 64;        ///< tables kept for other classes (computed on demand)
};

enum class PlanStatus : std::uint8_t {
  kOk,        ///< following a plan to an accepting lasso
  kHolding,   ///< a durative behaviour continues; the automaton did not step
  kDeadlock,  ///< no accepting lasso is reachable: fallback behaviour
  kRejected,  ///< the observed letters left every automaton state: fallback
};

/// Every status, in order: the one list the logs, the recordings and Python read.
inline constexpr PlanStatus kPlanStatuses[] = {PlanStatus::kOk, PlanStatus::kHolding,
                                               PlanStatus::kDeadlock, PlanStatus::kRejected};

/// "ok", "holding", "deadlock" or "rejected".
const char* PlanStatusName(PlanStatus status) noexcept;
/// The status of that name, if any.
std::optional<PlanStatus> ParsePlanStatus(std::string_view name) noexcept;
/// "ok, holding, deadlock or rejected", for messages.
std::string PlanStatusNames();

/// What the planner decided this tick, and why.
struct Decision {
  int behaviour = -1;  ///< index into PlannerConfig::controllable; -1 = hold still
  PlanStatus status = PlanStatus::kOk;
  bool replanned = false;        ///< σu changed or the committed state was lost
  bool stepped = false;          ///< the automaton read the letter of the period that ended
  bool new_instance = false;     ///< `behaviour` starts afresh this tick (see the file comment)
  Valuation letter_sigma_u = 0;  ///< when stepped: that letter's σu
  int letter_behaviour = -1;     ///< when stepped: that letter's behaviour
  std::uint32_t state = 0;       ///< the committed automaton state
  std::uint32_t next_state = 0;  ///< where the chosen edge leads
  std::uint32_t edge = 0;        ///< the chosen edge: index in automaton.out(state)
  std::uint32_t distance = 0;    ///< steps to the next target along the plan
  std::uint32_t num_states_in_set = 0;  ///< size of the consistent state set
};

/// The planner's run between two ticks: plain data, so that the static analysis
/// can copy it and explore every schedule the planner can meet.
struct PlannerState {
  std::vector<std::uint64_t> set;  ///< bitset of the states consistent with the run
  Valuation sigma_u = 0;           ///< σu of the period running
  int behaviour = -1;              ///< the behaviour running (-1: none)
  std::uint32_t committed = 0;     ///< the plan's state
  bool started = false;            ///< a first tick happened
  Decision last;                   ///< the last tick's decision
};

/// One step of a plan walk: from `state`, `behaviour` takes `edge` to `next_state`.
struct PlanStep {
  std::uint32_t state = 0, edge = 0, next_state = 0;
  int behaviour = -1;
  automata::Cube cube;  ///< the cube of the edge's label that the letter matches
};

/// The plan from a state under σu: steps to a target, then around until the walk
/// repeats; steps [loop_start, end) repeat forever (an accepting lasso).
struct PlanWalk {
  std::vector<PlanStep> steps;  ///< empty when no accepting lasso is reachable
  std::size_t loop_start = 0;
};

/// A readable account of the last decision (for logs and the dashboard).
struct Explanation {
  std::vector<std::uint32_t> state_set;  ///< states consistent with the run so far
  std::vector<std::uint32_t> plan;       ///< states along the plan: the walk's states, then
                                         ///< the state where its loop closes
  std::size_t plan_loop_start = 0;       ///< plan[plan_loop_start..] is the repeated part
  std::string edge_label;                ///< the chosen edge's matched cube, Spot syntax
  std::string behaviour;                 ///< the behaviour's proposition name
  std::string reason;                    ///< one sentence
};

class Planner {
 public:
  /// @throws std::invalid_argument on an automaton that is not state-based, more than
  /// 64 behaviours or 63 observations, or propositions listed twice or out of range.
  explicit Planner(PlannerConfig config);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// One tick (200 Hz). `sigma_u` is the current observation; `behaviour_complete`
  /// says whether the durative behaviour running since the last tick is done.
  /// Real-time safe: no allocation after the first tick for a σu class, no throw.
  Decision Tick(Valuation sigma_u, bool behaviour_complete = true) noexcept;

  /// What `Tick` does, on a given run state (which it updates): the planner's only
  /// decision procedure, used by `Tick` and by the static analysis. `state` must
  /// come from `InitialState()`. No allocation once the tables of σu's class exist.
  Decision Step(PlannerState& state, Valuation sigma_u, bool behaviour_complete) const noexcept;

  /// A run state before the first tick.
  PlannerState InitialState() const;
  /// The run state of `Tick`.
  const PlannerState& state() const noexcept { return run_; }

  /// Back to the initial state, no behaviour yet.
  void Reset() noexcept;

  /// The last tick's decision.
  const Decision& last_decision() const noexcept { return run_.last; }

  /// The last decision, explained (its plan is `PlanWalk` of the committed state).
  /// Allocates.
  Explanation Explain() const;

  /// The plan from `state` under σu with `current` running (-1: none), following
  /// exactly the choices `Step` makes while σu stays. Allocates.
  /// @throws std::invalid_argument when `state` or `current` is out of range.
  PlanWalk Walk(Valuation sigma_u, std::uint32_t state, int current) const;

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
  /// The first cube of the edge's label that (σu, behaviour) matches (an empty cube
  /// if none).
  automata::Cube MatchedCube(Valuation sigma_u, int behaviour, std::uint32_t state,
                             std::uint32_t edge) const;

  /// Observations that occur on some edge (bit i = observation i): valuations that
  /// differ only elsewhere restrict the automaton identically.
  Valuation relevant_observations() const noexcept { return relevant_; }
  /// Whether valuation classes were built (at most kMaxClassObservations relevant).
  bool has_classes() const noexcept { return !class_of_.empty(); }
  /// Number of classes (0 without classes).
  std::uint32_t num_classes() const noexcept { return num_classes_; }
  /// The class of σu (requires has_classes()).
  std::uint32_t ClassOf(Valuation sigma_u) const noexcept;
  /// A valuation of the class (the smallest one).
  Valuation ClassRepresentative(std::uint32_t c) const noexcept { return class_rep_[c]; }

  const PlannerConfig& config() const noexcept { return config_; }
  std::uint32_t num_states() const noexcept { return config_.automaton.num_states(); }

 private:
  struct Tables;
  struct Scratch;
  const Tables& TablesFor(Valuation sigma_u) const noexcept;
  Choice ChooseIn(const Tables& t, std::uint32_t state, int current) const noexcept;
  void Compute(Valuation sigma_u, Tables& t) const noexcept;
  void BuildClasses();
  automata::Letter LetterOf(Valuation sigma_u, int behaviour) const noexcept;

  PlannerConfig config_;
  Valuation mask_ = 0;      // the observation bits in use
  Valuation relevant_ = 0;  // observations that occur on edges
  // Flattened edges: for state q, edges [first_edge_[q], first_edge_[q + 1]).
  std::vector<std::uint32_t> first_edge_;
  std::vector<std::uint32_t> edge_src_, edge_dst_;
  std::vector<std::vector<automata::Cube>> edge_label_;
  std::vector<std::vector<std::uint32_t>> in_edges_;  // per state, incoming edge ids
  // Valuation classes: class_of_[compressed relevant bits of σu].
  std::vector<std::uint32_t> class_of_;
  std::vector<Valuation> class_rep_;
  std::uint32_t num_classes_ = 0;
  std::vector<int> relevant_bits_;            // observation indices, ascending
  mutable std::vector<Tables*> tables_;       // by class, precomputed (nullptr: not yet)
  mutable std::vector<Tables*> cache_;        // on-demand slots
  mutable std::vector<Valuation> cache_key_;  // class id, or σu without classes
  mutable std::vector<std::uint64_t> cache_use_;
  mutable std::uint64_t clock_ = 0;
  Scratch* scratch_ = nullptr;                   // Tarjan and BFS scratch for Compute
  mutable std::vector<std::uint64_t> next_set_;  // Step's scratch
  PlannerState run_;
};

}  // namespace rtlplan::task
