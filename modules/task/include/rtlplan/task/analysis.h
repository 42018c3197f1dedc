#pragma once
/// @file
/// From a spec to a planner, the environment assumptions, the static deadlock
/// analysis behind `rtlplan check`, and the trace monitor behind run verdicts.
///
/// The analysis tests the paper's Remark (§IV-A): that after every change of σu a
/// behaviour sequence satisfying Ψ still exists. It explores every run state the
/// planner can reach (its consistent state set, committed state, chosen edge, σu
/// and behaviour: `PlannerState`), stepping each with the planner's own `Step`
/// under every σu the environment may show next, and reports the first run state
/// (by breadth-first search: a shortest witness) where the planner says
/// `kDeadlock`. So the verdict is exact in both directions: a witness replays to a
/// deadlock with the planner, and "holds" means that no schedule of observations
/// leads the planner into one. Holding a reach adds no run state (σu and the
/// automaton stay), so the exploration lets every behaviour complete at once.
///
/// Valuations that the planner cannot tell apart (same restricted automaton) and
/// that the assumptions treat alike are explored once, through a representative;
/// the valuations of the observations that matter are enumerated, so at most
/// `kMaxClassObservations` of them (plus those the assumptions name) may matter.
///
/// Environment assumptions (the spec's `assume:`) restrict the schedules: an
/// initial condition on the first letter, invariants G(φ) over observations, and
/// transition constraints G(ψ) with X over observations (ψ may read the current
/// behaviour, never the next one), evaluated on the run's word (planner.h).
///
/// Allocates: yes.  Throws: std::invalid_argument on a spec whose automaton
/// cannot be built (see automata::Translate).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/word.h"
#include "rtlplan/spec/spec.h"
#include "rtlplan/task/planner.h"

namespace rtlplan::task {

/// The planner's configuration for a spec: its automaton over the behaviours and
/// observations (in the spec's order), durative reach tasks, the fallback.
/// @throws std::length_error (from automata::Translate) when the automaton cannot be
/// built within the translator's limits; see BuildPlannerConfig for a diagnostic.
PlannerConfig PlannerConfigFromSpec(const spec::Spec& s,
                                    const automata::TranslateOptions& options = {});

/// The same, with a diagnostic placed at the spec's formula instead of an exception.
Result<PlannerConfig> BuildPlannerConfig(const spec::Spec& s,
                                         const automata::TranslateOptions& options = {});

/// A spec's environment assumptions, compiled for evaluation on letters
/// (observations and behaviours indexed as in the spec). Evaluating allocates
/// nothing and never throws.
class Assumptions {
 public:
  Assumptions() = default;  ///< none: every schedule is possible
  /// @throws std::invalid_argument on an assumption outside the supported fragment
  /// (the spec loader reports those with their place first).
  explicit Assumptions(const spec::Spec& spec);

  bool empty() const noexcept { return conjuncts_.empty(); }
  std::size_t size() const noexcept { return conjuncts_.size(); }
  /// The i-th conjunct as written, and its kind ("initial condition", "invariant",
  /// "transition constraint").
  const std::string& text(std::size_t i) const noexcept { return conjuncts_[i].text; }
  const char* kind(std::size_t i) const noexcept;
  /// Observations the assumptions mention (bit i = observation i).
  Valuation observations() const noexcept { return observations_; }

  /// Whether letter `position` = (sigma, behaviour), followed by a letter with
  /// `next` observations, satisfies every conjunct that applies there; the first
  /// conjunct that fails otherwise (through `broken`).
  bool Allows(std::size_t position, Valuation sigma, int behaviour, Valuation next,
              std::size_t* broken = nullptr) const noexcept;
  /// Whether σu can occur at all (every conjunct that reads only the current
  /// observations, at a position other than the first, holds).
  bool Possible(Valuation sigma) const noexcept;
  /// Whether σu can be the first letter's observations.
  bool PossibleFirst(Valuation sigma) const noexcept;

 private:
  struct Node {
    enum class Kind : std::uint8_t { kTrue, kFalse, kObs, kNextObs, kBeh, kNot, kAnd, kOr,
                                     kImplies, kEquiv, kXor };
    Kind kind = Kind::kTrue;
    int index = 0;                  // proposition index for kObs, kNextObs, kBeh
    std::vector<std::uint32_t> kids;
  };
  struct Conjunct {
    std::string text;
    bool initial = false;    // holds at the first letter only (else: at every letter)
    bool next = false;       // reads the next letter's observations
    bool behaviour = false;  // reads the current behaviour
    std::uint32_t root = 0;
  };
  bool Eval(std::uint32_t node, Valuation sigma, int behaviour, Valuation next) const noexcept;
  std::uint32_t Compile(const logic::Formula& f, const spec::Spec& spec, bool next);
  std::vector<Node> nodes_;
  std::vector<Conjunct> conjuncts_;
  Valuation observations_ = 0;
};

/// One step of a witness: the observations at that tick, the behaviour the planner
/// chose, the committed state.
struct WitnessStep {
  Valuation sigma_u = 0;
  int behaviour = -1;
  std::uint32_t state = 0;
};

struct AnalysisOptions {
  std::uint64_t max_configurations = 1u << 21;  ///< explored run states, at most
};

struct DeadlockReport {
  enum class Verdict {
    kHolds,          ///< no schedule leads the planner into a deadlock
    kDeadlock,       ///< `witness` leads the planner into one
    kUnsatisfiable,  ///< no run at all satisfies the spec
    kTooLarge,       ///< not analysed: `message` says which limit
  };
  Verdict verdict = Verdict::kHolds;
  std::string message;                 ///< kTooLarge: why
  std::uint32_t reachable_states = 0;  ///< automaton states reachable under any letters
  Valuation relevant = 0;              ///< observations that matter (bit i = observation i)
  /// The valuations of the observations that matter, in order (the others are free).
  struct PerValuation {
    Valuation sigma_u = 0;
    bool possible = true;             ///< allowed by the assumptions' invariants
    std::vector<std::uint32_t> live;  ///< reachable states with an accepting lasso under σu
    std::vector<std::uint32_t> dead;  ///< reachable states without one
  };
  std::vector<PerValuation> per_valuation;
  std::uint64_t configurations = 0;  ///< planner run states explored
  std::vector<WitnessStep> witness;  ///< kDeadlock: tick by tick, the last one deadlocks
  bool deadlock_free() const noexcept { return verdict == Verdict::kHolds; }
};

DeadlockReport AnalyzeDeadlocks(const Planner& planner, const Assumptions& assumptions = {},
                                const AnalysisOptions& options = {});

/// The verdict on a run's word: no prefix violates the spec, and the run continued
/// as the planner plans it from its last state, under its last observations,
/// satisfies it (checked on the lasso by the automaton alone, not by the planner's
/// tables).
struct WordVerdict {
  bool violated = false;        ///< a prefix violates the spec
  std::size_t violated_at = 0;  ///< the letter that did (when violated)
  std::size_t letters = 0;      ///< letters judged
  bool continuation = false;    ///< the planned continuation is accepted
  bool deadlocked = false;      ///< the planner ended in a deadlock (no plan)
  bool satisfied() const noexcept { return !violated && continuation; }
};

/// Follows a run's letters (σu with the behaviour that ran) through the automaton
/// and judges the word at the end. Keeps the state set only, not the letters.
class WordJudge {
 public:
  explicit WordJudge(const Planner& planner);
  /// The next letter (allocates nothing).
  void Letter(Valuation sigma_u, int behaviour) noexcept;
  bool violated() const noexcept { return violated_; }
  std::size_t length() const noexcept { return length_; }
  /// States consistent with the letters so far.
  std::vector<std::uint32_t> states() const;
  /// Whether the letters so far followed by `prefix` and then `cycle` forever
  /// satisfy the spec; false for an empty cycle.
  bool Accepts(const std::vector<std::pair<Valuation, int>>& prefix,
               const std::vector<std::pair<Valuation, int>>& cycle) const;
  /// The verdict, with the planner's continuation from `end` (its run state after
  /// the last tick).
  WordVerdict Finish(const PlannerState& end) const;

 private:
  const Planner& planner_;
  std::vector<char> set_, next_;
  std::size_t length_ = 0, violated_at_ = 0;
  bool violated_ = false;
};

/// Judges `letters` (the planner's stepped letters, in order) and the planner's
/// plan from `end`.
WordVerdict JudgeWord(const Planner& planner, const std::vector<std::pair<Valuation, int>>& letters,
                      const PlannerState& end);

}  // namespace rtlplan::task
